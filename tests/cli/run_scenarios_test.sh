#!/usr/bin/env bash
# The committed task-plan scenarios as batches (Table I, the bar lift in the simulation) and
# one trial of the real drills when ../shared/assets/objects is present.
# Usage: run_scenarios_test.sh DUALPICK SOURCE_DIR
source "$(dirname "$0")/one_cell.sh"
bin="$1"
src="$2"

# Task plan: the seed's Table I as a batch (both problems, planning only) and the bar lift
# executed in the simulation (the bar must be carried 0.25 m).
"$bin" run "$src/scenarios/closure_table1.yaml" --trials 4 --out "$tmp/t1" >"$tmp/t1.log" 2>&1 ||
  fail "run closure_table1 exited non-zero: $(tail -3 "$tmp/t1.log")"
grep -q '## Success and runtime per problem (Table I)' "$tmp/t1/report.md" || fail "closure_table1: report has no Table I"
for p in free closure; do grep -q "^| $p | " "$tmp/t1/report.md" || fail "closure_table1: Table I has no row '$p'"; done
# On two threads the same plans as on one: each trial has its own collision checker (a shared
# one, not thread-safe, changed the closure plans and once broke a smoothed path's check).
"$bin" run "$src/scenarios/closure_table1.yaml" --trials 40 --out "$tmp/p1" >"$tmp/p1.log" 2>&1 ||
  fail "run closure_table1 (1 job) exited non-zero: $(tail -3 "$tmp/p1.log")"
"$bin" run "$src/scenarios/closure_table1.yaml" --trials 40 --jobs 2 --out "$tmp/p2" >"$tmp/p2.log" 2>&1 ||
  fail "run closure_table1 --jobs 2 exited non-zero: $(tail -3 "$tmp/p2.log")"
[ "$(strip "$tmp/p1/trials.jsonl" | sort)" = "$(strip "$tmp/p2/trials.jsonl" | sort)" ] ||
  fail "closure_table1: --jobs 2 planned differently from one job"
"$bin" run "$src/scenarios/bar_lift.yaml" --trials 1 --out "$tmp/bar" >"$tmp/bar.log" 2>&1 ||
  fail "run bar_lift exited non-zero: $(tail -3 "$tmp/bar.log")"
grep -q '"success":true' "$tmp/bar/trials.jsonl" || fail "bar_lift: the bar was not carried: $(grep -o '"reason":"[^"]*"' "$tmp/bar/trials.jsonl" | head -1)"

# Real meshes (../shared/assets/objects, skipped when absent): one trial of the real drills.
if [ -d "$src/../shared/assets/objects/drill" ]; then
  "$bin" run "$src/scenarios/real_drills.yaml" --trials 1 --out "$tmp/real" >"$tmp/real.log" 2>&1 ||
    fail "run real_drills exited non-zero: $(tail -3 "$tmp/real.log")"
  grep -q '"instance":"costar_drill"' "$tmp/real/trials.jsonl" || fail "real_drills: no trial of costar_drill"
else
  echo "skip: no real meshes under $src/../shared/assets/objects"
fi

finish
