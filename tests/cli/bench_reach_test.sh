#!/usr/bin/env bash
# dualpick bench reach on a small grid: the JSON has every cell with its counts, the heat map is
# written, the IK with turns about the bars reaches at least what the baseline reaches, a turn of
# the torso reaches a can the arms alone do not (and the pick turns it), and a bad grid is refused
# naming the option. Usage: bench_reach_test.sh DUALPICK
source "$(dirname "$0")/one_cell.sh"
bin="$1"

"$bin" bench reach --category watering_can --x 0.85 1.0 0.15 --y -0.1 0.1 0.2 --yaws 1.5708 0 --instances 1 \
  --json "$tmp/reach.json" --png "$tmp/reach.png" >"$tmp/log" 2>&1 || fail "bench reach exited non-zero: $(tail -3 "$tmp/log")"
[ -s "$tmp/reach.png" ] || fail "no heat map"
python3 - "$tmp/reach.json" <<'PY' || fail "reach.json: $(cat "$tmp/reach.json" | head -c 300)"
import json, sys
r = json.load(open(sys.argv[1]))
assert len(r["cells"]) == 8, len(r["cells"])
assert r["n"] == 8 and 0 <= r["ik_reachable"] <= 8
assert r["ik_reachable"] >= r["ik_reachable_without_turns"]
assert sum(c["ik_reachable"] for c in r["cells"]) == r["ik_reachable"]
for c in r["cells"]:
    assert c["instances"] == 1 and c["ik_reachable"] + sum(c["ik_failures"].values()) == 1, c
assert "provenance" in r
PY
# The cans are reached turned to the robot (yaw pi/2) near the middle, not facing sideways.
python3 -c "
import json, sys
r = json.load(open('$tmp/reach.json'))
turned = sum(c['ik_reachable'] for c in r['cells'] if abs(c['yaw'] - 1.5708) < 1e-6)
sideways = sum(c['ik_reachable'] for c in r['cells'] if abs(c['yaw']) < 1e-6)
sys.exit(0 if turned > sideways else 1)" || fail "reach: the turned cans are not reached more often than the sideways ones"

# Turning the torso: a training can at (0.80, -0.20) turned to the robot is out of the left arm's
# reach with the torso straight and within it turned by -0.2 rad; the grasp executed from there
# holds it, and a pick at (0.90, -0.20) turns the torso and succeeds.
cat >"$tmp/torso.yaml" <<YAML
category: watering_can
split: train
instances: [watering_can_train_00]
x: 0.90
y: -0.20
yaw_offset: 1.5708
yaws: [0.0]
yaw_noise: 0.0
protocol: attempts
max_attempts: 1
pick:
  torso_yaws: [0.2, -0.2, 0.4, -0.4]
YAML
"$bin" bench reach --category watering_can --scenario "$tmp/torso.yaml" --x 0.8 0.8 0.1 --y -0.2 -0.2 0.1 --yaws 1.5708 \
  --instances 1 --execute --json "$tmp/torso.json" >"$tmp/torso.log" 2>&1 || fail "bench reach (torso) exited non-zero: $(tail -3 "$tmp/torso.log")"
python3 -c "
import json, sys
r = json.load(open('$tmp/torso.json'))
sys.exit(0 if r['ik_reachable'] == 1 and r['ik_reachable_without_turns'] == 0 and r['executed'] == {'n': 1, 'succeeded': 1} else 1)" ||
  fail "torso: not reached only with the turn, or not held: $(head -c 400 "$tmp/torso.json")"
"$bin" run "$tmp/torso.yaml" --out "$tmp/torso_run" >"$tmp/torso_run.log" 2>&1 || fail "run (torso) exited non-zero"
grep -q '"success":true' "$tmp/torso_run/trials.jsonl" || fail "torso: the pick failed: $(grep -o '"reason":"[^"]*' "$tmp/torso_run/trials.jsonl")"
grep -q '"torso_turn_rad":-0.2' "$tmp/torso_run/trials.jsonl" || fail "torso: the pick did not turn the torso"

expect_error "grid max under min" "--x" bench reach --category watering_can --x 1.0 0.9 0.05
expect_error "grid off the table" "off the table top" bench reach --category watering_can --y -2.0 0.0 0.5
expect_error "unknown category" "spoon" bench reach --category spoon

finish
