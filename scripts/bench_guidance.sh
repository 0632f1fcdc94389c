#!/usr/bin/env bash
# Skeleton guidance against BRDF sampling (a benchmark, not a test): relMSE against a reference
# at equal spp, and at equal time (the time of brdf at 64 spp, the skeleton's build counted in
# mis's budget). With SWEEP=1, also the sweep of --skeleton-strength s and --c-skel c at equal
# time on the door and corridor scenes. Every relMSE is the mean over the seeds of GUIDE_SEEDS
# (default 1 2 3): one 64-pixel render is too noisy to rank strategies closer than about 20%.
# GUIDE_WIDTH (default 64, the committed references) sets the image width: at 64 pixels the
# build is a large share of brdf's budget, so equal time favours brdf there.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
bin=$build/vkskel
bench=$build/vkskel_bench
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
scenes=${GUIDE_SCENES:-"door corridor cornell-box"}
seeds=${GUIDE_SEEDS:-"1 2 3"}
# At the default 64 pixels the committed test references serve; at another GUIDE_WIDTH a
# reference of GUIDE_REF_SPP samples (default 4096) is rendered once into the build directory.
width=${GUIDE_WIDTH:-64}
ref_spp=${GUIDE_REF_SPP:-4096}

# reference SCENE: the path of the scene's reference at this width.
reference() {
  if [[ $width == 64 ]]; then echo "$root/tests/references/$1.exr"; return; fi
  local ref="$build/guide-references/$1-$width-$ref_spp.exr"
  if [[ ! -f $ref ]]; then
    mkdir -p "$build/guide-references"
    "$bin" --scene "$root/scenes/$1.gltf" --width "$width" --spp "$ref_spp" --seed 777 \
        --sampling brdf --quiet --out "$ref" >&2
  fi
  echo "$ref"
}

# render_seed SEED NAME SCENE OPTIONS...: one render at the references' size; prints relMSE,
# render seconds and skeleton build seconds.
render_seed() {
  local seed=$1 name=$2 scene=$3
  shift 3
  "$bin" --scene "$root/scenes/$scene.gltf" --width "$width" --seed "$seed" --quiet \
      --out "$out/$name.exr" --stats "$out/$name.json" "$@"
  local err secs guide
  err=$("$bench" relmse "$out/$name.exr" "$(reference "$scene")")
  secs=$(sed -n 's/.*"render": \([0-9.e+-]*\).*/\1/p' "$out/$name.json" | head -1)
  guide=$(awk -F: '/"(voxelize|skeleton|importance)": [0-9]/ {gsub(/[ ,]/, "", $2); s += $2} END {printf "%.3f", s}' "$out/$name.json")
  echo "$err $secs $guide"
}

# render NAME SCENE OPTIONS...: render_seed's three figures, each the mean over the seeds.
render() {
  local seed
  for seed in $seeds; do render_seed "$seed" "$@"; done |
    awk '{e += $1; t += $2; g += $3; n++} END {printf "%.6g %.4f %.3f\n", e / n, t / n, g / n}'
}

printf '%-12s %-6s %9s %9s %9s %10s %10s %8s\n' scene method "16 spp" "64 spp" "256 spp" "equal time" "vs brdf" "build s"
for scene in $scenes; do
  declare -A err=()
  for method in brdf mis; do
    for spp in 16 64 256; do
      read -r e secs guide < <(render "$scene-$method-$spp" "$scene" --sampling "$method" --spp "$spp")
      err[$method-$spp]=$e
      [[ $method == brdf && $spp == 64 ]] && budget=$secs
      [[ $method == mis ]] && build_seconds=$guide
    done
  done
  # Equal time: mis gets brdf's 64-spp render time less its skeleton build.
  mis_time=$(awk -v b="$budget" -v g="$build_seconds" 'BEGIN {t = b - g; if (t < 0.05) t = 0.05; print t}')
  read -r e_mis _ _ < <(render "$scene-mis-time" "$scene" --sampling mis --spp 1048576 --time "$mis_time")
  ratio=$(awk -v m="$e_mis" -v b="${err[brdf-64]}" 'BEGIN {printf "%.3f", m / b}')
  printf '%-12s %-6s %9.4g %9.4g %9.4g %10.4g %10s %8s\n' "$scene" brdf "${err[brdf-16]}" "${err[brdf-64]}" "${err[brdf-256]}" "${err[brdf-64]}" 1 -
  printf '%-12s %-6s %9.4g %9.4g %9.4g %10.4g %10s %8s\n' "$scene" mis "${err[mis-16]}" "${err[mis-64]}" "${err[mis-256]}" "$e_mis" "$ratio" "$build_seconds"
  unset err
done

if [[ "${SWEEP:-0}" == 1 ]]; then
  echo
  echo "sweep at equal time (relMSE of mis / relMSE of brdf at 64 spp):"
  for scene in door corridor; do
    read -r e_brdf budget _ < <(render "$scene-sweep-brdf" "$scene" --sampling brdf --spp 64)
    for s in 1 2 5 10 20; do
      line="$scene s=$s:"
      for c in 0.25 0.5 0.75; do
        read -r _ _ guide < <(render "$scene-probe" "$scene" --sampling mis --spp 1 --skeleton-strength "$s" --c-skel "$c")
        t=$(awk -v b="$budget" -v g="$guide" 'BEGIN {t = b - g; if (t < 0.05) t = 0.05; print t}')
        read -r e _ _ < <(render "$scene-sweep" "$scene" --sampling mis --spp 1048576 --time "$t" --skeleton-strength "$s" --c-skel "$c")
        line="$line  c=$c $(awk -v m="$e" -v b="$e_brdf" 'BEGIN {printf "%.3f", m / b}')"
      done
      echo "  $line"
    done
  done
fi
