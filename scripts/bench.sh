#!/usr/bin/env bash
# Benchmarks (not tests): per scene, render throughput and time to first sample; the traversal
# yardstick against Embree on the same rays; the skeleton section; skeleton guidance vs BRDF. Prints a table and one
# JSON object per line. Environment: BENCH_SPP (64), BENCH_WIDTH (512), BENCH_SCENES.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
spp=${BENCH_SPP:-64}
width=${BENCH_WIDTH:-512}
scenes=${BENCH_SCENES:-"cornell-box door corridor glossy"}
"$root/scripts/build.sh" >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

json_lines=()
printf '%-12s %9s %5s %9s %10s %10s %12s  %s\n' scene resolution spp seconds "Mray/s ext" "Mray/s shd" "first sample" device
for scene in $scenes; do
  "$root/build/vkskel" --scene "$root/scenes/$scene.gltf" --width "$width" --spp "$spp" \
      --sampling brdf --quiet --out "$out/$scene.exr" --stats "$out/$scene.json"
  line=$(python3 - "$out/$scene.json" "$scene" <<'PY' 2>/dev/null || true
import json, sys
s = json.load(open(sys.argv[1]))
sec = s["seconds"]
r = sec["render"]
print(json.dumps({"scene": sys.argv[2], "width": s["width"], "height": s["height"], "spp": s["spp"],
  "seconds": round(r, 3), "mrays_extension": round(s["rays"]["extension"] / r * 1e-6, 3),
  "mrays_shadow": round(s["rays"]["shadow"] / r * 1e-6, 3),
  "first_sample_seconds": round(sec["first_sample"], 3), "device": s["device"]["name"],
  "kernel_seconds": {k: round(v, 3) for k, v in s.get("kernels", {}).items()}}))
PY
)
  if [[ -z "$line" ]]; then echo "bench: python3 is needed to read $out/$scene.json" >&2; exit 1; fi
  json_lines+=("$line")
  python3 -c 'import json,sys; d=json.loads(sys.argv[1]); print("%-12s %9s %5d %9.2f %10.2f %10.2f %12.2f  %s" % (d["scene"], "%dx%d" % (d["width"], d["height"]), d["spp"], d["seconds"], d["mrays_extension"], d["mrays_shadow"], d["first_sample_seconds"], d["device"])); k = d["kernel_seconds"]; print("%12s kernels: %s" % ("", "  ".join("%s %.0f%%" % (n[3:], 100 * v / d["seconds"]) for n, v in k.items())))' "$line"
done

echo
echo "traversal yardstick (camera rays + one diffuse bounce, same cores), vs Embree 3 rtcIntersect1:"
if [[ -x "$root/build/vkskel_bench" ]]; then
  for scene in $scenes; do
    json_lines+=("$("$root/build/vkskel_bench" "$root/scenes/$scene.gltf" "$width")")
    echo "  ${json_lines[-1]}"
  done
else
  echo "  skipped: build/vkskel_bench was not built (libembree-dev missing)"
fi

echo
"$root/scripts/bench_skeleton.sh"

echo
echo "skeleton guidance against BRDF sampling (relMSE against 4096-spp references, mean over seeds):"
"$root/scripts/bench_guidance.sh"


echo
printf '%s\n' "${json_lines[@]}"
