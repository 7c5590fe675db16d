#!/usr/bin/env bash
# The main job: installs, builds and runs the demo, which writes results/demo/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/build.sh"
cd "$root"
./build/eval/dualpick demo --out results/demo "$@"
