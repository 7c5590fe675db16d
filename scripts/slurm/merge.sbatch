#!/usr/bin/env bash
# Joins the shards of a batch once every array task has succeeded; submit.sh submits it with
# --dependency=afterok on the array.
#SBATCH --job-name=dualpick-merge
#SBATCH --open-mode=append
set -euo pipefail
shards=()
for ((i = 0; i < SHARDS; ++i)); do shards+=("$OUT/shard_$i"); done
exec "$DUALPICK" merge "${shards[@]}" --out "$OUT/merged"
