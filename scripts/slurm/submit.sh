#!/usr/bin/env bash
# Runs a long handpose job as a Slurm array job and its merge (docs/cluster.md):
#   scripts/slurm/submit.sh TOOL --shards N [OPTIONS] -- TOOL ARGUMENTS...
# TOOL is synth, train-forest or fit-dataset. Task k of the array runs `TOOL ARGUMENTS --shard k/N`
# (shard.sbatch); a second job, submitted with --dependency=afterok on the whole array, runs
# `TOOL ARGUMENTS --merge-shards N` (merge.sbatch), which writes the outputs one process writes, or
# fails naming the shards that did not finish. Paths in the arguments are read from every node, so
# they must lie on a filesystem the nodes share; relative paths are taken from this folder.
# Options (each with its default):
#   --shards N            tasks of the array, one shard each (required)
#   --partition P         partition of the tasks and the merge (the cluster's default)
#   --time T              time limit of a task (4:00:00)
#   --merge-time T        time limit of the merge (1:00:00)
#   --cpus-per-task C     CPUs of a task, which its tool uses as threads (2)
#   --mem M               memory of a task and of the merge (4G)
#   --gpus G              GPUs a task asks for (--gres=gpu:G), e.g. fit-dataset on a GPU partition,
#                         whose EGL then renders on the GPU (0)
#   --max-running K       at most K tasks at once (all)
#   --tasks LIST          submit only these shards (e.g. 3 or 2,5-7), and the merge after them: reruns
#                         the shards that failed or were cancelled (a merge waiting on a failed task
#                         never runs: cancel it)
#   --no-merge            submit the array only
#   --no-requeue          do not let Slurm requeue a preempted task (it resumes when requeued)
#   --logs DIR            the jobs' logs, one file a task (slurm-logs)
#   --sbatch-option OPT   passed on to every sbatch (repeatable), e.g. --sbatch-option=--account=lab
#   --parsable            print only the job ids: "ARRAY MERGE" (MERGE absent without a merge)
#   --wait                wait for the merge (or, without one, the array) to end; exit 1 if it failed
#   --dry-run             print the sbatch command lines, one a job, and submit nothing
# HANDPOSE_TOOLS names the tools' folder (default: this checkout's build/tools, else where TOOL is
# on PATH); it must be readable from every node.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

usage() {
  sed -n '2,/^set -euo/p' "$0" | sed -e '/^set -euo/d' -e 's/^# \{0,1\}//' >&2
  exit 2
}
fail() {
  echo "submit: $1" >&2
  exit 2
}

[ $# -ge 1 ] || usage
tool=$1
shift
case "$tool" in
  synth | train-forest | fit-dataset) ;;
  -h | --help) usage ;;
  *) fail "TOOL must be synth, train-forest or fit-dataset, not \"$tool\"" ;;
esac
shards="" partition="" time_limit=4:00:00 merge_time=1:00:00 cpus=2 memory=4G gpus=0 max_running="" tasks=""
merge=1 requeue=1 logs=slurm-logs parsable=0 wait=0 dry_run=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --) shift; break ;;
    --shards) shards=${2:?--shards needs a value}; shift 2 ;;
    --partition) partition=${2:?--partition needs a value}; shift 2 ;;
    --time) time_limit=${2:?--time needs a value}; shift 2 ;;
    --merge-time) merge_time=${2:?--merge-time needs a value}; shift 2 ;;
    --cpus-per-task) cpus=${2:?--cpus-per-task needs a value}; shift 2 ;;
    --mem) memory=${2:?--mem needs a value}; shift 2 ;;
    --gpus) gpus=${2:?--gpus needs a value}; shift 2 ;;
    --max-running) max_running=${2:?--max-running needs a value}; shift 2 ;;
    --tasks) tasks=${2:?--tasks needs a value}; shift 2 ;;
    --no-merge) merge=0; shift ;;
    --no-requeue) requeue=0; shift ;;
    --logs) logs=${2:?--logs needs a value}; shift 2 ;;
    --sbatch-option=*) extra+=("${1#--sbatch-option=}"); shift ;;
    --sbatch-option) extra+=("${2:?--sbatch-option needs a value}"); shift 2 ;;
    --parsable) parsable=1; shift ;;
    --wait) wait=1; shift ;;
    --dry-run) dry_run=1; shift ;;
    -h | --help) usage ;;
    *) fail "unknown option \"$1\" (the tool's arguments come after --)" ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || fail "--shards must be a whole number >= 1, not \"$shards\""
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || fail "--cpus-per-task must be a whole number >= 1, not \"$cpus\""
[[ "$gpus" =~ ^[0-9]+$ ]] || fail "--gpus must be a whole number, not \"$gpus\""
[ -z "$max_running" ] || [[ "$max_running" =~ ^[1-9][0-9]*$ ]] || fail "--max-running must be a whole number >= 1"
[ -z "$tasks" ] || [[ "$tasks" =~ ^[0-9,-]+$ ]] || fail "--tasks must be a list such as 3 or 2,5-7, not \"$tasks\""
for argument in "$@"; do
  case "$argument" in
    --shard | --shard=* | --merge-shards | --merge-shards=*) fail "the tool's arguments may not hold $argument: submit.sh adds it" ;;
  esac
done
[ "$dry_run" -eq 1 ] || command -v sbatch >/dev/null || fail "sbatch is not on PATH (is this a Slurm login node?)"

tools=${HANDPOSE_TOOLS:-}
if [ -z "$tools" ]; then
  if [ -x "$here/../../build/tools/$tool" ]; then
    tools=$here/../../build/tools
  elif command -v "$tool" >/dev/null; then
    tools=$(dirname "$(command -v "$tool")")
  else
    fail "cannot find $tool: build the project, or set HANDPOSE_TOOLS to the tools' folder"
  fi
fi
tools=$(cd "$tools" && pwd)
[ -x "$tools/$tool" ] || fail "$tools/$tool is missing or not executable (HANDPOSE_TOOLS)"
export HANDPOSE_TOOLS=$tools
logs=$(realpath -m "$logs")

common=(--parsable --chdir="$PWD" --mem="$memory")
[ -z "$partition" ] || common+=(--partition="$partition")
common+=("${extra[@]}")
array=${tasks:-1-$shards}
[ -z "$max_running" ] || array+="%$max_running"
task_options=(--array="$array" --cpus-per-task="$cpus" --time="$time_limit" --output="$logs/$tool-%A_%a.out")
[ "$gpus" -eq 0 ] || task_options+=(--gres="gpu:$gpus")
[ "$requeue" -eq 1 ] || task_options+=(--no-requeue)
array_command=(sbatch "${common[@]}" "${task_options[@]}" --job-name="handpose-$tool" "$here/shard.sbatch" "$tool" "$shards" "$@")
merge_command=(sbatch "${common[@]}" --cpus-per-task="$cpus" --time="$merge_time" --dependency="afterok:ARRAY_JOB"
               --output="$logs/$tool-merge-%j.out" --job-name="handpose-$tool-merge" "$here/merge.sbatch" "$tool" "$shards" "$@")
if [ "$dry_run" -eq 1 ]; then
  echo "HANDPOSE_TOOLS=$tools ${array_command[*]@Q}"
  [ "$merge" -eq 0 ] || echo "HANDPOSE_TOOLS=$tools ${merge_command[*]@Q}"
  exit 0
fi
mkdir -p "$logs"
array_job=$("${array_command[@]}")
array_job=${array_job%%;*}
merge_job=""
if [ "$merge" -eq 1 ]; then
  merge_job=$("${merge_command[@]/afterok:ARRAY_JOB/afterok:$array_job}")
  merge_job=${merge_job%%;*}
fi
if [ "$parsable" -eq 1 ]; then
  echo "$array_job${merge_job:+ $merge_job}"
else
  echo "array job $array_job: shards $array of $shards of $tool (logs in $logs)"
  [ -z "$merge_job" ] || echo "merge job $merge_job: after every task of job $array_job succeeds"
fi
[ "$wait" -eq 1 ] || exit 0

# Waits for a job to leave the queue; a merge whose dependency can no longer be met (a task failed)
# would wait for ever, so it is cancelled and reported.
last=${merge_job:-$array_job}
while true; do
  state=$(squeue -h -j "$last" -o "%T %r" 2>/dev/null | sort -u | head -n 1 || true)
  [ -n "$state" ] || break
  case "$state" in
    *DependencyNeverSatisfied*)
      scancel "$last"
      echo "submit: job $last will never run: a task of job $array_job failed (see $logs; rerun it with --tasks)" >&2
      exit 1 ;;
  esac
  sleep 2
done
states=$(scontrol -o show job "$last" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' ' || true)
if [ "$states" != "JobState=COMPLETED " ]; then
  echo "submit: job $last ended ${states:-(no longer known to Slurm)}(see $logs)" >&2
  exit 1
fi
echo "job $last completed"
