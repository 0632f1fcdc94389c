#!/usr/bin/env bash
# Renders the reference images of the image tests (tests/references/): each scene of scenes/
# (<scene>.exr), the door and corridor without next-event estimation (<scene>-no-nee.exr) and
# each model of the glTF sample folder ../shared/gltf-samples (sample-<name>.exr, the models
# without lights under --background 1) at the tests' resolution with many more samples than the
# tests take. Run it after a deliberate change of a scene or of what the renderer computes, and
# commit the results. ONLY="name ..." limits it to those.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
spp=${SPP:-4096}
samples=$root/../shared/gltf-samples
"$root/scripts/build.sh" >/dev/null

wanted() { [[ -z ${ONLY:-} || " $ONLY " == *" $1 "* ]]; }

for scene in cornell-box door corridor glossy; do
  wanted "$scene" || continue
  "$root/build/vkskel" --scene "$root/scenes/$scene.gltf" --width 64 --spp "$spp" --seed 1000 \
      --sampling brdf --quiet --out "$root/tests/references/$scene.exr"
  echo "tests/references/$scene.exr: $spp spp"
done

# The indirectly lit scenes without next-event estimation (<scene>-no-nee.exr): the reference
# whose per-sample variance the NEE-off image tests take, since a short render of that
# heavy-tailed estimator misjudges its own. Four times the samples: each is much noisier.
for scene in door corridor; do
  wanted "$scene-no-nee" || continue
  "$root/build/vkskel" --scene "$root/scenes/$scene.gltf" --width 64 --spp "$((4 * spp))" \
      --seed 1000 --sampling brdf --no-nee --quiet --out "$root/tests/references/$scene-no-nee.exr"
  echo "tests/references/$scene-no-nee.exr: $((4 * spp)) spp"
done

# name, path under the samples folder, options (as tests/gpu/test_sample_images.cpp has them).
while read -r name path options; do
  wanted "$name" || continue
  # shellcheck disable=SC2086
  "$root/build/vkskel" --scene "$samples/$path" --width 64 --spp "$spp" --seed 1000 \
      --sampling brdf --quiet $options --out "$root/tests/references/sample-$name.exr"
  echo "tests/references/sample-$name.exr: $spp spp"
done <<'LIST'
Triangle Triangle.gltf --background 1
TriangleWithoutIndices TriangleWithoutIndices.gltf --background 1
SimpleMeshes SimpleMeshes.gltf --background 1
Box Box.gltf --background 1
BoxInterleaved BoxInterleaved.glb --background 1
BoxTextured BoxTextured.glb --background 1
TextureCoordinateTest TextureCoordinateTest.glb --background 1
TextureTransformTest TextureTransformTest/TextureTransformTest.gltf --background 1
CornellBox CornellBox.glb
Cubes Cubes.glb
LIST
