#!/bin/sh
# A screenshot of `hairvk preview` with its panel, taken under Xvfb with
# ImageMagick's import (Debian: xvfb, xauth, imagemagick):
#   [SIZE=WxH] tools/preview_screenshot.sh [BUILD_DIR] [OUT.png] [SECONDS] [SCENE]
# The window fills a screen of its size; the shot is taken after SECONDS of
# accumulation, then the preview is stopped.
set -eu
build=${1:-build}
out=${2:-docs/images/preview.png}
seconds=${3:-60}
scene=${4:-scenes/furball.json}
size=${SIZE:-900x540}
export build out seconds scene size
xvfb-run -a -s "-screen 0 ${size}x24" sh -c '
  "$build/hairvk" preview "$scene" --res "$size" &
  pid=$!
  sleep "$seconds"
  import -window root "$out"
  kill "$pid"
  wait "$pid" || true'
echo "wrote $out"
