#!/usr/bin/env bash
# A category trained from files, end to end, as a user with their own meshes would do it. The
# meshes are the watering-can family's, written by `objects generate` (12 training cans, the 6
# test cans held out); the grasp file is the family's canonical motion under another name. The
# category `user_can` is trained from the training meshes (`train shape-space --meshes`) and picked
# on the test meshes with the watering_can_sim protocol; the built-in family on the same meshes is
# the baseline.
#
#   scripts/user_category.sh OUT [--jobs J] [--seeds "1 2 3"]
#
# OUT gets train.log, user_can_seedK.json and watering_can_seedK.json (the runs' summaries) and
# summary.json; the meshes, the model and the runs go to build/user_category/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 1 ] || { sed -n '2,12p' "$0"; exit 2; }
out="$1"
shift
jobs="$(nproc)"
seeds="1 2 3"
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs="$2"; shift ;;
    --seeds) seeds="$2"; shift ;;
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
"$bin" train shape-space --category user_can --meshes "$work/meshes_train" --grasps "$work/user_can.yaml" --keep-origin \
  --out "$work/models/shape_spaces/user_can.json" 2>&1 | tee "$out/train.log" | tail -3
export DUALPICK_CATEGORIES="$work/models"

for category in user_can watering_can; do
  {
    echo "# The test cans' meshes (objects generate --split test), watering_can_sim's protocol."
    echo "category: $category"
    echo "meshes:"
    for m in "$work"/meshes_test/*.obj; do
      # The built-in family's frame check would compare with its own model: not what is measured here.
      echo "  - {file: $m, mass: 0.6$([ "$category" = watering_can ] && echo ', frame_check: false')}"
    done
    echo "x: 0.95"
    echo "y: 0.0"
    echo "yaw_offset: 1.5708"
    echo "yaws: [0.25, 0.0, -0.25]"
    echo "yaw_noise: 0.2"
    echo "protocol: attempts"
    echo "max_attempts: 4"
  } > "$work/${category}_meshes.yaml"
  for seed in $seeds; do
    "$bin" run "$work/${category}_meshes.yaml" --seed "$seed" --jobs "$jobs" --out "$work/runs/${category}_seed$seed" >/dev/null
    cp "$work/runs/${category}_seed$seed/summary.json" "$out/${category}_seed$seed.json"
  done
done
python3 - "$out" $seeds <<'PY'
import json, sys
out, seeds = sys.argv[1], sys.argv[2:]
rows = {}
for category in ("user_can", "watering_can"):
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
