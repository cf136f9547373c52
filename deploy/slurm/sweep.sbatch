#!/bin/bash
# One shard of a stationarm Monte Carlo sweep per Slurm array task (task i -> shard i of SHARDS).
# Submit it with submit.sh (which also queues the merge), or directly:
#   sbatch --array=0-3 --output=out/sweep/logs/sweep-%A_%a.out deploy/slurm/sweep.sbatch
#
# Environment (exported at submission; paths are relative to the submission folder):
#   WALK        the walk binary                      [target/release/walk]
#   SCENARIO    scenario file every run walks        [scenarios/default.toml]
#   RUNS        runs in the whole sweep              [100]
#   SEED        seed of the sweep                    [2026]
#   OUT         sweep folder; this task writes OUT/shard-<i>/{runs.jsonl,summary.json} [out/sweep]
#   SHARDS      shards in the sweep                  [SLURM_ARRAY_TASK_COUNT]
#   SWEEP_ARGS  more `walk sweep` flags, e.g. "--socket-mm 10 --joint-deg 0.2"   []
# Threads: SLURM_CPUS_PER_TASK (sbatch --cpus-per-task), else 1.
#
# The array must be 0-based (--array=0-3). To rerun some shards of a 4-shard sweep, submit just
# those tasks with the count given: SHARDS=4 sbatch --array=1,3 ... deploy/slurm/sweep.sbatch
#SBATCH --job-name=stationarm-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-N}"
walk=${WALK:-target/release/walk}
scenario=${SCENARIO:-scenarios/default.toml}
runs=${RUNS:-100}
seed=${SEED:-2026}
out=${OUT:-out/sweep}
shards=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT unset: give SHARDS}}
threads=${SLURM_CPUS_PER_TASK:-1}
read -r -a extra <<<"${SWEEP_ARGS:-}"

shard=$SLURM_ARRAY_TASK_ID
echo "stationarm sweep: shard $shard/$shards of $runs runs, seed $seed, $threads threads on ${SLURMD_NODENAME:-$HOSTNAME}"
exec "$walk" sweep --scenario "$scenario" --runs "$runs" --seed "$seed" \
    --shard "$shard/$shards" --threads "$threads" -o "$out/shard-$shard" "${extra[@]}"
