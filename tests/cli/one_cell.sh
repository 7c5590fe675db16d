# Sourced by the dualpick run/video tests: a temporary folder, failure counting, the one-cell
# drill scenario they share ($tmp/one.yaml) and strip, which blanks a trials.jsonl's timings.
set -u
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
finish() { [ "$failures" -eq 0 ] && echo "PASS" || { echo "$failures failure(s)"; exit 1; }; }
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
