#!/usr/bin/env bash
# One task of a handpose array job: shard $SLURM_ARRAY_TASK_ID of N of a long job. Submitted by
# scripts/slurm/submit.sh (docs/cluster.md), which gives it these arguments:
#   shard.sbatch TOOL N [TOOL ARGUMENTS...]
# and HANDPOSE_TOOLS, the folder of the handpose tools, in the environment. The array runs 1-N (or
# any part of it, to rerun some shards). Every shard resumes what an earlier run of it left, so a
# task that is requeued or preempted (Slurm's SIGTERM ends the tool; its finished files are whole,
# written atomically) goes on where it stopped. The tool uses the task's CPUs.
#SBATCH --job-name=handpose-shard
#SBATCH --requeue
set -euo pipefail
tool=$1
shards=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?shard.sbatch runs as a task of an array job (sbatch --array=1-N)}"
: "${HANDPOSE_TOOLS:?HANDPOSE_TOOLS must name the folder of the handpose tools}"
export HANDPOSE_NUM_THREADS=${SLURM_CPUS_PER_TASK:-${HANDPOSE_NUM_THREADS:-0}}
echo "handpose shard $SLURM_ARRAY_TASK_ID/$shards of $tool on $(hostname) (job ${SLURM_ARRAY_JOB_ID:-?}, restart ${SLURM_RESTART_COUNT:-0}, $HANDPOSE_NUM_THREADS threads)"
exec "$HANDPOSE_TOOLS/$tool" "$@" --shard "$SLURM_ARRAY_TASK_ID/$shards"
