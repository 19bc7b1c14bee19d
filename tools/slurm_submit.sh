#!/bin/sh
# Renders SCENE on a Slurm cluster as a job array of TASKS renders of SPP
# samples per pixel each (task i: seed BASE_SEED + i, tools/slurm_render.sh),
# then one job, dependent on all of them succeeding, that merges them into
# OUT_DIR/merged.exr (tools/slurm_merge.sh). Prints the array's and the merge's
# job ids on one line. Extra arguments go to every task's hairvk render.
#   tools/slurm_submit.sh TASKS SPP BASE_SEED SCENE OUT_DIR [hairvk render options]
# OUT_DIR must be on storage every node sees. HAIRVK (the hairvk binary) and
# SBATCH_* variables pass through to the jobs; SLURM_SUBMIT_OPTIONS adds
# sbatch options to both (a partition, an account, a time limit).
set -eu
if [ $# -lt 5 ]; then
  echo "usage: slurm_submit.sh TASKS SPP BASE_SEED SCENE OUT_DIR [hairvk render options]" >&2
  exit 2
fi
tasks=$1 spp=$2 base_seed=$3 scene=$4 out_dir=$5
shift 5
tools=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out_dir"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SLURM_SUBMIT_OPTIONS:-} --array=0-$((tasks - 1)) --output="$out_dir/render_%a.log" \
  "$tools/slurm_render.sh" "$scene" "$out_dir" "$spp" "$base_seed" "$@")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SLURM_SUBMIT_OPTIONS:-} --dependency=afterok:"$array" --output="$out_dir/merge.log" \
  "$tools/slurm_merge.sh" "$out_dir" "$out_dir/merged.exr")
echo "${array} ${merge%%;*}"
