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
#   IMAGE       run walk from this container image instead of WALK (deploy/README.md, "Container
#               image"), e.g. registry.example.com/stationarm:0.1.0 or a .sif file; apptainer
#               needs a .sif or docker://...: a value that is neither an existing file nor a URI
#               is given to it as docker://IMAGE   []
#   CONTAINER   what runs IMAGE: podman (`podman run`) or apptainer (`apptainer exec`)   [podman]
#SBATCH --job-name=stationarm-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

runs=${RUNS:-100}
out=${OUT:-out/sweep}
shards=${SHARDS:-4}
read -r -a extra <<<"${MERGE_ARGS:-}"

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

dirs=()
for ((i = 0; i < shards; i++)); do
    dirs+=("$out/shard-$i")
done
"${walk[@]}" merge "${dirs[@]}" -o "$out/merged" "${extra[@]}"

merged=$(wc -l <"$out/merged/runs.jsonl")
if ((merged != runs)); then
    echo "error: $out/merged/runs.jsonl holds $merged runs, the sweep has $runs" >&2
    exit 1
fi
