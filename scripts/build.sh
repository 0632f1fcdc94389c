#!/usr/bin/env bash
# Configures and builds vkskel into build/ (or $1), after installing what is missing; further
# arguments go to cmake's configure step. VKSKEL_TARGETS limits what is built (default: all).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
"$root/scripts/setup.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" ${VKSKEL_TARGETS:+--target $VKSKEL_TARGETS}
