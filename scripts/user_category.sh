#!/usr/bin/env bash
# A category trained from files, end to end, as a user with their own meshes would do it. The
# meshes are the watering-can family's, written by `objects generate` (12 training cans, the 6
# test cans held out); the grasp file is the family's canonical motion under another name. The
# category `user_can` is trained from the training meshes (`train shape-space --meshes`), picked on
# the test meshes with the watering_can_sim protocol, its grasps then learned in the floating hand
# (`train grasps`) and picked again; the built-in family on the same meshes is the baseline.
#
#   scripts/user_category.sh OUT [--jobs J] [--seeds "1 2 3"] [--quick]
#
# --quick: one seed, 3 cells per run, 6 samples per hand (a smoke run, not a measurement).
#
# OUT gets the runs' summaries (CASE_seedK.json: user_can_transferred, user_can_learned,
# watering_can) and summary.json (first-attempt successes per case and mesh, the training and
# learning times); the meshes, the model, the logs and the runs go to build/user_category/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 1 ] || { sed -n '2,15p' "$0"; exit 2; }
out="$1"
shift
jobs="$(nproc)"
seeds="1 2 3"
run_args=()
learn_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs="$2"; shift ;;
    --seeds) seeds="$2"; shift ;;
    --quick) seeds="1"; run_args=(--trials 3); learn_args=(--samples 6) ;;
    *) echo "user_category.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
bin="$root/build/eval/dualpick"
work="$root/build/user_category"
rm -rf "$work"
mkdir -p "$work"/{meshes_train,meshes_test,models/shape_spaces} "$out"

for split in train test; do
  "$bin" objects generate --category watering_can --split "$split" --out "$work/gen_$split" >/dev/null
  cp "$work/gen_$split"/*.obj "$work/meshes_$split/"
done
sed 's/^category: watering_can$/category: user_can/' "$root/models/grasps/watering_can.yaml" > "$work/user_can.yaml"
# The family's motion is in its instances' own frame, origin on the resting plane: --keep-origin.
t0=$(date +%s)
"$bin" train shape-space --category user_can --meshes "$work/meshes_train" --grasps "$work/user_can.yaml" --keep-origin \
  --out "$work/models/shape_spaces/user_can.json" > "$work/train.log" 2>&1
train_s=$(( $(date +%s) - t0 ))
export DUALPICK_CATEGORIES="$work/models"

scenario() {  # scenario CATEGORY: the test meshes under watering_can_sim's protocol
  echo "# The test cans' meshes (objects generate --split test), watering_can_sim's protocol."
  echo "category: $1"
  echo "meshes:"
  for m in "$work"/meshes_test/*.obj; do
    # The built-in family's frame check would compare with its own model: not what is measured here.
    echo "  - {file: $m, mass: 0.6$([ "$1" = watering_can ] && echo ', frame_check: false')}"
  done
  printf 'x: 0.95\ny: 0.0\nyaw_offset: 1.5708\nyaws: [0.25, 0.0, -0.25]\nyaw_noise: 0.2\nprotocol: attempts\nmax_attempts: 4\n'
}
runs() {  # runs CASE CATEGORY
  scenario "$2" > "$work/$1.yaml"
  for seed in $seeds; do
    "$bin" run "$work/$1.yaml" --seed "$seed" --jobs "$jobs" --out "$work/runs/$1_seed$seed" "${run_args[@]}" >/dev/null
    cp "$work/runs/$1_seed$seed/summary.json" "$out/$1_seed$seed.json"
  done
}
runs user_can_transferred user_can
t0=$(date +%s)
"$bin" train grasps --category user_can --mass 0.6 --jobs "$jobs" --out "$work/learning" "${learn_args[@]}" > "$work/learn.log" 2>&1
learn_s=$(( $(date +%s) - t0 ))
tail -1 "$work/learn.log"
runs user_can_learned user_can
runs watering_can watering_can
command="scripts/user_category.sh $out --jobs $jobs$([ "$seeds" = "1 2 3" ] || echo " --seeds \"$seeds\"")"
python3 - "$out" "$train_s" "$learn_s" "$jobs" "$command" "$("$bin" --version)" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" $seeds <<'PY'
import json, sys
out, train_s, learn_s, jobs, command, commit, date = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), *sys.argv[5:8]
seeds = sys.argv[8:]
rows = {"provenance": {"command": command, "commit": commit, "date": date},
        "train_shape_space_s": train_s, "train_grasps_s": learn_s, "jobs": jobs}
for category in ("user_can_transferred", "user_can_learned", "watering_can"):
    cells = first = 0
    per_instance = {}
    for s in seeds:
        d = json.load(open(f"{out}/{category}_seed{s}.json"))
        for name, i in d["per_instance"].items():
            hits = sum(o["first_attempt_success"] for o in i["orientations"].values())
            n = len(i["orientations"])
            cells += n
            first += hits
            a, b = per_instance.get(name, (0, 0))
            per_instance[name] = (a + hits, b + n)
    rows[category] = {"cells": cells, "first_attempt_successes": first, "seeds": [int(s) for s in seeds],
                      "per_instance": {k: {"first_attempt_successes": a, "cells": b} for k, (a, b) in per_instance.items()}}
    print(f"{category}: first attempt {first}/{cells}; " + ", ".join(f"{k[-2:]} {a}/{b}" for k, (a, b) in sorted(per_instance.items())))
json.dump(rows, open(f"{out}/summary.json", "w"), indent=1)
PY
