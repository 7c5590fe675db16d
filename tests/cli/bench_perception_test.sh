#!/usr/bin/env bash
# dualpick bench perception --scenario: the scenes are drawn over the scenario's placement region
# with its instances (the JSON states the region, every frame is of one of its instances), and a
# scenario together with --sim is refused. Usage: bench_perception_test.sh DUALPICK
source "$(dirname "$0")/one_cell.sh"
bin="$1"

cat > "$tmp/region.yaml" <<YAML
category: watering_can
instances: [watering_can_test_01]
placement: {x: [0.88, 0.92], y: [-0.02, 0.02], yaw: [1.4, 1.7]}
protocol: trials
trials: 2
YAML
"$bin" bench perception --scenario "$tmp/region.yaml" --frames 3 --real-frames 0 --json "$tmp/p.json" >"$tmp/log" 2>&1 ||
  fail "bench perception --scenario exited non-zero: $(tail -3 "$tmp/log")"
python3 - "$tmp/p.json" <<'PY' || fail "p.json: $(head -c 400 "$tmp/p.json")"
import json, sys
r = json.load(open(sys.argv[1]))
s = r["scenes"]
assert s["x"] == [0.88, 0.92] and s["y"] == [-0.02, 0.02] and s["yaw"] == [1.4, 1.7], s
assert s["scenario"].endswith("region.yaml"), s
assert {d["instance"] for d in r["frames_detail"]} == {"watering_can_test_01"}, [d["instance"] for d in r["frames_detail"]]
PY
expect_error "scenario and --sim" "--sim and --scenario" bench perception --scenario "$tmp/region.yaml" --sim "$tmp/region.yaml" --frames 1
finish
