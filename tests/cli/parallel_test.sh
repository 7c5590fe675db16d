#!/usr/bin/env bash
# scripts/parallel.sh: a scenario's trials as shards under GNU parallel, merged, equal one local
# run; re-running the command resumes and merges again to the same batch. Skips (77) without
# GNU parallel. Usage: parallel_test.sh DUALPICK SOURCE_DIR
set -u
bin="$(realpath "$1")" src="$2"
command -v parallel >/dev/null || { echo "skip: no GNU parallel (apt-get install parallel)"; exit 77; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
outcome() { python3 "$(dirname "$0")/batch_outcome.py" "$1"; }
scenario="$src/scenarios/ci_cans.yaml"

"$bin" run "$scenario" --trials 6 --jobs 2 --out "$tmp/local" >"$tmp/local.log" 2>&1 || { cat "$tmp/local.log"; exit 1; }
if DUALPICK="$bin" "$src/scripts/parallel.sh" "$scenario" "$tmp/par" 3 2 -- --trials 6 >"$tmp/par.log" 2>&1 &&
   [[ "$(outcome "$tmp/par/merged")" == "$(outcome "$tmp/local")" ]]; then
  echo "ok   3 shards under GNU parallel, merged, equal one local run"
else fail "parallel.sh: $(tail -n 5 "$tmp/par.log")"; fi
# A second run of the same command: every shard is complete, nothing runs again.
before="$(cat "$tmp"/par/shard_*/trials.jsonl | wc -l)"
if DUALPICK="$bin" "$src/scripts/parallel.sh" "$scenario" "$tmp/par" 3 2 -- --trials 6 >"$tmp/again.log" 2>&1 &&
   [[ "$(cat "$tmp"/par/shard_*/trials.jsonl | wc -l)" == "$before" ]] &&
   [[ "$(outcome "$tmp/par/merged")" == "$(outcome "$tmp/local")" ]]; then
  echo "ok   the command re-run resumes its shards (no trial twice) and merges the same batch"
else fail "parallel.sh re-run: $(tail -n 5 "$tmp/again.log")"; fi
out="$(DUALPICK="$bin" "$src/scripts/parallel.sh" "$scenario" "$tmp/bad" 0 2>&1)"
if [[ $? -ne 0 ]] && grep -qF "N '0'" <<<"$out"; then echo "ok   a bad shard count is refused naming it"
else fail "parallel.sh 0 shards: $out"; fi
exit $((failures > 0))
