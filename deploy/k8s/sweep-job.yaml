# A stationarm Monte Carlo sweep on Kubernetes: an Indexed Job (one shard per completion index,
# JOB_COMPLETION_INDEX + --shards) writing /data/sweep/shard-<i> on a shared volume, and a merge
# Job, created suspended, that combines the shards into /data/sweep/merged once they are done:
#
#   kubectl apply -f deploy/k8s/sweep-job.yaml
#   kubectl wait --for=condition=complete --timeout=2h job/stationarm-sweep
#   kubectl patch job stationarm-merge --type=merge -p '{"spec":{"suspend":false}}'
#   kubectl wait --for=condition=complete --timeout=10m job/stationarm-merge
#   kubectl logs job/stationarm-merge
#
# The image (a placeholder below) holds `walk` on PATH, libmujoco.so.3.17.0 where the loader
# finds it (e.g. /usr/local/lib + ldconfig) and the repository's scenarios/ and models/ under
# /opt/stationarm. Keep SHARDS equal to completions, and RUNS and SEED the same in both Jobs.
# In `args`, `$$` is a literal `$` (Kubernetes expands `$(NAME)` itself).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: stationarm-sweep
spec:
  accessModes: [ReadWriteMany]   # shards may run on different nodes at once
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
  suspend: true                 # unsuspend after job/stationarm-sweep completed (see the top)
  completions: 1
  backoffLimit: 1
  template:
    metadata:
      labels:
        app: stationarm-merge
    spec:
      restartPolicy: Never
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
