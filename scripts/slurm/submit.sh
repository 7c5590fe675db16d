#!/usr/bin/env bash
# Runs a scenario's trials on a Slurm cluster: a job array of N shards, then a merge job that
# starts when every shard has succeeded. Prints the two job ids; the result is OUT/merged/.
#   scripts/slurm/submit.sh SCENARIO OUT N [--cpus C] [--run "ARGS"] [-- SBATCH_OPTIONS...]
#   e.g. scripts/slurm/submit.sh scenarios/watering_can_table.yaml /scratch/me/cans 8 --cpus 2 -- --partition=cpu
# OUT must be on a file system every node sees. DUALPICK names the program (default: the one
# in PATH, else build/eval/dualpick). A shard re-queued by Slurm resumes its own trials.
set -euo pipefail
usage() { sed -n '2,7p' "$0" >&2; exit 2; }
[[ $# -ge 3 ]] || usage
here="$(cd "$(dirname "$0")" && pwd)"
scenario="$(realpath "$1")" out="$2" shards="$3"
shift 3
cpus=1 run_args=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cpus) cpus="${2:?--cpus needs a number}"; shift 2 ;;
    --run) run_args="${2?--run needs the arguments}"; shift 2 ;;
    --) shift; break ;;
    *) echo "submit.sh: unknown option '$1'" >&2; usage ;;
  esac
done
[[ -f "$scenario" ]] || { echo "submit.sh: no scenario file '$scenario'" >&2; exit 2; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: N '$shards' is not a positive whole number" >&2; exit 2; }
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --cpus '$cpus' is not a positive whole number" >&2; exit 2; }
if [[ -z "${DUALPICK:-}" ]]; then
  DUALPICK="$(command -v dualpick || echo "$here/../../build/eval/dualpick")"
fi
[[ -x "$DUALPICK" ]] || { echo "submit.sh: DUALPICK '$DUALPICK' is not a program (build first: scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out/logs"
out="$(realpath "$out")"
export DUALPICK="$(realpath "$DUALPICK")" SCENARIO="$scenario" OUT="$out" SHARDS="$shards" RUN_ARGS="$run_args"
array=$(sbatch --parsable --array="0-$((shards - 1))" --cpus-per-task="$cpus" --output="$out/logs/shard_%a.log" \
  --export=ALL "$@" "$here/shard.sbatch")
array="${array%%;*}"
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$out/logs/merge.log" \
  --export=ALL "$@" "$here/merge.sbatch")
echo "array $array merge ${merge%%;*}"
