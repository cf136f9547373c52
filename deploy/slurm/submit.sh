#!/bin/bash
# Submits a sharded stationarm sweep: a job array (sweep.sbatch, one shard per task) and a merge
# job (merge.sbatch) that starts once every task succeeded, and prints both job ids.
#   deploy/slurm/submit.sh [SBATCH_OPTION...]     e.g. --partition=batch --time=1:00:00
# Run it from the folder the paths are relative to (the repository root for the defaults).
# The options go to both jobs. Environment: WALK SCENARIO RUNS SEED OUT SWEEP_ARGS MERGE_ARGS
# (see sweep.sbatch and merge.sbatch), SHARDS [4] and CPUS_PER_TASK [1] (threads per shard).
# With IMAGE set, walk runs from that container image (CONTAINER: podman or apptainer) instead
# of the binary WALK, and SCENARIO defaults to the image's /opt/stationarm/scenarios/default.toml.
# Logs: OUT/logs/sweep-<job>_<task>.out and OUT/logs/merge-<job>.out.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export WALK=${WALK:-target/release/walk}
if [[ -n ${IMAGE:-} ]]; then
    export SCENARIO=${SCENARIO:-/opt/stationarm/scenarios/default.toml}
else
    export SCENARIO=${SCENARIO:-scenarios/default.toml}
fi
export RUNS=${RUNS:-100}
export SEED=${SEED:-2026}
export OUT=${OUT:-out/sweep}
export SHARDS=${SHARDS:-4}
export SWEEP_ARGS=${SWEEP_ARGS:-}
export MERGE_ARGS=${MERGE_ARGS:-}
cpus=${CPUS_PER_TASK:-1}

mkdir -p "$OUT/logs"
array=$(sbatch --parsable --export=ALL "$@" --array="0-$((SHARDS - 1))" \
    --cpus-per-task="$cpus" --output="$OUT/logs/sweep-%A_%a.out" "$here/sweep.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --export=ALL "$@" --dependency="afterok:$array" \
    --kill-on-invalid-dep=yes --output="$OUT/logs/merge-%j.out" "$here/merge.sbatch")
merge=${merge%%;*}

echo "array_job=$array"
echo "merge_job=$merge"
echo "shards: $OUT/shard-0 .. shard-$((SHARDS - 1)), merged: $OUT/merged, logs: $OUT/logs"
