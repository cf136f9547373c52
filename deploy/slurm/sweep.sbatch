#!/bin/bash
# One shard of a stationarm Monte Carlo sweep per Slurm array task (task i -> shard i of SHARDS).
# Submit it with submit.sh (which also queues the merge), or directly:
#   sbatch --array=0-3 --output=out/sweep/logs/sweep-%A_%a.out deploy/slurm/sweep.sbatch
#
# Environment (exported at submission; paths are relative to the submission folder):
#   WALK        the walk binary                      [target/release/walk]
#   SCENARIO    scenario file every run walks        [scenarios/default.toml;
#               with IMAGE, the image's /opt/stationarm/scenarios/default.toml]
#   RUNS        runs in the whole sweep              [100]
#   SEED        seed of the sweep                    [2026]
#   OUT         sweep folder; this task writes OUT/shard-<i>/{runs.jsonl,summary.json} [out/sweep]
#   SHARDS      shards in the sweep                  [SLURM_ARRAY_TASK_COUNT]
#   SWEEP_ARGS  more `walk sweep` flags, e.g. "--socket-mm 10 --joint-deg 0.2"   []
#   IMAGE       run walk from this container image instead of WALK (deploy/README.md, "Container
#               image"), e.g. registry.example.com/stationarm:0.1.0 or a .sif file; apptainer
#               needs a .sif or docker://...: a value that is neither an existing file nor a URI
#               is given to it as docker://IMAGE   []
#   CONTAINER   what runs IMAGE: podman (`podman run`) or apptainer (`apptainer exec`)   [podman]
# Threads: SLURM_CPUS_PER_TASK (sbatch --cpus-per-task), else 1.
#
# The array must be 0-based (--array=0-3). To rerun some shards of a 4-shard sweep, submit just
# those tasks with the count given: SHARDS=4 sbatch --array=1,3 ... deploy/slurm/sweep.sbatch
#SBATCH --job-name=stationarm-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-N}"
if [[ -n ${IMAGE:-} ]]; then
    scenario=${SCENARIO:-/opt/stationarm/scenarios/default.toml}
else
    scenario=${SCENARIO:-scenarios/default.toml}
fi
runs=${RUNS:-100}
seed=${SEED:-2026}
out=${OUT:-out/sweep}
shards=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT unset: give SHARDS}}
threads=${SLURM_CPUS_PER_TASK:-1}
read -r -a extra <<<"${SWEEP_ARGS:-}"

# The walk to run: WALK, or with IMAGE the image's, the submission folder and OUT bind-mounted
# at their own paths (so relative and absolute paths mean inside what they mean outside).
if [[ -n ${IMAGE:-} ]]; then
    mkdir -p "$out"
    here=$PWD
    out_abs=$(cd "$out" && pwd)
    case ${CONTAINER:-podman} in
    podman)
        walk=(podman run --rm --network=none --userns=keep-id --security-opt label=disable
            -v "$here:$here" -v "$out_abs:$out_abs" -w "$here" "$IMAGE" walk) ;;
    apptainer)
        # A registry reference (no file, no scheme) is pulled from a registry, as podman does.
        image=$IMAGE
        [[ -e $image || $image == *://* ]] || image=docker://$image
        walk=(apptainer exec --bind "$here" --bind "$out_abs" --pwd "$here" "$image" walk) ;;
    *)
        echo "Error: CONTAINER is '$CONTAINER'; it must be podman or apptainer" >&2
        exit 1 ;;
    esac
else
    walk=("${WALK:-target/release/walk}")
fi

shard=$SLURM_ARRAY_TASK_ID
echo "stationarm sweep: shard $shard/$shards of $runs runs, seed $seed, $threads threads on ${SLURMD_NODENAME:-$HOSTNAME}"
exec "${walk[@]}" sweep --scenario "$scenario" --runs "$runs" --seed "$seed" \
    --shard "$shard/$shards" --threads "$threads" -o "$out/shard-$shard" "${extra[@]}"
