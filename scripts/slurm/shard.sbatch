#!/usr/bin/env bash
# One shard of a dualpick batch per task of a job array; submit.sh submits it.
#SBATCH --job-name=dualpick-shard
#SBATCH --requeue
#SBATCH --open-mode=append
# From submit.sh's environment: DUALPICK (the program), SCENARIO, OUT, SHARDS and RUN_ARGS.
set -euo pipefail
i="${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-N)}"
# --resume: a task killed and re-queued (preemption, node failure, scontrol requeue) goes on
# from its own trials.jsonl; a finished shard re-queued runs nothing again.
# shellcheck disable=SC2086  # RUN_ARGS is a list of words
exec "$DUALPICK" run "$SCENARIO" --shard "$i/$SHARDS" --out "$OUT/shard_$i" --resume \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" $RUN_ARGS
