#!/usr/bin/env bash
# campaign.sbatch — one shard of a `rover campaign` per Slurm array task (README "Slurm").
#
#   sbatch --array=0-15 scripts/slurm/campaign.sbatch OUT RUNS SCENARIO...
#   # when every task is done:
#   rover campaign merge OUT/shard-* --out OUT/merged
#
# Task I of an array of N (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT; the array must be 0-based
# and contiguous, --array=0-(N-1)) runs `rover campaign SCENARIO... --runs RUNS --shard I/N` into
# OUT/shard-I. A task that is requeued or rerun resumes its shard (finished runs are kept).
# ROVER names the binary (default: rover on PATH); JOBS the worker processes per task (default 1:
# ask for more with --cpus-per-task and set JOBS to match).
#SBATCH --job-name=rover-campaign
#SBATCH --output=slurm-%A_%a.out
#SBATCH --ntasks=1
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 OUT RUNS SCENARIO..." >&2
  exit 2
fi
out=$1
runs=$2
shift 2
task=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-(N-1)}
count=${SLURM_ARRAY_TASK_COUNT:?not an array task}
min=${SLURM_ARRAY_TASK_MIN:-0}
if [ "$min" != 0 ]; then
  echo "campaign.sbatch: the array must start at 0 (got --array=$min-...)" >&2
  exit 2
fi
exec "${ROVER:-rover}" campaign "$@" --runs "$runs" --jobs "${JOBS:-1}" --shard "$task/$count" \
  --out "$out/shard-$task" --quiet
