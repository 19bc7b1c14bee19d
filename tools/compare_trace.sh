#!/usr/bin/env bash
# Compares the ray throughput of two hairvk builds on a shared machine:
# runs `hairvk bench trace MODEL --curve CURVE` of each alternately N times
# and prints the best device and CPU rays/s of each, camera and bounce (the
# best of N runs is the least disturbed one). docs/performance.md's log.
# Options after N go to the new build's runs only, so one build can be
# compared with itself under another option (e.g. --tree sah).
#
#   tools/compare_trace.sh OLD_HAIRVK NEW_HAIRVK MODEL CURVE [N=5] [NEW_OPTIONS...]
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: $0 OLD_HAIRVK NEW_HAIRVK MODEL linear|catmull-rom|bspline [N] [NEW_OPTIONS...]" >&2
  exit 2
fi
old=$1 new=$2 model=$3 curve=$4 runs=${5:-5}
shift $(($# < 5 ? $# : 5))
for binary in "$old" "$new"; do
  [ -x "$binary" ] || { echo "$0: $binary is not an executable" >&2; exit 2; }
done
for _ in $(seq "$runs"); do
  for tag in old new; do
    binary=$old options=()
    [ $tag = new ] && binary=$new options=("$@")
    # The result row of the first table: "| MODEL | CURVE | ..." without the header.
    "$binary" bench trace "$model" --curve "$curve" "${options[@]}" | awk -v tag=$tag -F'|' \
      '$3 ~ /^ *(linear|catmull-rom|bspline) *$/ && !done { print tag "|" $0; done = 1 }'
  done
done | python3 -c '
import re, sys
best = {}
for line in sys.stdin:
    tag, row = line.split("|", 1)
    cells = [c.strip() for c in row.split("|")]
    rates = [float(re.match(r"[0-9.]+", c).group()) for c in cells[9:13]]
    best[tag] = [max(a, b) for a, b in zip(best.get(tag, [0.0] * 4), rates)]
missing = [tag for tag in ("old", "new") if tag not in best]
if missing:
    sys.exit("compare_trace.sh: no result rows from the %s build (see its error above)" % " and ".join(missing))
for tag in ("old", "new"):
    print("%s: camera device %.3f, CPU %.3f | bounce device %.3f, CPU %.3f M rays/s (best of runs)" % ((tag,) + tuple(best[tag])))
'
