#!/bin/sh
# One shard of a railwear forecast on a cluster scheduler.
#
# The shard number comes from the scheduler:
#   Slurm job array (--array=1-N):      SLURM_ARRAY_TASK_ID (1..N) of SLURM_ARRAY_TASK_COUNT
#   Kubernetes Indexed Job (N completions): JOB_COMPLETION_INDEX (0..N-1) of RAILWEAR_SHARDS
#   anything else (AWS Batch array jobs, …): RAILWEAR_SHARD (1..N) of RAILWEAR_SHARDS
# Every shard writes its partitions under RAILWEAR_OUT (a shared folder, or
# one per shard gathered afterwards); `railwear merge RAILWEAR_OUT` then
# writes the files of one unsharded run. Further arguments go to
# `railwear forecast` (--fleet FILE, --backend, --max-step-mm, …) and must
# be the same for every shard.
set -eu

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
    k=$SLURM_ARRAY_TASK_ID
    n=${SLURM_ARRAY_TASK_COUNT:-${RAILWEAR_SHARDS:-}}
elif [ -n "${JOB_COMPLETION_INDEX:-}" ]; then
    k=$((JOB_COMPLETION_INDEX + 1))
    n=${RAILWEAR_SHARDS:-}
else
    k=${RAILWEAR_SHARD:-}
    n=${RAILWEAR_SHARDS:-}
fi
if [ -z "$k" ] || [ -z "$n" ]; then
    echo "shard.sh: no shard number: set SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX or RAILWEAR_SHARD, and the count (SLURM_ARRAY_TASK_COUNT or RAILWEAR_SHARDS)" >&2
    exit 2
fi
out=${RAILWEAR_OUT:-railwear-out}
exec "${RAILWEAR:-railwear}" forecast --shard "$k/$n" --output-dir "$out" --quiet "$@"
