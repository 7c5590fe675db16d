#!/usr/bin/env bash
# dualpick objects list|generate|import|clouds end to end: files appear, generation is
# byte-identical for the same seed, bad input gives a named error and a non-zero exit.
# Usage: objects_test.sh DUALPICK ASSETS_DIR
set -u
bin="$1"
assets="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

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

expect_error() {
  local name="$1" needle="$2"; shift 2
  local msg rc
  msg="$("$@" 2>&1)"; rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -ge 128 ]; then fail "$name: exit code $rc"; return; fi
  grep -qF -- "$needle" <<<"$msg" || fail "$name: message does not name '$needle': $(tail -1 <<<"$msg")"
}
expect_error "unknown category" "teapot" "$bin" objects generate --category teapot --out "$tmp/x"
expect_error "missing mesh" "$tmp/none.stl" "$bin" objects import "$tmp/none.stl" --category drill --mass 1.5 --out "$tmp/x"
printf 'not a mesh\n' > "$tmp/junk.stl"
expect_error "unreadable mesh" "$tmp/junk.stl" "$bin" objects import "$tmp/junk.stl" --category drill --mass 1.5 --out "$tmp/x"
echo '{"name": 3}' > "$tmp/bad.json"
expect_error "malformed instance" "$tmp/bad.json" "$bin" objects clouds "$tmp/bad.json" --out "$tmp/x"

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
