#!/usr/bin/env bash
# The main job: installs, builds and runs the watering-can pick trials of the D6.4 protocol
# (scenarios/watering_can_sim.yaml); writes results/runs/watering_can_sim/<date-time>/ (trials.jsonl,
# summary.json, report.md and its plots; a new folder each time, so no earlier run is touched).
# Extra arguments go to `dualpick run` (--video, --trials N, --seed S). Trials run on as many
# threads as the machine has cores (JOBS overrides).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/build.sh"
cd "$root"
out=results/runs/watering_can_sim/$(date +%Y%m%d-%H%M%S)
./build/eval/dualpick run scenarios/watering_can_sim.yaml --out "$out" --jobs "${JOBS:-$(nproc)}" "$@"
echo "report: $root/$out/report.md"
