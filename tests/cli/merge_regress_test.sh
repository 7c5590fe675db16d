#!/usr/bin/env bash
# dualpick merge and regress from the command line: merged shards give the summary of one run;
# overlapping shards are named; regress exits 0 (no drop), 1 (drop), 2 (bad input, file named).
# Usage: merge_regress_test.sh DUALPICK
set -u
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $1"; failures=$((failures + 1)); }

# Synthetic trials: 3 cans x 3 yaws, attempts until success (at most 4), seeded.
python3 - "$tmp" <<'PY'
import json, os, random, sys
tmp = sys.argv[1]
rng = random.Random(5)
stages = ["segmentation", "cloud", "pose", "grasp", "ik", "trajectory", "approach", "grasping", "lift", "hold"]
records = []
for can, p in enumerate([0.75, 1.0, 0.6]):
    for o, yaw in enumerate([0.25, 0.0, -0.25]):
        for attempt in range(1, 5):
            ok = rng.random() < p
            fail_at = len(stages) if ok else rng.randrange(len(stages))
            r = {"trial": len(records), "seed": 100 + len(records), "scenario": "watering_can_sim",
                 "instance": "watering_can_test_%02d" % can, "category": "watering_can", "yaw": yaw,
                 "orientation": o, "attempt": attempt, "success": ok, "functional_success": ok and rng.random() < 0.5,
                 "failed_stage": "" if ok else stages[fail_at], "reason": "" if ok else "synthetic",
                 "stages": {s: {"ok": i != fail_at, "time_s": 0.1} for i, s in enumerate(stages) if i <= fail_at},
                 "times_s": {"segmentation": 0.7 + 0.1 * rng.random(), "pipeline": 6 + rng.random()},
                 "lift_height_m": 0.12 if ok else 0.0, "sim_time_s": 14.0, "wall_s": 3.0}
            records.append(r)
            if ok:
                break
def write(d, rs):
    os.makedirs(os.path.join(tmp, d), exist_ok=True)
    with open(os.path.join(tmp, d, "trials.jsonl"), "w") as f:
        for r in rs:
            f.write(json.dumps(r) + "\n")
write("all", records)
for s in range(3):
    write("shard_%d" % s, [r for r in records if r["trial"] % 3 == s])
write("overlap", records[:2])
PY

"$bin" merge "$tmp/all" --out "$tmp/one" >/dev/null 2>&1 || fail "merge of one directory"
"$bin" merge "$tmp/shard_2" "$tmp/shard_0" "$tmp/shard_1" --out "$tmp/merged" >/dev/null 2>&1 || fail "merge of shards"
# The summaries differ only in their provenance (each names the command that wrote it).
without_provenance() { python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); s.pop("provenance"); print(json.dumps(s, indent=2))' "$1"; }
if [ "$(without_provenance "$tmp/one/summary.json")" = "$(without_provenance "$tmp/merged/summary.json")" ] &&
   grep -qF '"command": "dualpick merge' "$tmp/merged/summary.json"; then echo "ok   merged shards give the summary of one run"
else fail "merged summary differs from one run's"; fi
cmp -s "$tmp/one/trials.jsonl" "$tmp/merged/trials.jsonl" || fail "merged trials.jsonl differs from one run's"
for f in report.md success_per_instance.png runtime_per_component.png; do
  [ -s "$tmp/merged/$f" ] || fail "merge wrote no $f"
done

out="$("$bin" merge "$tmp/shard_0" "$tmp/overlap" --out "$tmp/bad" 2>&1)"
if [ $? -ne 0 ] && grep -qF "$tmp/shard_0" <<<"$out" && grep -qF "$tmp/overlap" <<<"$out"; then
  echo "ok   overlapping shards are refused naming both"
else fail "overlapping shards: $out"; fi

summary() {  # summary FILE K N: an overall and one-instance summary with k of n successes
  printf '{"scenario": "watering_can_sim", "trials": %d, "successes": %d, "functional_successes": %d, "per_instance": {"can_1": {"trials": %d, "successes": %d, "functional_successes": %d}}}\n' \
    "$3" "$2" "$2" "$3" "$2" "$2" > "$1"
}
summary "$tmp/b48.json" 48 50
summary "$tmp/n30.json" 30 50
summary "$tmp/b2.json" 2 2
summary "$tmp/n1.json" 1 2

expect_exit() {  # expect_exit NAME CODE NEEDLE CMD...
  local name="$1" code="$2" needle="$3"
  shift 3
  local out rc
  out="$("$@" 2>&1)"
  rc=$?
  if [ "$rc" -ne "$code" ]; then fail "$name: exit $rc, expected $code"; echo "$out" | tail -5; return; fi
  if ! grep -qF -- "$needle" <<<"$out"; then fail "$name: output does not name '$needle'"; echo "$out" | tail -5; return; fi
  echo "ok   $name (exit $rc)"
}
expect_exit "clear drop 48/50 -> 30/50" 1 "DROP" "$bin" regress "$tmp/b48.json" "$tmp/n30.json"
expect_exit "equal rates" 0 "no significant drop" "$bin" regress "$tmp/b48.json" "$tmp/b48.json"
expect_exit "small-sample drop 2/2 -> 1/2" 0 "no significant drop" "$bin" regress "$tmp/b2.json" "$tmp/n1.json"
expect_exit "merged summary against itself" 0 "watering_can_test_00" "$bin" regress "$tmp/one/summary.json" "$tmp/merged/summary.json"
expect_exit "missing file" 2 "$tmp/absent.json" "$bin" regress "$tmp/absent.json" "$tmp/b48.json"
printf '{"scenario": "watering_can_sim", "trials": "many"}\n' > "$tmp/typed.json"
expect_exit "mistyped field" 2 "$tmp/typed.json: field 'trials'" "$bin" regress "$tmp/b48.json" "$tmp/typed.json"
printf '{"scenario": ' > "$tmp/broken.json"
expect_exit "malformed JSON" 2 "$tmp/broken.json" "$bin" regress "$tmp/broken.json" "$tmp/b48.json"
expect_exit "help states the test" 0 "Fisher" "$bin" regress --help

[ "$failures" -eq 0 ] && echo "all passed" || echo "$failures failed"
exit $((failures > 0))
