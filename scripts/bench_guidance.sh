#!/usr/bin/env bash
# Skeleton guidance against BRDF sampling (a benchmark, not a test): relMSE against the
# 4096-spp references of tests/references (64 pixels wide) at equal spp, and at equal time (the
# time of brdf at 64 spp, the skeleton's build counted in mis's budget). With SWEEP=1, also the
# sweep of --skeleton-strength s and --c-skel c at equal time on the door and corridor scenes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
bin=$build/vkskel
bench=$build/vkskel_bench
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
scenes=${GUIDE_SCENES:-"door corridor cornell-box"}

# render NAME SCENE OPTIONS...: renders at the references' size, prints relMSE and seconds.
render() {
  local name=$1 scene=$2
  shift 2
  "$bin" --scene "$root/scenes/$scene.gltf" --width 64 --seed 4242 --quiet \
      --out "$out/$name.exr" --stats "$out/$name.json" "$@"
  local err secs guide
  err=$("$bench" relmse "$out/$name.exr" "$root/tests/references/$scene.exr")
  secs=$(sed -n 's/.*"render": \([0-9.e+-]*\).*/\1/p' "$out/$name.json" | head -1)
  guide=$(awk -F: '/"(voxelize|skeleton|importance)": [0-9]/ {gsub(/[ ,]/, "", $2); s += $2} END {printf "%.3f", s}' "$out/$name.json")
  echo "$err $secs $guide"
}

printf '%-12s %-6s %9s %9s %9s %10s %10s %8s\n' scene method "16 spp" "64 spp" "256 spp" "equal time" "vs brdf" "build s"
for scene in $scenes; do
  declare -A err=()
  for method in brdf mis; do
    for spp in 16 64 256; do
      read -r e secs guide < <(render "$scene-$method-$spp" "$scene" --sampling "$method" --spp "$spp")
      err[$method-$spp]=$e
      [[ $method == brdf && $spp == 64 ]] && budget=$secs
      [[ $method == mis ]] && build=$guide
    done
  done
  # Equal time: mis gets brdf's 64-spp render time less its skeleton build.
  mis_time=$(awk -v b="$budget" -v g="$build" 'BEGIN {t = b - g; if (t < 0.05) t = 0.05; print t}')
  read -r e_mis _ _ < <(render "$scene-mis-time" "$scene" --sampling mis --spp 1048576 --time "$mis_time")
  ratio=$(awk -v m="$e_mis" -v b="${err[brdf-64]}" 'BEGIN {printf "%.3f", m / b}')
  printf '%-12s %-6s %9.4g %9.4g %9.4g %10.4g %10s %8s\n' "$scene" brdf "${err[brdf-16]}" "${err[brdf-64]}" "${err[brdf-256]}" "${err[brdf-64]}" 1 -
  printf '%-12s %-6s %9.4g %9.4g %9.4g %10.4g %10s %8s\n' "$scene" mis "${err[mis-16]}" "${err[mis-64]}" "${err[mis-256]}" "$e_mis" "$ratio" "$build"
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
