#!/bin/sh
# Installs the dependencies, builds hairvk into build/ and writes an image:
# until the renderer lands, a plot of the hair BSDF's lobes (build/lobes.png).
set -eu
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "$(nproc)"
/usr/bin/python3 tools/plot_lobes.py --hairvk build/hairvk --out build/lobes.png
echo "wrote build/lobes.png"
