#!/usr/bin/env bash
# A category trained from the user's files, end to end: `train shape-space --meshes` and
# `--clouds` write a model that makes the category (found through $DUALPICK_CATEGORIES),
# `objects list`, `register` and `run` take it, and bad input gives a named error and a
# non-zero exit. The files are generated watering cans written as meshes, as a user's would be.
# Usage: user_category_test.sh DUALPICK MODELS_DIR
set -u
bin="$1"
models="$2"
source "$(dirname "$0")/check.sh"

# Four training cans with the grasp file's canonical instance (watering_can_train_09) among them.
"$bin" objects generate --category watering_can --split train --count 10 --out "$tmp/gen" >/dev/null 2>&1 || fail "generate"
mkdir -p "$tmp/meshes" "$tmp/pcd"
for i in 06 07 08 09; do cp "$tmp/gen/watering_can_train_$i.obj" "$tmp/meshes/"; done
sed 's/^category: watering_can$/category: my_can/' "$models/grasps/watering_can.yaml" > "$tmp/my_can.yaml"
train=("$bin" train shape-space --category my_can --grasps "$tmp/my_can.yaml" --canonical-points 150)

"${train[@]}" --meshes "$tmp/meshes" --out "$tmp/cats/shape_spaces/my_can.json" >"$tmp/train.log" 2>&1 \
  || fail "train from meshes: $(tail -1 "$tmp/train.log")"
grep -q "4 training instances, canonical watering_can_train_09" "$tmp/train.log" || fail "train from meshes: not 4 instances about the grasp file's canonical"
export DUALPICK_CATEGORIES="$tmp/cats"
"$bin" objects list 2>/dev/null | grep -q "^my_can .*trained from files" || fail "objects list does not name my_can"

# The same cans as full clouds (PCD), named as the meshes.
"$bin" objects clouds "$tmp"/gen/watering_can_train_0{6,7,8,9}.json --out "$tmp/clouds" --voxel 0.01 >/dev/null 2>&1 || fail "clouds"
for i in 06 07 08 09; do cp "$tmp/clouds/watering_can_train_${i}_full.pcd" "$tmp/pcd/watering_can_train_$i.pcd"; done
"${train[@]}" --clouds "$tmp/pcd/*.pcd" --out "$tmp/cats2/shape_spaces/my_can.json" >"$tmp/train2.log" 2>&1 \
  || fail "train from clouds: $(tail -1 "$tmp/train2.log")"
grep -q "4 training instances" "$tmp/train2.log" || fail "train from clouds: not 4 instances"

# register and run take the new category.
"$bin" register "$tmp/clouds/watering_can_train_07_view0.pcd" --category my_can --json "$tmp/reg.json" >"$tmp/reg.log" 2>&1 \
  || fail "register: $(tail -1 "$tmp/reg.log")"
grep -q '"latent"' "$tmp/reg.json" 2>/dev/null || fail "register's JSON lacks the latent"
cat > "$tmp/my_can_run.yaml" <<YAML
category: my_can
meshes:
  - {file: $tmp/meshes/watering_can_train_07.obj, mass: 0.6}
x: 0.95
y: 0.0
yaw_offset: 1.5708
yaws: [0.0]
protocol: attempts
max_attempts: 1
seed: 1
YAML
"$bin" run "$tmp/my_can_run.yaml" --out "$tmp/run" >"$tmp/run.log" 2>&1 || fail "run: $(tail -1 "$tmp/run.log")"
[ "$(wc -l < "$tmp/run/trials.jsonl" 2>/dev/null)" = 1 ] || fail "run did not write one trial"
grep -q '"instance":"watering_can_train_07"' "$tmp/run/trials.jsonl" 2>/dev/null || fail "the trial is not of the mesh"

# The grasps learned in the floating hand on the training meshes (as training imported them), the
# model trained again on them.
[ -s "$tmp/cats/training/my_can.json" ] || fail "train from meshes wrote no training record"
[ -s "$tmp/cats/grasps/my_can.yaml" ] || fail "train from meshes did not copy the grasp file into the category's folder"
expect_error "train grasps without the mass" "--mass" "$bin" train grasps --category my_can --samples 2 --out "$tmp/learn"
"$bin" train grasps --category my_can --mass 0.6 --samples 2 --jobs 2 --out "$tmp/learn" >"$tmp/learn.log" 2>&1 \
  || fail "train grasps: $(tail -1 "$tmp/learn.log")"
grep -q "learned: left [0-9]*/4, right [0-9]*/4 instances" "$tmp/learn.log" || fail "train grasps did not learn on the 4 meshes"
[ -s "$tmp/learn/report.md" ] || fail "train grasps wrote no report"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); del r['keep_origin']; json.dump(r, open(sys.argv[1], 'w'))" \
  "$tmp/cats/training/my_can.json"
expect_error "a training record without keep_origin" "'keep_origin'" \
  "$bin" train grasps --category my_can --mass 0.6 --samples 2 --out "$tmp/learn3"
DUALPICK_CATEGORIES="$tmp/cats2" expect_error "train grasps on a category from clouds" "clouds" \
  "$bin" train grasps --category my_can --mass 0.6 --samples 2 --out "$tmp/learn2"

# Bad input.
DUALPICK_CATEGORIES="$tmp/nowhere" expect_error "a category in no searched folder" "$tmp/nowhere/shape_spaces" \
  "$bin" register "$tmp/clouds/watering_can_train_07_view0.pcd" --category my_can
printf 'category: my_can\nsplit: test\nyaws: [0.0]\n' > "$tmp/no_meshes.yaml"
expect_error "a category from files without meshes" "meshes" "$bin" run "$tmp/no_meshes.yaml" --out "$tmp/x1"
sed 's/^seed: 1$/seed: 1\npick: {detector: network}/' "$tmp/my_can_run.yaml" > "$tmp/network.yaml"
expect_error "the network detector on a category from files" "pick.detector" "$bin" run "$tmp/network.yaml" --out "$tmp/x2"
printf 'category: watering_can\nsplit: test\nyaws: [0.0]\ndistractors: {kinds: [my_can]}\n' > "$tmp/distractor.yaml"
expect_error "a category from files as a distractor" "distractors.kinds" "$bin" run "$tmp/distractor.yaml" --out "$tmp/x3"
expect_error "a generated family from meshes" "generated family" \
  "$bin" train shape-space --category watering_can --meshes "$tmp/meshes" --grasps "$models/grasps/watering_can.yaml" --out "$tmp/x/shape_spaces/watering_can.json"
expect_error "a grasp file of another category" "'category' is 'watering_can'" \
  "$bin" train shape-space --category my_can --meshes "$tmp/meshes" --grasps "$models/grasps/watering_can.yaml" --out "$tmp/x/shape_spaces/my_can.json"
expect_error "an output not named as the category" "--out" "${train[@]}" --meshes "$tmp/meshes" --out "$tmp/x/shape_spaces/other.json"
expect_error "an output outside a shape_spaces folder" "shape_spaces" "${train[@]}" --meshes "$tmp/meshes" --out "$tmp/x/my_can.json"
expect_error "no grasp file" "--grasps" "$bin" train shape-space --category my_can --meshes "$tmp/meshes" --out "$tmp/x/shape_spaces/my_can.json"
expect_error "a missing folder" "$tmp/none" "${train[@]}" --meshes "$tmp/none" --out "$tmp/x/shape_spaces/my_can.json"
mkdir -p "$tmp/two" "$tmp/nocanon"
cp "$tmp/meshes/watering_can_train_0"{8,9}.obj "$tmp/two/"
expect_error "two meshes" "at least 3" "${train[@]}" --meshes "$tmp/two" --out "$tmp/x/shape_spaces/my_can.json"
cp "$tmp/meshes/watering_can_train_0"{6,7,8}.obj "$tmp/nocanon/"
expect_error "the canonical instance absent" "watering_can_train_09" "${train[@]}" --meshes "$tmp/nocanon" --out "$tmp/x/shape_spaces/my_can.json"
expect_error "a canonical file of another name" "--canonical" \
  "${train[@]}" --meshes "$tmp/nocanon" --canonical "$tmp/meshes/watering_can_train_06.obj" --out "$tmp/x/shape_spaces/my_can.json"
expect_error "--seed with --meshes" "--seed" "${train[@]}" --meshes "$tmp/meshes" --seed 3 --out "$tmp/x/shape_spaces/my_can.json"
expect_error "retraining a category from files without its files" "--meshes" \
  "$bin" train shape-space --category my_can --out "$tmp/x/shape_spaces/my_can.json"
[ -e "$tmp/x/shape_spaces/my_can.json" ] && fail "a refused training wrote its model"
[ "$failures" -eq 0 ] && echo "all user-category CLI checks passed"
exit "$failures"
