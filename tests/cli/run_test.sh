#!/usr/bin/env bash
# dualpick run end to end on one drill cell: the result files appear, every trial is a line of
# trials.jsonl naming its failed stage (or none), the same seed gives the same trials (timings
# aside), also with --jobs 2, --resume runs nothing again, and bad scenarios give named errors.
# Usage: run_test.sh DUALPICK SOURCE_DIR
source "$(dirname "$0")/one_cell.sh"
bin="$1"
src="$2"

for r in a b; do
  "$bin" run "$tmp/one.yaml" --out "$tmp/$r" >"$tmp/$r.log" 2>&1 || fail "run ($r) exited non-zero: $(tail -3 "$tmp/$r.log")"
done
for f in trials.jsonl summary.json report.md success_per_instance.png runtime_per_component.png; do
  [ -s "$tmp/a/$f" ] || fail "run did not write $f"
done
lines=$(wc -l <"$tmp/a/trials.jsonl")
[ "$lines" -ge 1 ] && [ "$lines" -le 2 ] || fail "trials.jsonl has $lines lines, expected 1 or 2"
# Same scenario and seed: the same outcomes and stage sequence (times differ).
[ "$(strip "$tmp/a/trials.jsonl")" = "$(strip "$tmp/b/trials.jsonl")" ] || fail "two runs with the same seed differ"
grep -q '"failed_stage"' "$tmp/a/trials.jsonl" || fail "no failed_stage field"
# --jobs 2: the same trials as one job (only the lines' order may differ).
sed 's/^yaws: \[0.0\]/yaws: [0.0, 0.25]/; s/^max_attempts: 2/max_attempts: 1/' "$tmp/one.yaml" >"$tmp/two.yaml"
"$bin" run "$tmp/two.yaml" --out "$tmp/j1" >"$tmp/j1.log" 2>&1 || fail "run (1 job) exited non-zero: $(tail -3 "$tmp/j1.log")"
"$bin" run "$tmp/two.yaml" --jobs 2 --out "$tmp/j2" >"$tmp/j2.log" 2>&1 || fail "run --jobs 2 exited non-zero: $(tail -3 "$tmp/j2.log")"
[ "$(wc -l <"$tmp/j2/trials.jsonl")" -eq 2 ] || fail "--jobs 2 did not run both cells"
[ "$(strip "$tmp/j1/trials.jsonl" | sort)" = "$(strip "$tmp/j2/trials.jsonl" | sort)" ] || fail "--jobs 2 ran different trials"
# Placements drawn from a region: each trial its own, inside the region, the same for the same
# trial seed.
cat >"$tmp/region.yaml" <<YAML
category: drill
instances: [drill_test_00]
placement: {x: [0.86, 0.94], y: [-0.05, 0.05], yaw: [-0.3, 0.3]}
protocol: trials
trials: 2
seed: 3
YAML
"$bin" run "$tmp/region.yaml" --out "$tmp/r2" >"$tmp/r2.log" 2>&1 || fail "run region exited non-zero: $(tail -3 "$tmp/r2.log")"
"$bin" run "$tmp/region.yaml" --trials 1 --out "$tmp/r1" >"$tmp/r1.log" 2>&1 || fail "run region (1 trial) exited non-zero"
placements() { grep -o '"placement":{[^}]*}' "$1"; }
[ "$(placements "$tmp/r2/trials.jsonl" | sort -u | wc -l)" -eq 2 ] || fail "region: the two trials share a placement: $(placements "$tmp/r2/trials.jsonl")"
[ "$(placements "$tmp/r1/trials.jsonl")" = "$(placements "$tmp/r2/trials.jsonl" | head -1)" ] || fail "region: trial 0 placed differently"
placements "$tmp/r2/trials.jsonl" | awk -F'[:,}]' '{ x=$3; y=$5; w=$7; if (x < 0.86 || x > 0.94 || y < -0.05 || y > 0.05 || w < -0.3 || w > 0.3) bad=1 }
  END { exit bad }' || fail "region: a placement outside the region: $(placements "$tmp/r2/trials.jsonl")"
# --resume: nothing left to run, the file is unchanged.
cp "$tmp/a/trials.jsonl" "$tmp/before.jsonl"
"$bin" run "$tmp/one.yaml" --out "$tmp/a" --resume >/dev/null 2>&1 || fail "resume exited non-zero"
cmp -s "$tmp/before.jsonl" "$tmp/a/trials.jsonl" || fail "resume changed trials.jsonl"

# A bad scenario (YAML text) is refused with a message naming the key.
bad_scenario() {
  local name="$1" needle="$2" yaml="$3"
  printf '%b' "$yaml" >"$tmp/bad.yaml"
  expect_error "$name" "$needle" run "$tmp/bad.yaml" --out "$tmp/bad_out"
}
bad_scenario "unknown key" "bogus_key" 'category: drill\nbogus_key: 1\n'
bad_scenario "bad value" "pick.force_limit" 'category: drill\npick:\n  force_limit: 3\n'
bad_scenario "unknown planner" "nope" 'category: drill\npick:\n  planner: nope\n'
bad_scenario "unknown timing" "pick.timing" 'category: drill\npick:\n  timing: fast\n'
bad_scenario "press of one hand" "pick.press" 'category: drill\npick:\n  press: [0.01]\n'
bad_scenario "negative free-space weight" "pick.free_space_weight" 'category: drill\npick:\n  free_space_weight: -1\n'
bad_scenario "negative unseen weight" "pick.unseen_weight" 'category: drill\npick:\n  unseen_weight: -1\n'
bad_scenario "execute without a bar" "plan.execute" 'task: plan\nplan:\n  protocol: table1\n  execute: true\n'
bad_scenario "plan under task pick" "needs task: plan" 'plan:\n  protocol: table1\n'
bad_scenario "unknown protocol" "plan.protocol" 'task: plan\nplan:\n  protocol: nope\n'
bad_scenario "missing mesh" "meshes\[0\].file" 'category: drill\nmeshes:\n  - {file: no_such_mesh.stl, mass: 1.5}\n'
bad_scenario "mesh without a mass" "meshes\[0\].mass" 'category: drill\nmeshes:\n  - {file: x.stl}\n'
bad_scenario "auto frame and axes" "meshes\[0\].auto_frame" 'category: drill\nmeshes:\n  - {file: x.stl, mass: 1, auto_frame: true, up: y}\n'
bad_scenario "frame check with auto frame" "meshes\[0\].frame_check" 'category: drill\nmeshes:\n  - {file: x.stl, mass: 1, auto_frame: true, frame_check: false}\n'
bad_scenario "scale range without auto frame" "meshes\[0\].scale_range" 'category: drill\nmeshes:\n  - {file: x.stl, mass: 1, scale_range: [0.001, 1]}\n'
bad_scenario "placement and yaws" "cannot be given with 'placement'" \
  'category: drill\nprotocol: trials\ntrials: 2\nyaws: [0.0]\nplacement: {x: [0.8, 0.9], y: [0, 0], yaw: [0, 1]}\n'
bad_scenario "placement min over max" "placement.x" \
  'category: drill\nprotocol: trials\ntrials: 2\nplacement: {x: [0.9, 0.8], y: [0, 0], yaw: [0, 1]}\n'
bad_scenario "placement without yaw" "placement.yaw" 'category: drill\nprotocol: trials\ntrials: 2\nplacement: {x: [0.8, 0.9], y: [0, 0]}\n'
bad_scenario "placement under attempts" "protocol: trials" 'category: drill\nplacement: {x: [0.8, 0.9], y: [0, 0], yaw: [0, 1]}\n'
bad_scenario "torso beyond its range" "pick.torso_yaws" 'category: drill\npick:\n  torso_yaws: [2.0]\n'
bad_scenario "free-space margin" "pick.free_space_margin" 'category: drill\npick:\n  free_space_margin: -1\n'
bad_scenario "unknown category" "known: " 'category: spoon\n'
bad_scenario "object off the table" "off the table top" 'category: drill\nx: 5.0\n'
# On the table but where no arm configuration reaches the grasps (a can side on at y -0.25).
bad_scenario "a cell the arms do not reach" "'yaws\[0\]' (x 0.950, y -0.250, yaw 0.000): the arms reach the true grasps of none" \
  'category: watering_can\nx: 0.95\ny: -0.25\nyaws: [0.0]\n'
# On a table 3 m deep: far beyond what either arm could reach at any torso angle.
printf 'table:\n  depth: 3.0\n' >"$tmp/deep_table.yaml"
bad_scenario "beyond the arms' reach" "beyond the reach of left_hand_palm" 'category: drill\nsim_options: deep_table.yaml\nx: 3.2\n'
bad_scenario "region beyond the reach" "'placement'" \
  'category: drill\nsim_options: deep_table.yaml\nprotocol: trials\ntrials: 2\nplacement: {x: [0.8, 3.0], y: [0, 0], yaw: [0, 1]}\n'
bad_scenario "region off the table" "placement.y" \
  'category: drill\nprotocol: trials\ntrials: 2\nplacement: {x: [0.8, 0.9], y: [-2, 0], yaw: [0, 1]}\n'
bad_scenario "unknown distractor" "distractors.kinds" \
  'category: drill\nprotocol: trials\ntrials: 2\ndistractors: {kinds: [box, spoon]}\n'
bad_scenario "distractor of the own category" "the category to pick" \
  'category: drill\nprotocol: trials\ntrials: 2\ndistractors: {kinds: [drill]}\n'
bad_scenario "distractor count" "distractors.count" 'category: drill\ndistractors: {count: [2, 9]}\n'
bad_scenario "distractors in a plan" "needs task: pick" 'task: plan\nplan:\n  protocol: table1\ndistractors: {}\n'
expect_error "bad shard" "shard" run "$tmp/one.yaml" --shard 3/2 --out "$tmp/w"
# A world file is looked for next to the scenario, not in the working directory.
printf 'category: drill\nsim_options: no_such_world.yaml\n' >"$tmp/bad4.yaml"
expect_error "missing world file" "$tmp/no_such_world.yaml" run "$tmp/bad4.yaml" --out "$tmp/v"

finish
