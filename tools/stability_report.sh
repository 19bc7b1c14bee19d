#!/bin/sh
# The stability suite (tests/test_stability.cpp, docs/stability.md) at the
# benchmark's sizes: every case at 64x64, the dense model at 1M segments,
# float on the GPU (the device the Vulkan context picks) against double on
# the CPU. Builds test_stability in BUILD_DIR (default build) and prints one
# table row per case; the full log is BUILD_DIR/stability_report.log. Exit
# status 1 if any case fails.
# usage: tools/stability_report.sh [BUILD_DIR]
set -eu
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" -j 2 --target test_stability >/dev/null
log="$build/stability_report.log"
status=0
HAIRVK_STABILITY_FULL=1 "$build/tests/test_stability" >"$log" 2>&1 || status=$?
echo "| case | image x spp | segments | worst \|z\| (limit) | summed z (limit) | error of the mean | bias resolved | non-finite GPU / CPU | GPU s | CPU s |"
echo "|---|---|---|---|---|---|---|---|---|---|"
grep '^| ' "$log"
# gtest names each failure twice (as it ends and in the summary).
grep -E '^\[  FAILED  \] .*, where' "$log" | sed 's/ ([0-9]* ms)$//' | sort -u || true
exit $status
