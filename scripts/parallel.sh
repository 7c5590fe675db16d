#!/usr/bin/env bash
# Runs a scenario's trials as N shards on one workstation with GNU parallel (at most P at once),
# then merges them into OUT/merged/. Re-running the same command resumes the shards that were
# cut short (each runs with --resume) and merges again.
#   scripts/parallel.sh SCENARIO OUT N [P] [-- RUN_ARGS...]
#   e.g. scripts/parallel.sh scenarios/ci_cans.yaml /tmp/cans 4 2
# DUALPICK names the program (default: the one in PATH, else build/eval/dualpick).
set -euo pipefail
usage() { sed -n '2,7p' "$0" >&2; exit 2; }
[[ $# -ge 3 ]] || usage
scenario="$1" out="$2" shards="$3"
shift 3
at_once="$shards"
if [[ $# -gt 0 && "$1" != "--" ]]; then at_once="$1"; shift; fi
[[ "${1:-}" == "--" ]] && shift
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "parallel.sh: N '$shards' is not a positive whole number" >&2; exit 2; }
[[ "$at_once" =~ ^[1-9][0-9]*$ ]] || { echo "parallel.sh: P '$at_once' is not a positive whole number" >&2; exit 2; }
command -v parallel >/dev/null || { echo "parallel.sh: GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
here="$(cd "$(dirname "$0")" && pwd)"
bin="${DUALPICK:-$(command -v dualpick || echo "$here/../build/eval/dualpick")}"
mkdir -p "$out/logs"
parallel --will-cite --halt now,fail=1 -j "$at_once" \
  "'$bin' run '$scenario' --shard {}/$shards --out '$out/shard_{}' --resume $* > '$out/logs/shard_{}.log' 2>&1" \
  ::: $(seq 0 $((shards - 1)))
shard_dirs=()
for ((i = 0; i < shards; ++i)); do shard_dirs+=("$out/shard_$i"); done
"$bin" merge "${shard_dirs[@]}" --out "$out/merged"
