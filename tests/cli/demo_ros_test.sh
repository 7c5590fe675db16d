#!/usr/bin/env bash
# `dualpick demo --backend ros` end to end against the fake robot: Kinect frame over the
# iai_kinect2 topics and TF, the four dual-arm motions and both hands, a summary with ok = true.
# Needs a ROS master (run through tests/hardware/with_rosmaster.sh).
# Usage: demo_ros_test.sh DUALPICK FAKE_ROBOT
set -u
bin="$1"
fake="$2"
# shellcheck source=fake_robot_env.sh
source "$(dirname "$0")/fake_robot_env.sh"

# Bad input first: clear errors, no hang.
printf 'safety:\n  max_state_aeg: 1\n' > "$tmp/typo.yaml"
out="$(timeout 30 "$bin" demo --backend ros --ros-config "$tmp/typo.yaml" --no-video --out "$tmp/x" 2>&1)"
grep -qF "safety.max_state_aeg" <<<"$out" || { echo "FAIL unknown ROS option not named: $out"; exit 1; }
echo "ok   unknown ROS option named"
out="$(ROS_MASTER_URI=http://127.0.0.1:1 timeout 30 "$bin" demo --backend ros --no-video --out "$tmp/x" 2>&1)"
grep -qF "no ROS master at 'http://127.0.0.1:1'" <<<"$out" || { echo "FAIL missing master not named: $out"; exit 1; }
echo "ok   missing ROS master named"

"$fake" --config "$root/hardware/config/centauro_ros.yaml" >"$tmp/fake.log" 2>&1 &
fake_pid=$!
# The demo waits for the first joint state (startup_timeout); give it room for the fake's start.
printf 'safety: {startup_timeout: 20.0}\n' > "$tmp/ros.yaml"
if ! timeout 120 "$bin" demo --backend ros --ros-config "$tmp/ros.yaml" --no-video --out "$tmp/out" >"$tmp/demo.log" 2>&1; then
  echo "FAIL demo --backend ros exited non-zero:"; tail -20 "$tmp/demo.log"; echo "fake robot:"; tail -5 "$tmp/fake.log"
  exit 1
fi
fail=0
check() {  # check NAME PYTHON-EXPRESSION-ON-s
  if /usr/bin/python3 -c "import json, sys; s = json.load(open('$tmp/out/summary.json')); sys.exit(0 if ($2) else 1)"; then
    echo "ok   $1"
  else
    echo "FAIL $1"; fail=1
  fi
}
check "summary ok" "s['ok'] and s['backend'] == 'ros'"
check "four motions, all ok" "len(s['motions']) == 4 and all(m['ok'] for m in s['motions'])"
check "final errors under 0.01 rad" "all(m['final_error_rad'] < 0.01 for m in s['motions'])"
check "both hands closed and opened" "len(s['hands']) == 4 and all(h['ok'] for h in s['hands'])"
check "a rendered Kinect frame" "s['kinect']['width'] == 512 and s['kinect']['valid_fraction'] > 0.25"
for f in kinect_rgb.png kinect_depth.png kinect_depth16.png; do
  [ -s "$tmp/out/$f" ] && echo "ok   $f written" || { echo "FAIL $f missing"; fail=1; }
done
[ "$fail" -eq 0 ] || { tail -20 "$tmp/demo.log"; exit 1; }
