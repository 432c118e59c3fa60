#!/usr/bin/env bash
# The merge of a handpose array job, run after its tasks (submit.sh makes it depend on them with
# --dependency=afterok): the tool's --merge-shards joins the N shards' outputs into those one process
# writes, or fails naming the shards that are not finished.
#   merge.sbatch TOOL N [TOOL ARGUMENTS...]
#SBATCH --job-name=handpose-merge
set -euo pipefail
tool=$1
shards=$2
shift 2
: "${HANDPOSE_TOOLS:?HANDPOSE_TOOLS must name the folder of the handpose tools}"
export HANDPOSE_NUM_THREADS=${SLURM_CPUS_PER_TASK:-${HANDPOSE_NUM_THREADS:-0}}
echo "handpose merge of $shards shards of $tool on $(hostname) (job ${SLURM_JOB_ID:-?})"
exec "$HANDPOSE_TOOLS/$tool" "$@" --merge-shards "$shards"
