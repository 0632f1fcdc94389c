#!/usr/bin/env bash
# Renders the reference images of the image tests (tests/references/<scene>.exr): each scene of
# scenes/ at the tests' resolution with many more samples than the tests take. Run it after a
# deliberate change of a scene or of what the renderer computes, and commit the results.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
spp=${SPP:-4096}
"$root/scripts/build.sh" >/dev/null
for scene in cornell-box door corridor glossy; do
  "$root/build/vkskel" --scene "$root/scenes/$scene.gltf" --width 64 --spp "$spp" --seed 1000 \
      --sampling brdf --quiet --out "$root/tests/references/$scene.exr"
  echo "tests/references/$scene.exr: $spp spp"
done
