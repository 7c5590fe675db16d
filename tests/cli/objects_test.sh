#!/usr/bin/env bash
# dualpick objects list|generate|import|clouds and dualpick register end to end: files appear,
# generation is byte-identical for the same seed, --auto-frame finds a turned file's axes, bad
# input gives a named error and a non-zero exit.
# Usage: objects_test.sh DUALPICK ASSETS_DIR
set -u
bin="$1"
assets="$2"
source "$(dirname "$0")/check.sh"

out="$("$bin" objects list 2>/dev/null)" || fail "list exited non-zero"
for c in watering_can drill spray_bottle; do grep -q "^$c " <<<"$out" || fail "list does not name $c"; done

for run in a b; do
  "$bin" objects generate --category drill --split test --count 2 --out "$tmp/$run" >/dev/null 2>&1 || fail "generate ($run)"
done
for f in drill_test_00.json drill_test_00.obj drill_test_00.xml drill_test_01.json drill_test.json; do
  [ -s "$tmp/a/$f" ] || fail "generate did not write $f"
  cmp -s "$tmp/a/$f" "$tmp/b/$f" || fail "$f differs between two runs with the same seed"
done
"$bin" objects generate --category drill --split test --count 1 --seed 7 --out "$tmp/c" >/dev/null 2>&1 || fail "generate --seed"
cmp -s "$tmp/a/drill_test_00.json" "$tmp/c/drill_test_00.json" && fail "another seed gave the same instance"

"$bin" objects clouds "$tmp/a/drill_test_00.json" --out "$tmp/clouds" --voxel 0.01 >/dev/null 2>&1 || fail "clouds"
for f in drill_test_00_full.pcd drill_test_00_view0.pcd clouds.json; do [ -s "$tmp/clouds/$f" ] || fail "clouds did not write $f"; done

expect_error "unknown category" "teapot" "$bin" objects generate --category teapot --out "$tmp/x"
expect_error "missing mesh" "$tmp/none.stl" "$bin" objects import "$tmp/none.stl" --category drill --mass 1.5 --out "$tmp/x"
printf 'not a mesh\n' > "$tmp/junk.stl"
expect_error "unreadable mesh" "$tmp/junk.stl" "$bin" objects import "$tmp/junk.stl" --category drill --mass 1.5 --out "$tmp/x"
echo '{"name": 3}' > "$tmp/bad.json"
expect_error "malformed instance" "$tmp/bad.json" "$bin" objects clouds "$tmp/bad.json" --out "$tmp/x"

# --auto-frame: a generated drill written as a file would be, in millimetres with its up along -y
# and its chuck along +z, comes back with those axes; as a watering can it is refused.
awk '/^v /{printf "v %.5f %.5f %.5f\n", -1000*$3, -1000*$4, 1000*$2; next} {print}' "$tmp/a/drill_test_00.obj" > "$tmp/turned.obj"
"$bin" objects import "$tmp/turned.obj" --category drill --auto-frame --scale 0.001 --mass 1.6 --out "$tmp/auto" >"$tmp/auto.log" 2>&1 \
  || fail "import --auto-frame: $(tail -1 "$tmp/auto.log")"
grep -q "up -y, forward z, scale 0.001,.*confidence" "$tmp/auto.log" || fail "auto-frame did not find up -y, forward z"
grep -q '"auto_frame"' "$tmp/auto/turned_import.json" 2>/dev/null || fail "the import summary lacks the auto-frame choice"
expect_error "auto-frame of another category" "frame search" \
  "$bin" objects import "$tmp/turned.obj" --category watering_can --auto-frame --scale 0.001 --mass 1.6 --out "$tmp/x"
[ -e "$tmp/x/turned.json" ] && fail "a refused auto-frame import wrote the instance"
expect_error "axes the shape space contradicts" "up -y, forward z" \
  "$bin" objects import "$tmp/turned.obj" --category drill --up z --forward x --scale 0.001 --mass 1.6 --out "$tmp/x"
"$bin" objects import "$tmp/turned.obj" --category drill --up z --forward x --scale 0.001 --mass 1.6 --no-frame-check \
  --out "$tmp/unchecked" >/dev/null 2>&1 || fail "import --no-frame-check"
expect_error "auto-frame with axes" "--up" "$bin" objects import "$tmp/turned.obj" --category drill --auto-frame --up y --mass 1.6 --out "$tmp/x"
expect_error "scale range upside down" "--scale-range" \
  "$bin" objects import "$tmp/turned.obj" --category drill --auto-frame --scale-range 1 0.1 --mass 1.6 --out "$tmp/x"

# register: the full cloud of the drill (object frame) in, its pose, control poses and shape out.
"$bin" register "$tmp/clouds/drill_test_00_full.pcd" --category drill --whole --json "$tmp/reg.json" --ply "$tmp/reg.ply" \
  >"$tmp/reg.log" 2>&1 || fail "register: $(tail -1 "$tmp/reg.log")"
for key in '"latent"' '"pose"' '"right_grasp"' '"left_pregrasp"' '"grasp_variant"' '"provenance"'; do
  grep -q "$key" "$tmp/reg.json" 2>/dev/null || fail "register's JSON lacks $key"
done
head -c 200 "$tmp/reg.ply" 2>/dev/null | grep -q "element vertex" || fail "register did not write the PLY shape"
# The cloud is in the drill's own frame: the registered pose is near the identity.
near_identity() {
  python3 - "$1" <<'PY'
import json, sys
pose = json.load(open(sys.argv[1]))["pose"]
p, q = pose["position"], pose["quaternion_wxyz"]
sys.exit(0 if max(abs(v) for v in p) < 0.01 and abs(q[0]) > 0.995 else 1)
PY
}
near_identity "$tmp/reg.json" || fail "register: the pose of a cloud in the object's frame is not near the identity"
# Its own PLY output read back as the cloud (the vertices of a PLY).
"$bin" register "$tmp/reg.ply" --category drill --whole --json "$tmp/reg_ply.json" >"$tmp/reg_ply.log" 2>&1 \
  || fail "register of a PLY cloud: $(tail -1 "$tmp/reg_ply.log")"
near_identity "$tmp/reg_ply.json" || fail "register of a PLY cloud: the pose is not near the identity"
# A Kinect view, with the camera where clouds.json says it was.
camera="$(python3 -c "import json; print(*json.load(open('$tmp/clouds/clouds.json'))[0]['views'][0]['camera_object'])")"
# shellcheck disable=SC2086
"$bin" register "$tmp/clouds/drill_test_00_view0.pcd" --category drill --camera $camera --support-height 0 --json "$tmp/reg_view.json" \
  >"$tmp/reg_view.log" 2>&1 || fail "register of a view: $(tail -1 "$tmp/reg_view.log")"
near_identity "$tmp/reg_view.json" || fail "register: the pose of a view in the object's frame is not near the identity"
"$bin" register "$tmp/clouds/drill_test_00_full.pcd" --category drill --any-orientation --json "$tmp/reg_any.json" \
  >"$tmp/reg_any.log" 2>&1 || fail "register --any-orientation: $(tail -1 "$tmp/reg_any.log")"
grep -q "up z, forward x" "$tmp/reg_any.log" || fail "register --any-orientation did not keep up z, forward x"
near_identity "$tmp/reg_any.json" || fail "register --any-orientation: the pose is not near the identity"
expect_error "register with a zero up" "--up" "$bin" register "$tmp/clouds/drill_test_00_full.pcd" --category drill --up 0,0,0
expect_error "register of a missing cloud" "none.pcd" "$bin" register "$tmp/none.pcd" --category drill
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n1 1 1\n' > "$tmp/two.pcd"
expect_error "register of two points" "at least 20" "$bin" register "$tmp/two.pcd" --category drill

mesh="$assets/objects/drill/ycb_035_power_drill.obj"
if [ -f "$mesh" ]; then
  "$bin" objects import "$mesh" --category drill --up -y --forward -x --mass 1.6 --out "$tmp/imp" >/dev/null 2>&1 \
    || fail "import of $mesh"
  [ -s "$tmp/imp/ycb_035_power_drill.xml" ] || fail "import did not write the MJCF"
else
  echo "skip import of a real mesh: $mesh absent"
fi
[ "$failures" -eq 0 ] && echo "all objects CLI checks passed"
exit "$failures"
