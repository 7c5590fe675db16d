#!/usr/bin/env bash
# dualpick train grasps, bench grasp-sampling and bench ral-table1 end to end, small: the report
# and per-instance records appear, --resume keeps finished instances, the same seed gives the
# same records, bad grasp files and options give named errors and a non-zero exit.
# Usage: train_grasps_test.sh DUALPICK MODELS_DIR
set -u
bin="$1"
models="$2"
source "$(dirname "$0")/check.sh"
learn() { "$bin" train grasps --category watering_can --instances 2 --samples 4 --no-retrain "$@"; }

learn --out "$tmp/a" >"$tmp/a.log" 2>&1 || fail "train grasps exited non-zero: $(tail -1 "$tmp/a.log")"
for f in report.json report.md instances/watering_can_train_00.json instances/watering_can_train_01.json \
         pictures/watering_can_train_00_left.png pictures/watering_can_train_01_right.png; do
  [ -s "$tmp/a/$f" ] || fail "train grasps did not write $f"
done
grep -q '"instances_learned"' "$tmp/a/report.json" || fail "report.json has no per-hand summary"
grep -q '"provenance"' "$tmp/a/report.json" || fail "report.json has no provenance"
learn --out "$tmp/b" >/dev/null 2>&1 || fail "second run"
cmp -s "$tmp/a/instances/watering_can_train_01.json" "$tmp/b/instances/watering_can_train_01.json" ||
  grep -v '"seconds"\|"sim_s"' "$tmp/a/instances/watering_can_train_01.json" | diff -q - <(grep -v '"seconds"\|"sim_s"' "$tmp/b/instances/watering_can_train_01.json") >/dev/null ||
  fail "the same seed learned differently"
learn --out "$tmp/a" --resume >"$tmp/resume.log" 2>&1 || fail "--resume exited non-zero"
[ "$(grep -c 'kept from' "$tmp/resume.log")" -eq 2 ] || fail "--resume did not keep both finished instances"

"$bin" bench grasp-sampling --category drill --instances 1 --samples 3 --hand right --json "$tmp/s.json" >/dev/null 2>&1 ||
  fail "bench grasp-sampling exited non-zero"
grep -q '"functional_rate"' "$tmp/s.json" || fail "bench grasp-sampling wrote no rates"

"$bin" bench ral-table1 --category spray_bottle --instances 6 --folds 1 --samples 2 --json "$tmp/ral.json" >"$tmp/ral.log" 2>&1 ||
  fail "bench ral-table1 exited non-zero: $(tail -1 "$tmp/ral.log")"
for key in '"learned"' '"baseline"' '"grasp_rate"' '"functional_rate"' '"per_case"' '"ral"'; do
  grep -q "$key" "$tmp/ral.json" || fail "ral-table1 JSON has no $key"
done
grep -q "RA-L 2018" "$tmp/ral.log" || fail "ral-table1 printed no RA-L row"

sed 's/^  - name: top_handle+rear_handle/  - name: top_handle+rear_handle\n    hands: 2/' "$models/grasps/watering_can.yaml" > "$tmp/unknown.yaml"
expect_error "unknown field" "variants[0].hands" learn --grasps "$tmp/unknown.yaml" --out "$tmp/x"
sed '/^    right:/,$d' "$models/grasps/watering_can.yaml" > "$tmp/nohand.yaml"
expect_error "missing hand" "variants[0].right: missing" learn --grasps "$tmp/nohand.yaml" --out "$tmp/x"
sed 's/function: region/function: hold/' "$models/grasps/watering_can.yaml" > "$tmp/nofunction.yaml"
expect_error "no functional constraint" "no functional constraint" learn --grasps "$tmp/nofunction.yaml" --out "$tmp/x"
sed '0,/anchor: \[/s/anchor: \[[^]]*\]/anchor: [3, 0, 0.3]/' "$models/grasps/watering_can.yaml" > "$tmp/outside.yaml"
expect_error "anchor outside" "bounding box" learn --grasps "$tmp/outside.yaml" --out "$tmp/x"
expect_error "instances need no-retrain" "--no-retrain" "$bin" train grasps --category watering_can --instances 2 --out "$tmp/x"
expect_error "init overwrites" "exists" "$bin" train grasps --category watering_can --init --grasps "$models/grasps/watering_can.yaml"
expect_error "unknown category" "teapot" "$bin" train grasps --category teapot
expect_error "ral-table1 category" "watering_can" "$bin" bench ral-table1 --category watering_can
expect_error "ral-table1 odd count" "even" "$bin" bench ral-table1 --category drill --instances 7

[ "$failures" -eq 0 ] && echo "all train grasps checks passed"
exit $((failures > 0))
