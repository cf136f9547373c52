# A stationarm Monte Carlo sweep on Kubernetes: an Indexed Job (one shard per completion index,
# JOB_COMPLETION_INDEX + --shards) writing /data/sweep/shard-<i> on a shared volume, and a merge
# Job that starts with it, waits in an initContainer until every shard folder holds its finished
# summary.json, then combines the shards into /data/sweep/merged:
#
#   kubectl apply -f deploy/k8s/sweep-job.yaml
#   kubectl wait --for=condition=complete --timeout=3h job/stationarm-merge
#   kubectl logs job/stationarm-merge
#
# The image is the one deploy/Containerfile builds (deploy/README.md, "Container image"):
#
#   podman build -f deploy/Containerfile -t registry.example.com/stationarm:0.1.0 .
#   podman push registry.example.com/stationarm:0.1.0
#
# with registry.example.com replaced by a registry the cluster pulls from, in every `image:` below.
# It holds `walk` on PATH, libmujoco.so.3.17.0 (ldconfig) and the repository's scenarios/ and
# models/ under /opt/stationarm, and runs as the non-root uid 10001. The volume's storage class
# (`storageClassName` below) must offer ReadWriteMany. Keep SHARDS equal to completions, and
# RUNS, SEED and OUT the same in both Jobs. Give every sweep a new OUT (or delete the old shard
# folders first): the merge takes a shard's summary.json as the sign that it is finished.
# The merge waits WAIT_TIMEOUT_S (2 h) for the shards, then fails saying which are missing.
# In `args`, `$$` is a literal `$` (Kubernetes expands `$(NAME)` itself).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: stationarm-sweep
spec:
  accessModes: [ReadWriteMany]   # shards may run on different nodes at once
  # A class of this cluster that offers ReadWriteMany, e.g. an NFS (nfs-subdir-external-
  # provisioner's `nfs-client`) or a CephFS class: change it to one that `kubectl get
  # storageclass` lists. The pods write as uid/gid 10001 (fsGroup): a class that does not apply
  # fsGroup must give a volume that uid can write.
  storageClassName: nfs-client
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: stationarm-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    metadata:
      labels:
        app: stationarm-sweep
    spec:
      restartPolicy: Never
      securityContext:            # the image's user; the volume is group-writable for it
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: sweep
          image: registry.example.com/stationarm:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec walk sweep --scenario "$SCENARIO" --runs "$RUNS" --seed "$SEED"
              --shards "$SHARDS" --threads "$THREADS"
              -o "$OUT/shard-$JOB_COMPLETION_INDEX"
          env:
            - {name: SCENARIO, value: /opt/stationarm/scenarios/default.toml}
            - {name: RUNS, value: "100"}
            - {name: SEED, value: "2026"}
            - {name: SHARDS, value: "4"}
            - {name: OUT, value: /data/sweep}
            - name: THREADS             # one thread per CPU of the limit
              valueFrom:
                resourceFieldRef: {containerName: sweep, resource: limits.cpu, divisor: "1"}
          resources:
            requests: {cpu: "1", memory: 512Mi}
            limits: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: stationarm-sweep}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: stationarm-merge
spec:
  completions: 1
  backoffLimit: 0               # not retried: a retry would wait WAIT_TIMEOUT_S for the shards again
  template:
    metadata:
      labels:
        app: stationarm-merge
    spec:
      restartPolicy: Never
      securityContext:            # the image's user; the volume is group-writable for it
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      initContainers:
        - name: wait-for-shards     # until every shard wrote its summary.json (walk writes it last)
          image: registry.example.com/stationarm:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              timeout=$${WAIT_TIMEOUT_S:-7200}
              start=$$(date +%s)
              while :; do
                missing=""
                i=0
                while [ "$i" -lt "$SHARDS" ]; do
                  [ -f "$OUT/shard-$i/summary.json" ] || missing="$missing shard-$i"
                  i=$$((i + 1))
                done
                if [ -z "$missing" ]; then
                  echo "all $SHARDS shards of $OUT are finished"
                  exit 0
                fi
                waited=$$(($$(date +%s) - start))
                if [ "$waited" -ge "$timeout" ]; then
                  echo "Error: after $waited s (WAIT_TIMEOUT_S=$timeout) no summary.json in $OUT for:$missing" >&2
                  exit 1
                fi
                sleep "$${WAIT_INTERVAL_S:-10}"
              done
          env:
            - {name: SHARDS, value: "4"}
            - {name: OUT, value: /data/sweep}
            - {name: WAIT_TIMEOUT_S, value: "7200"}   # longest wait for the shards, s
            - {name: WAIT_INTERVAL_S, value: "10"}    # between two looks, s
          resources:
            requests: {cpu: 10m, memory: 16Mi}
            limits: {cpu: 100m, memory: 64Mi}
          volumeMounts:
            - {name: data, mountPath: /data}
      containers:
        - name: merge
          image: registry.example.com/stationarm:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              set --
              i=0
              while [ "$i" -lt "$SHARDS" ]; do
                set -- "$@" "$OUT/shard-$i"
                i=$$((i + 1))
              done
              walk merge "$@" -o "$OUT/merged"
              merged=$$(wc -l < "$OUT/merged/runs.jsonl")
              if [ "$merged" -ne "$RUNS" ]; then
                echo "error: $OUT/merged/runs.jsonl holds $merged runs, the sweep has $RUNS" >&2
                exit 1
              fi
          env:
            - {name: RUNS, value: "100"}
            - {name: SHARDS, value: "4"}
            - {name: OUT, value: /data/sweep}
          resources:
            requests: {cpu: 100m, memory: 128Mi}
            limits: {cpu: "1", memory: 512Mi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: stationarm-sweep}
