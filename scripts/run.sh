#!/usr/bin/env bash
# Sets up, builds and renders the Cornell box to out/cornell-box.exr and .png.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
VKSKEL_TARGETS=vkskel "$root/scripts/build.sh"
mkdir -p "$root/out"
"$root/build/vkskel" --scene "$root/scenes/cornell-box.gltf" --out "$root/out/cornell-box.exr" "$@"
"$root/build/vkskel" --scene "$root/scenes/cornell-box.gltf" --out "$root/out/cornell-box.png" --quiet "$@"
echo "rendered: $root/out/cornell-box.exr and $root/out/cornell-box.png"
