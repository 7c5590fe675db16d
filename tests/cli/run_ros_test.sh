#!/usr/bin/env bash
# `dualpick run --backend ros`: one full pick trial over ROS against the fake robot running the
# MuJoCo physics with a test watering can on the table, the pose from the network detector. The
# pick must succeed by the robot's own account, and the fake's ground truth must agree (the can
# lifted); it did in 4/4 runs beside a two-job build. Bad input first: a scenario that needs the
# ground truth is refused naming the key. Needs a ROS master (tests/hardware/with_rosmaster.sh).
# Usage: run_ros_test.sh DUALPICK FAKE_ROBOT
set -u
bin="$1"
fake="$2"
# shellcheck source=fake_robot_env.sh
source "$(dirname "$0")/fake_robot_env.sh"
fail=0

cat > "$tmp/can.yaml" <<YAML
category: watering_can
instances: [watering_can_test_00]
x: 0.95
yaw_offset: 1.5708
yaws: [0.0]
pick: {detector: network}
yaw_noise: -1
protocol: trials
trials: 1
YAML
sed 's/^yaw_noise: -1/yaw_noise: 0.2/' "$tmp/can.yaml" > "$tmp/truth.yaml"
out="$(timeout 60 "$bin" run "$tmp/truth.yaml" --backend ros --out "$tmp/x" 2>&1)"
if [ $? -ne 0 ] && grep -qF "'yaw_noise'" <<<"$out"; then echo "ok   yaw_noise refused on the robot"; else echo "FAIL yaw_noise: $out"; fail=1; fi

"$fake" --config "$root/hardware/config/centauro_ros.yaml" --object watering_can_test_00 --x 0.95 --yaw 1.5708 \
  --object-report "$tmp/object.json" >"$tmp/fake.log" 2>&1 &
fake_pid=$!
printf 'safety: {startup_timeout: 20.0}\n' > "$tmp/ros.yaml"
if ! timeout 240 "$bin" run "$tmp/can.yaml" --backend ros --ros-config "$tmp/ros.yaml" --out "$tmp/out" >"$tmp/run.log" 2>&1; then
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
print("     trial: success %s, failed stage '%s' (%s); stages %s; can lifted %.3f m (fake's truth)"
      % (r["success"], r["failed_stage"], r["reason"], sorted(r["stages"]), lift))
checks = [
    ("one trial recorded", len(lines) == 1),
    ("judged by the robot", r.get("judged_by") == "robot"),
    ("perception to trajectory ran over ROS", all(r["stages"].get(s, {}).get("ok") for s in ("capture", "cloud", "pose", "grasp", "ik", "trajectory"))),
    ("the robot reports the pick a success", r["success"]),
    ("the fake's truth shows the lift", lift >= 0.09),
    ("summary written", json.load(open(tmp + "/out/summary.json"))["trials"] == 1),
]
bad = 0
for name, ok in checks:
    print(("ok   " if ok else "FAIL ") + name)
    bad += 0 if ok else 1
sys.exit(1 if bad else 0)
PY
[ "$fail" -eq 0 ] && echo "PASS" || { echo "FAILED"; exit 1; }
