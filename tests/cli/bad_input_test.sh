#!/usr/bin/env bash
# Bad input to the dualpick program: a non-zero exit and a message naming the file, field or
# value; no crash, and an existing output file survives. Usage: bad_input_test.sh DUALPICK URDF
set -u
bin="$1"
urdf="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0

# expect_error NAME NEEDLE CMD...: CMD must exit non-zero (not by a signal) and print NEEDLE.
expect_error() {
  local name="$1" needle="$2"
  shift 2
  local out rc
  out="$("$@" 2>&1)"
  rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -ge 128 ]; then
    echo "FAIL $name: exit code $rc"; echo "$out" | tail -3; failures=$((failures + 1)); return
  fi
  if ! grep -qF -- "$needle" <<<"$out"; then
    echo "FAIL $name: message does not name '$needle':"; echo "$out" | tail -3; failures=$((failures + 1)); return
  fi
  echo "ok   $name (exit $rc)"
}

echo "previous output" > "$tmp/keep.xml"

expect_error "missing options file" "$tmp/none.yaml" "$bin" model mjcf --options "$tmp/none.yaml" --out "$tmp/keep.xml"

printf 'table:\n  heigth: 0.9\n' > "$tmp/typo.yaml"
expect_error "unknown option key" "table.heigth" "$bin" model mjcf --options "$tmp/typo.yaml" --out "$tmp/keep.xml"

printf 'physics: [1, 2\n' > "$tmp/broken.yaml"
expect_error "malformed options YAML" "$tmp/broken.yaml" "$bin" model mjcf --options "$tmp/broken.yaml" --out "$tmp/keep.xml"

printf 'urdf: %s\n' "$tmp/absent.urdf" > "$tmp/absent.yaml"
expect_error "missing URDF" "$tmp/absent.urdf" "$bin" model mjcf --options "$tmp/absent.yaml" --out "$tmp/keep.xml"

printf '<robot name="x"><link name="a"></robot>\n' > "$tmp/bad.urdf"
printf 'urdf: %s\n' "$tmp/bad.urdf" > "$tmp/bad.yaml"
expect_error "malformed URDF" "$tmp/bad.urdf" "$bin" model mjcf --options "$tmp/bad.yaml" --out "$tmp/keep.xml"

# A URDF that parses but cannot be simulated: a moving link without mass.
python3 - "$urdf" "$tmp/massless.urdf" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
start = text.index('<link name="arm1_3">')
end = text.index('</inertial>', start) + len('</inertial>')
open(sys.argv[2], 'w').write(text[:start] + '<link name="arm1_3">' + text[end:])
PY
printf 'urdf: %s\n' "$tmp/massless.urdf" > "$tmp/massless.yaml"
expect_error "moving link without mass" "arm1_3" "$bin" model mjcf --options "$tmp/massless.yaml" --out "$tmp/keep.xml"

printf 'home:\n  j_arm1_2: 1.0\n' > "$tmp/home.yaml"
expect_error "home outside the limits" "j_arm1_2" "$bin" demo --options "$tmp/home.yaml" --out "$tmp/demo" --no-video

printf 'joints: [j_arm1_1]\nreach: [[0.1, 0.2], [0.3]]\nlift: [[0], [1]]\n' > "$tmp/motion.yaml"
expect_error "motion waypoint size" "$tmp/motion.yaml" "$bin" demo --motion "$tmp/motion.yaml" --out "$tmp/demo" --no-video
expect_error "unknown robot backend" "nope not in {sim,ros}" "$bin" demo --backend nope --out "$tmp/demo" --no-video

printf '<mujoco><worldbody><geom type="nonsense"/></worldbody></mujoco>\n' > "$tmp/bad.xml"
expect_error "malformed MJCF" "$tmp/bad.xml" "$bin" bench sim --steps 10 --frames 1 --repeats 1 --reference "$tmp/bad.xml"
expect_error "auto-frame of an unknown category" "teapot" "$bin" bench auto-frame --category teapot
expect_error "auto-frame scale range upside down" "--scale-range" "$bin" bench auto-frame --category drill --scale-range 1 0.1

if [ "$(cat "$tmp/keep.xml")" != "previous output" ]; then
  echo "FAIL an existing output file was overwritten by a failed run"; failures=$((failures + 1))
fi
exit $failures
