#!/bin/sh
# Installs hairvk's build and test dependencies from Debian 12 packages
# (libpng-dev writes PNG files; libembree-dev for the optional Embree comparison of `hairvk bench trace`;
# clang and its sanitizer runtimes for tools/fuzz.sh's libFuzzer targets;
# python3-jsonschema for the test that checks docs/scene.schema.json against
# the scenes, tools.scene_schema; libcli11-dev, header-only, for the command
# line's parser).
set -eu
packages="cmake ninja-build g++ pkg-config libglm-dev libvulkan-dev vulkan-validationlayers
  mesa-vulkan-drivers glslang-tools spirv-tools libglfw3-dev libopenexr-dev libpng-dev nlohmann-json3-dev libgtest-dev
  python3 python3-numpy python3-matplotlib python3-jsonschema
  libembree-dev
  libimgui-dev xvfb xauth
  libcli11-dev
  clang libclang-rt-14-dev"
if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
# shellcheck disable=SC2086
$sudo apt-get install -y -qq --no-install-recommends $packages
