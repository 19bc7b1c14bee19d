#!/bin/sh
# Installs the dependencies, builds hairvk into build/, renders the default
# scene on the CPU reference renderer (build/furball.png) and plots the hair
# BSDF's lobes (build/lobes.png).
set -eu
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "$(nproc)"
build/hairvk render scenes/furball.json -o build/furball.png --res 256x256 --spp 16 --device cpu
/usr/bin/python3 tools/plot_lobes.py --hairvk build/hairvk --out build/lobes.png
echo "wrote build/furball.png and build/lobes.png"
