#!/usr/bin/env bash
# Sets up, builds and runs every test with ctest; then the host unit tests again under
# AddressSanitizer and UndefinedBehaviorSanitizer.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)

"$root/scripts/build.sh" "$root/build"
(cd "$root/build" && ctest --output-on-failure -j "$jobs" --timeout 900)

"$root/scripts/build.sh" "$root/build-asan" -DVKSKEL_SANITIZE=ON -DVKSKEL_GPU_TESTS=OFF
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j "$jobs" -L unit --timeout 900)
