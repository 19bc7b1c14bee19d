#!/bin/sh
# One task of a Slurm job array (tools/slurm_submit.sh submits it): renders
# SCENE with SPP samples per pixel and seed BASE_SEED + $SLURM_ARRAY_TASK_ID
# to OUT_DIR/part_<task>.exr, so every task draws samples independent of the
# others'. Extra arguments go to hairvk render (--res, --device, ...).
#   sbatch --array=0-3 tools/slurm_render.sh SCENE OUT_DIR SPP BASE_SEED [hairvk render options]
# HAIRVK names the hairvk binary (default: hairvk on PATH).
#SBATCH --job-name=hairvk-render
#SBATCH --cpus-per-task=1
set -eu
if [ $# -lt 4 ]; then
  echo "usage: slurm_render.sh SCENE OUT_DIR SPP BASE_SEED [hairvk render options]" >&2
  exit 2
fi
scene=$1 out_dir=$2 spp=$3 base_seed=$4
shift 4
task=${SLURM_ARRAY_TASK_ID:?slurm_render.sh runs as a job array task (sbatch --array), which sets SLURM_ARRAY_TASK_ID}
seed=$((base_seed + task))
exec "${HAIRVK:-hairvk}" render "$scene" -o "$out_dir/part_$task.exr" --spp "$spp" --seed "$seed" "$@"
