#!/usr/bin/env bash
# `dualpick run --backend ros`: one full pick trial over ROS against the fake robot running the
# MuJoCo physics with a two-handed drill on the desk-height table. The trial must run every
# stage it reaches over the ROS topics, and when the robot's own account says success the
# fake's ground truth must agree (the drill lifted). Bad input first: a scenario that needs the
# ground truth is refused naming the key. Needs a ROS master (tests/hardware/with_rosmaster.sh).
# Usage: run_ros_test.sh DUALPICK FAKE_ROBOT
set -u
bin="$1"
fake="$2"
# shellcheck source=fake_robot_env.sh
source "$(dirname "$0")/fake_robot_env.sh"
fail=0

cat > "$tmp/drill.yaml" <<YAML
category: drill
sim_options: $root/scenarios/worlds/desk_table.yaml
instances: [drill_test_00]
x: 0.90
yaws: [0.0]
yaw_noise: -1
protocol: trials
trials: 1
YAML
sed 's/^yaw_noise: -1/yaw_noise: 0.2/' "$tmp/drill.yaml" > "$tmp/truth.yaml"
out="$(timeout 60 "$bin" run "$tmp/truth.yaml" --backend ros --out "$tmp/x" 2>&1)"
if [ $? -ne 0 ] && grep -qF "'yaw_noise'" <<<"$out"; then echo "ok   yaw_noise refused on the robot"; else echo "FAIL yaw_noise: $out"; fail=1; fi

"$fake" --config "$root/hardware/config/centauro_ros.yaml" --object drill_test_00 --x 0.90 --yaw 0 \
  --sim-options "$root/scenarios/worlds/desk_table.yaml" --object-report "$tmp/object.json" >"$tmp/fake.log" 2>&1 &
fake_pid=$!
printf 'safety: {startup_timeout: 20.0}\n' > "$tmp/ros.yaml"
if ! timeout 240 "$bin" run "$tmp/drill.yaml" --backend ros --ros-config "$tmp/ros.yaml" --out "$tmp/out" >"$tmp/run.log" 2>&1; then
  echo "FAIL run --backend ros exited non-zero:"; tail -20 "$tmp/run.log"; echo "fake robot:"; tail -5 "$tmp/fake.log"
  exit 1
fi
kill "$fake_pid"; wait "$fake_pid" 2>/dev/null; fake_pid=""
tail -2 "$tmp/run.log"
/usr/bin/python3 - "$tmp" <<'PY' || fail=1
import json, sys
tmp = sys.argv[1]
lines = open(tmp + "/out/trials.jsonl").read().splitlines()
r = json.loads(lines[0])
obj = json.load(open(tmp + "/object.json"))
lift = obj["highest_z"] - obj["rest_z"]
print("     trial: success %s, failed stage '%s' (%s); stages %s; drill lifted %.3f m (fake's truth)"
      % (r["success"], r["failed_stage"], r["reason"], sorted(r["stages"]), lift))
checks = [
    ("one trial recorded", len(lines) == 1),
    ("judged by the robot", r.get("judged_by") == "robot"),
    ("perception to trajectory ran over ROS", all(r["stages"].get(s, {}).get("ok") for s in ("capture", "cloud", "pose", "grasp", "ik", "trajectory"))),
    ("the reach was executed (approach reached)", "approach" in r["stages"]),
    ("a robot-reported success is a real lift", (not r["success"]) or lift >= 0.09),
    ("summary written", json.load(open(tmp + "/out/summary.json"))["trials"] == 1),
]
bad = 0
for name, ok in checks:
    print(("ok   " if ok else "FAIL ") + name)
    bad += 0 if ok else 1
sys.exit(1 if bad else 0)
PY
[ "$fail" -eq 0 ] && echo "PASS" || { echo "FAILED"; exit 1; }
