#!/usr/bin/env bash
# The skeleton section of the benchmark: seconds per stage on the synthetic volumes at 64³,
# 128³ and 256³ (vkskel_bench_skeleton), peak memory, nodes and edges, and scikit-image's 3D
# thinning on the same void volumes as a yardstick (in a venv of its own under the build
# directory; skipped with a note when Python or pip is not there). The opening function Ω is
# probed inside LOC₁ at the edges that need it, so its time is in that column.
#   scripts/bench_skeleton.sh [BUILD_DIR] [SIZES...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
sizes=${*:-64 128 256}
volumes="boxes rooms torus pillars maze blobs"
threads=${VKSKEL_BENCH_THREADS:-$(nproc)}

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" --target vkskel_bench_skeleton >/dev/null
bench="$build/skeleton/vkskel_bench_skeleton"

# The yardstick's environment: numpy and scikit-image in build/bench-venv.
python=""
venv="$build/bench-venv"
if command -v python3 >/dev/null; then
  if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import skimage" 2>/dev/null; then
    python3 -m venv "$venv" >/dev/null 2>&1 && "$venv/bin/pip" install -q scikit-image >/dev/null 2>&1 || true
  fi
  "$venv/bin/python" -c "import skimage" 2>/dev/null && python="$venv/bin/python"
fi
[[ -n "$python" ]] || echo "note: scikit-image yardstick skipped (no python3, or pip could not install scikit-image)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/skimage_thin.py" <<'PY'
import sys, time
import numpy as np
from skimage.morphology import skeletonize
nx, ny, nz = (int(v) for v in sys.argv[2].split("x"))
volume = np.fromfile(sys.argv[1], dtype=np.uint8).reshape(nz, ny, nx)
cpu, wall = time.process_time(), time.perf_counter()
skeleton = skeletonize(volume.astype(bool))
print(f"{time.perf_counter() - wall:.3f}\t{time.process_time() - cpu:.3f}\t{int(np.count_nonzero(skeleton))}")
PY

echo "threads: $threads; seconds are wall clock (cpu in brackets: all threads); the machine may be shared"
printf "%-8s %-12s %9s | %6s %6s %6s %6s %6s %6s %6s %6s | %13s %9s %6s %6s | %s\n" \
  volume grid void vox complex dates D LOC1+Om thin graph nodegrid "skeleton(cpu)" peak_MiB nodes edges "skimage wall(cpu) voxels"
declare -A total
for n in $sizes; do
  for v in $volumes; do
    raw="$work/$v-$n.raw"
    line=$("$bench" "$v" "$n" --threads "$threads" --void-out "$raw" 2>/dev/null | tail -1)
    cpu=$("$bench" "$v" "$n" --threads "$threads" --cpu 2>/dev/null | tail -1 | cut -f12)
    IFS=$'\t' read -r name grid voids vox complex dates dist loc1 thin graph nodegrid skel nodes edges iters peak betti <<<"$line"
    yard="-"
    if [[ -n "$python" ]]; then
      yard=$("$python" "$work/skimage_thin.py" "$raw" "$grid" 2>/dev/null | awk -F'\t' '{printf "%s (%s) %s", $1, $2, $3}') || yard="failed"
    fi
    rm -f "$raw"
    total[$n]=$(awk -v a="${total[$n]:-0}" -v b="$skel" 'BEGIN{print a + b}')
    printf "%-8s %-12s %9s | %6s %6s %6s %6s %6s %6s %6s %6s | %6s (%5s) %9s %6s %6s | %s\n" \
      "$name" "$grid" "$voids" "$vox" "$complex" "$dates" "$dist" "$loc1" "$thin" "$graph" "$nodegrid" "$skel" "$cpu" "$peak" "$nodes" "$edges" "$yard"
  done
done
if [[ -n "${total[128]:-}" && -n "${total[256]:-}" ]]; then
  awk -v a="${total[128]}" -v b="${total[256]}" 'BEGIN{printf "skeleton seconds, all volumes: 128^3 %.3f, 256^3 %.3f, ratio %.2f (linear time: about 8)\n", a, b, b / a}'
fi
