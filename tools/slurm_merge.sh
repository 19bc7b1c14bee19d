#!/bin/sh
# The job after a render array (tools/slurm_submit.sh submits it with
# --dependency=afterok, so it runs once every task succeeded): merges
# OUT_DIR/part_*.exr, weighted by their spp, into MERGED.exr.
#   sbatch --dependency=afterok:ARRAY_JOB tools/slurm_merge.sh OUT_DIR MERGED.exr
# HAIRVK names the hairvk binary (default: hairvk on PATH).
#SBATCH --job-name=hairvk-merge
#SBATCH --cpus-per-task=1
set -eu
if [ $# -ne 2 ]; then
  echo "usage: slurm_merge.sh OUT_DIR MERGED.exr" >&2
  exit 2
fi
out_dir=$1 merged=$2
set -- "$out_dir"/part_*.exr
[ -e "$1" ] || { echo "slurm_merge.sh: no $out_dir/part_*.exr to merge" >&2; exit 2; }
exec "${HAIRVK:-hairvk}" merge "$@" -o "$merged"
