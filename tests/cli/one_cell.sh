# Sourced by the dualpick CLI tests: a temporary folder, failure counting, the one-cell drill
# scenario they share ($tmp/one.yaml), strip, which blanks a trials.jsonl's timings, and
# expect_error NAME NEEDLE ARGS...: "$bin" ARGS must fail with a message containing NEEDLE.
set -u
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
finish() { [ "$failures" -eq 0 ] && echo "PASS" || { echo "$failures failure(s)"; exit 1; }; }
expect_error() {
  local name="$1" needle="$2"; shift 2
  local msg
  if msg="$("$bin" "$@" 2>&1)"; then fail "$name: exited 0"; return; fi
  grep -q -- "$needle" <<<"$msg" || fail "$name: message does not name '$needle': $msg"
}
strip() { sed -E 's/"(time_s|wall_s|pipeline|segmentation|pose|grasp|trajectory)":[-0-9.e+]+/"\1":0/g' "$1"; }

cat > "$tmp/one.yaml" <<YAML
category: drill
instances: [drill_test_00]
x: 0.90
yaws: [0.0]
protocol: attempts
max_attempts: 2
seed: 3
YAML
