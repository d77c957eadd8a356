#!/bin/bash
# A railwear forecast as a Slurm job array of 8 shards, then the merge.
#   sbatch cluster/forecast.sbatch fleet/my-fleet.toml
# Each array task runs one shard on one node (its cores through rayon, or
# its GPU with --backend gpu); the merge runs once every shard succeeded.
#SBATCH --job-name=railwear-forecast
#SBATCH --array=1-8
#SBATCH --cpus-per-task=16
#SBATCH --mem=16G
#SBATCH --time=02:00:00
#SBATCH --output=railwear-%A_%a.log
set -euo pipefail
fleet=${1:?usage: sbatch forecast.sbatch FLEET.toml}
export RAILWEAR_OUT=${RAILWEAR_OUT:-$PWD/railwear-shards}
srun "$(dirname "$0")/shard.sh" --fleet "$fleet"
# Task 1 submits the merge, which waits until every task of the array has succeeded.
if [ "${SLURM_ARRAY_TASK_ID}" = "${SLURM_ARRAY_TASK_MIN:-1}" ]; then
    sbatch --dependency=afterok:"${SLURM_ARRAY_JOB_ID}" --job-name=railwear-merge \
        --wrap="railwear merge '$RAILWEAR_OUT' --fleet '$fleet' --output-dir '$PWD/railwear-out'"
fi
