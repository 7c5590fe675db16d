#!/usr/bin/env bash
# CI's success-rate regression: runs scenarios/ci_cans.yaml (24 pick trials) and compares its
# summary with the committed baseline (results/picks/ci_cans/summary.json) by `dualpick regress`, which
# exits 1 on a significant drop (one-sided Fisher test, 95 %). Usage: regress_baseline_test.sh DUALPICK ROOT
set -u
bin="$1"
root="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bin" run "$root/scenarios/ci_cans.yaml" --jobs 2 --out "$tmp/new" >"$tmp/run.log" 2>&1 ||
  { echo "FAIL run exited non-zero:"; tail -5 "$tmp/run.log"; exit 1; }
tail -1 "$tmp/run.log"
"$bin" regress "$root/results/picks/ci_cans/summary.json" "$tmp/new/summary.json"
rc=$?
[ "$rc" -eq 0 ] && echo "PASS no significant drop against the baseline" || { echo "FAIL regress exited $rc"; exit 1; }
