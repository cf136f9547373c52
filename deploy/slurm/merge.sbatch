#!/bin/bash
# Merges the shards of a stationarm sweep into OUT/merged/{runs.jsonl,summary.json}.
# Queue it after the array succeeded (submit.sh does this):
#   sbatch --dependency=afterok:<array job id> deploy/slurm/merge.sbatch
#
# Environment (the same values as the array's; paths relative to the submission folder):
#   WALK        the walk binary                      [target/release/walk]
#   RUNS        runs in the whole sweep              [100]
#   OUT         sweep folder holding shard-0 ... shard-<SHARDS-1>   [out/sweep]
#   SHARDS      shards in the sweep                  [4]
#   MERGE_ARGS  more `walk merge` flags, e.g. "--tolerance-mm 1" when the sweep had them   []
#SBATCH --job-name=stationarm-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

walk=${WALK:-target/release/walk}
runs=${RUNS:-100}
out=${OUT:-out/sweep}
shards=${SHARDS:-4}
read -r -a extra <<<"${MERGE_ARGS:-}"

dirs=()
for ((i = 0; i < shards; i++)); do
    dirs+=("$out/shard-$i")
done
"$walk" merge "${dirs[@]}" -o "$out/merged" "${extra[@]}"

merged=$(wc -l <"$out/merged/runs.jsonl")
if ((merged != runs)); then
    echo "error: $out/merged/runs.jsonl holds $merged runs, the sweep has $runs" >&2
    exit 1
fi
