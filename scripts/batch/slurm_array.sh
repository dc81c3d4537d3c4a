#!/usr/bin/env bash
#SBATCH --job-name=quadmpc-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=quadmpc-sweep-%A_%a.out
# One shard of a quadmpc sweep as one task of a Slurm job array: task K of N runs
# `quadmpc sweep ... --shard K/N --out OUT/shard-K`. Submit it with scripts/batch/slurm_sweep.sh
# (which also merges), or by hand:
#
#   sbatch --array=1-N scripts/batch/slurm_array.sh OUT SWEEP_ARGS...
#   # when all tasks are done:
#   quadmpc merge OUT/shard-{1..N} --out OUT
#
# The array must be 1-N (K = SLURM_ARRAY_TASK_ID, N = SLURM_ARRAY_TASK_COUNT). A task that is
# requeued or resubmitted resumes its shard. --cpus-per-task C gives each task C child processes.
# QUADMPC: the binary (default: quadmpc on the PATH); it and the scenario file must be readable on
# the compute nodes at the same path, and OUT must be on a shared file system.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: sbatch --array=1-N $0 OUT SWEEP_ARGS..." >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?not a job array task (submit with sbatch --array=1-N)}"
out=$1
shift
k=$SLURM_ARRAY_TASK_ID
n=${SLURM_ARRAY_TASK_COUNT:-$SLURM_ARRAY_TASK_MAX}
exec "${QUADMPC:-quadmpc}" sweep "$@" --shard "$k/$n" --out "$out/shard-$k" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
