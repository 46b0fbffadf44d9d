#!/bin/bash
# Render a batch manifest as a Slurm job array: task k renders shard k of N (N = the array's task count), each
# into its own folder OUT/shard-<task id>/; a dependent job joins the shard reports into OUT/merged/.
# See docs/batch.md.
#
#   sbatch --array=0-3 --export=ALL,MANIFEST=renders.jsonl,OUT=renders/batch docs/slurm/render-array.sbatch
#
# The first task submits the merge as a job that starts after every task has ended (afterany), running
#   gesture batch merge -o OUT/merged OUT/shard-*
# (SUBMIT_MERGE=0 leaves that to you: run it by hand, or sbatch --dependency=afterany:<array job id> --wrap ...).
#
# Environment (pass with --export):
#   MANIFEST      the JSON Lines manifest (relative paths resolve against the manifest's folder)
#   OUT           output root; task k writes OUT/shard-k/, the merge OUT/merged/
#   GESTURE       the gesture executable (default: gesture on PATH)
#   SUBMIT_MERGE  1 (default): the first task submits the dependent merge job; 0: merge yourself
# Exit status of a task: gesture batch's (0 every item passed, 1 an item failed or errored, 2 bad manifest, 143
# stopped by SIGTERM: scancel, time limit, requeue), so `sacct -j <job>` shows which shards had failures; the merge
# runs after all tasks whatever their status. A task requeued (`scontrol requeue <job>_<task>`) or resubmitted
# resumes in its shard folder (docs/batch.md, "Failures and recovery").
#SBATCH --job-name=gesture-batch
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=gesture-batch-%A_%a.log
set -euo pipefail

GESTURE="${GESTURE:-gesture}"
: "${OUT:?set OUT, the output root (sbatch --export=ALL,MANIFEST=...,OUT=...)}"

: "${MANIFEST:?set MANIFEST, the batch manifest (sbatch --export=ALL,MANIFEST=...,OUT=...)}"
mkdir -p "$OUT"
if [[ "${SUBMIT_MERGE:-1}" == 1 && "${SLURM_ARRAY_TASK_ID}" == "${SLURM_ARRAY_TASK_MIN:-0}" ]]; then
  # The shard folders are globbed when the merge runs; merge orders the items as the manifest does.
  sbatch --dependency="afterany:${SLURM_ARRAY_JOB_ID}" --job-name=gesture-batch-merge \
         --output="${OUT}/merge-%j.log" \
         --wrap="$(printf '%q batch merge -o %q ' "$GESTURE" "$OUT/merged")$(printf '%q' "$OUT")/shard-*" ||
    echo "could not submit the merge job; run: $GESTURE batch merge -o $OUT/merged $OUT/shard-*" >&2
fi
# --shard auto: shard (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / STEP of SLURM_ARRAY_TASK_COUNT.
# --jobs: one render process per allocated CPU (speech and prediction run first, in the task's main process).
exec "$GESTURE" batch "$MANIFEST" -o "$OUT/shard-${SLURM_ARRAY_TASK_ID}" --shard auto \
     --jobs "${SLURM_CPUS_PER_TASK:-1}"
