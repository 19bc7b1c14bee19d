#!/bin/sh
# The Slurm job scripts run by hand (SLURM_ARRAY_TASK_ID set as a job array
# would), and hairvk_farm_check on their result: it passes on the farm's
# render and fails on broken ones, a merge of only 2 of the 4 parts and
# parts that share samples (each part a merge of two renders, consecutive
# parts sharing one). furball.json at 128x128, parts of 2 spp.
#   farm_scripts_test.sh HAIRVK CHECK TOOLS_DIR SCENE
set -eu
hairvk=$1 check=$2 tools=$3 scene=$4
dir=$(mktemp -d /tmp/hairvk-farm-XXXXXX)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
export HAIRVK="$hairvk"
fail() { echo "farm_scripts_test: $*" >&2; exit 1; }

if "$tools/slurm_render.sh" "$scene" . 2 100 2>err.txt; then fail "slurm_render.sh ran outside a job array"; fi
grep -q "runs as a job array task" err.txt || fail "slurm_render.sh outside an array: $(cat err.txt)"
for task in 0 1 2 3; do
  SLURM_ARRAY_TASK_ID=$task "$tools/slurm_render.sh" "$scene" . 2 100 --res 128x128 2>/dev/null
done
"$tools/slurm_merge.sh" . merged.exr
"$hairvk" render "$scene" --res 128x128 --spp 8 --seed 1000 -o reference_a.exr 2>/dev/null
"$hairvk" render "$scene" --res 128x128 --spp 8 --seed 2000 -o reference_b.exr 2>/dev/null
parts="part_0.exr part_1.exr part_2.exr part_3.exr"
# shellcheck disable=SC2086
"$check" merged.exr reference_a.exr reference_b.exr $parts || fail "the farm's render failed the check"

"$hairvk" merge part_0.exr part_1.exr -o half.exr
# shellcheck disable=SC2086
if "$check" half.exr reference_a.exr reference_b.exr $parts; then fail "a merge of 2 of the 4 parts passed"; fi

for seed in 1 2 3 4 5 6; do
  "$hairvk" render "$scene" --res 128x128 --spp 1 --seed 50$seed -o single_$seed.exr 2>/dev/null
done
"$hairvk" merge single_1.exr single_2.exr -o shared_0.exr
"$hairvk" merge single_2.exr single_3.exr -o shared_1.exr
"$hairvk" merge single_4.exr single_5.exr -o shared_2.exr
"$hairvk" merge single_5.exr single_6.exr -o shared_3.exr
if "$check" merged.exr reference_a.exr reference_b.exr shared_0.exr shared_1.exr shared_2.exr shared_3.exr; then
  fail "parts sharing samples passed"
fi
echo "farm_scripts_test: passed"
