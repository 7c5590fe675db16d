#!/usr/bin/env bash
# Configures and builds dualpick into build/ (Release, warnings as errors when DUALPICK_WERROR=ON).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DDUALPICK_WERROR="${DUALPICK_WERROR:-ON}" >/dev/null
cmake --build "$root/build" -j"${JOBS:-2}"
