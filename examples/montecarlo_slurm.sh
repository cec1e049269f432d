#!/bin/bash
# A Monte Carlo study as a SLURM job array: each array task runs one shard (0-based, as
# --shard I/N), and a dependent job merges the shards.
#
#   sbatch examples/montecarlo_slurm.sh                      # 10 shards of 1000 runs
#   STUDY=/scratch/$USER/room-s1 RUNS=5000 sbatch --array=0-19 examples/montecarlo_slurm.sh
#
# then, once every task has finished (or as `sbatch --dependency=afterok:JOBID`):
#
#   cmpcc merge --out "$STUDY/merged" "$STUDY"/shard-*
#
# A task that is cancelled writes a partial shard ("complete": false); merge then names the
# missing runs, and the task can simply be re-run.
#SBATCH --job-name=cmpcc-montecarlo
#SBATCH --array=0-9
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=montecarlo-%A_%a.log
set -euo pipefail

CMPCC=${CMPCC:-cmpcc}
SCENARIO=${SCENARIO:-room}
RUNS=${RUNS:-1000}
SEED=${SEED:-1}
STUDY=${STUDY:-$PWD/montecarlo-$SCENARIO-seed$SEED}
SHARDS=${SLURM_ARRAY_TASK_COUNT:-10}
INDEX=${SLURM_ARRAY_TASK_ID:-0}

# Every task must use the same scenario, runs and seed: they are one study.
"$CMPCC" montecarlo --scenario "$SCENARIO" --runs "$RUNS" --seed "$SEED" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$INDEX/$SHARDS" --out "$STUDY/shard-$INDEX"
