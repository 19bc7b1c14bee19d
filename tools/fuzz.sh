#!/bin/sh
# Fuzzes every loader and the command-line parser (tests/fuzz/,
# docs/robustness.md): configures build-fuzz/ with clang and HAIRVK_FUZZ=ON,
# builds the libFuzzer targets and
# their seed corpora, runs the targets side by side for SECONDS each
# (default 60) and prints each one's executions and findings. Inputs that
# crash land in build-fuzz/findings/TARGET/; the exit status is 1 if any
# target found one.
# usage: tools/fuzz.sh [SECONDS]
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-60}
targets="fuzz_hair_file fuzz_scene fuzz_obj_file fuzz_exr fuzz_hdr_file fuzz_pbrt_curves fuzz_merge fuzz_cli"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DHAIRVK_FUZZ=ON >/dev/null
# shellcheck disable=SC2086
cmake --build build-fuzz -j 2 --target $targets fuzz_corpus
for target in $targets; do
  findings="build-fuzz/findings/$target"
  rm -rf "$findings"
  mkdir -p "$findings"
  # An input that takes 10 s is a finding too (a hang), and so is one that
  # needs more than 4 GB: the largest EXR hairvk reads, 16384 x 16384, needs 3.
  { status=0
    "build-fuzz/$target" "build-fuzz/corpus/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$findings/" >"build-fuzz/$target.log" 2>&1 || status=$?
    echo "$status" >"build-fuzz/$target.status"; } &
done
wait
found=0
for target in $targets; do
  findings="build-fuzz/findings/$target"
  log="build-fuzz/$target.log"
  status=$(cat "build-fuzz/$target.status")
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  crashes=$(find "$findings" -type f | wc -l)
  echo "$target: ${executions:-?} executions in ${seconds} s, exit $status, $crashes finding(s) in $findings (log: $log)"
  if [ "$status" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    found=1
    grep -m 5 -E "ERROR|runtime error|SUMMARY|terminate called|what\(\)" "$log" || true
  fi
done
exit $found
