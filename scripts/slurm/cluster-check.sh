#!/usr/bin/env bash
# Runs each long job once in one process and once as an array job and its merge on a Slurm cluster,
# and compares the outputs byte for byte (docs/results.md, "Cluster"):
#   scripts/slurm/cluster-check.sh [SHARDS]       default 4
# synth: a 200-frame training set (1 camera, 4 users); train-forest: 4 trees on it; fit-dataset: a
# 3-camera synthetic capture of 4 sequences of 5 frames at the default settings. Prints, a job, the
# one process's seconds, the array's and the merge's (from Slurm's start and end times, so whole
# seconds), and whether every output is identical: all bytes, but for fit-dataset's per-frame
# seconds (normalised below) and the shards' own files (forest.bin.shard-k-of-N, REPORT.shard-k-of-N).
# Uses the cluster SLURM_CONF names, or starts scripts/slurm/local-cluster.sh's (as root) and stops
# it after. Environment: HANDPOSE_TOOLS (default build/tools); HANDPOSE_CLUSTER_CHECK_DIR, a folder
# kept afterwards (default: a mktemp folder on this machine, removed at the end: on a real cluster
# name one on the shared filesystem). About 10 minutes on 2 cores.
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/../.."
shards=${1:-4}
export HANDPOSE_TOOLS=$(realpath "${HANDPOSE_TOOLS:-build/tools}")
tools=$HANDPOSE_TOOLS
if [ -n "${HANDPOSE_CLUSTER_CHECK_DIR:-}" ]; then
  work=$HANDPOSE_CLUSTER_CHECK_DIR
  mkdir -p "$work"
  work=$(realpath "$work")
  cleanup=()
else
  work=$(mktemp -d -t handpose-cluster-check.XXXXXX)
  cleanup=(rm -rf "$work")
fi
started_cluster=0
if [ -z "${SLURM_CONF:-}" ]; then
  bash scripts/slurm/local-cluster.sh start "$work/cluster" >/dev/null
  export SLURM_CONF=$work/cluster/slurm.conf
  started_cluster=1
fi
finish() {
  [ "$started_cluster" -eq 0 ] || bash scripts/slurm/local-cluster.sh stop "$work/cluster" >/dev/null
  [ ${#cleanup[@]} -eq 0 ] || "${cleanup[@]}"
}
trap finish EXIT

# A job's start and end (seconds since the epoch) as Slurm recorded them: the earliest start and the
# latest end over an array's tasks.
job_seconds() {
  scontrol -o show job "$1" | python3 -c '
import sys, datetime
starts, ends = [], []
for line in sys.stdin:
    fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
    starts.append(datetime.datetime.fromisoformat(fields["StartTime"]))
    ends.append(datetime.datetime.fromisoformat(fields["EndTime"]))
print(int((max(ends) - min(starts)).total_seconds()))'
}

# Compares two output folders: every file but the shards' own, JSON without "seconds" of fit-dataset's frames.
compare() {
  python3 - "$1" "$2" <<'PY'
import json, os, re, sys
one, cluster = sys.argv[1], sys.argv[2]
def files(root):
    found = set()
    for folder, _, names in os.walk(root):
        for name in names:
            if re.search(r"\.shard-\d+-of-\d+$", name) or name.startswith("."): continue
            found.add(os.path.relpath(os.path.join(folder, name), root))
    return found
def normalised(path):
    data = open(path, "rb").read()
    name = os.path.basename(path)
    if name.startswith("frame_") and name.endswith(".json"):
        value = json.loads(data); value.pop("seconds", None); return json.dumps(value)
    if name == "fit_report.json":
        value = json.loads(data)
        for frame in value["per_frame"]: frame.pop("seconds", None)
        return json.dumps(value)
    if name == "report.json":
        value = json.loads(data)
        return json.dumps({k: value[k] for k in ("frames", "frames_done", "complete", "trees", "validation") if k in value})
    return data
a, b = files(one), files(cluster)
if a != b:
    print("different files: only in one process's %s, only in the cluster's %s" % (sorted(a - b)[:5], sorted(b - a)[:5]))
    sys.exit(1)
different = [f for f in sorted(a) if normalised(os.path.join(one, f)) != normalised(os.path.join(cluster, f))]
print("%d files identical" % len(a) if not different else "%d of %d files differ, e.g. %s" % (len(different), len(a), different[:5]))
sys.exit(1 if different else 0)
PY
}

failed=0
run_job() {  # tool, then its arguments with OUT standing for the output folder
  local tool=$1
  shift
  local one=("${@//OUT/$work/$tool/one}") cluster=("${@//OUT/$work/$tool/cluster}")
  rm -rf "$work/$tool"
  mkdir -p "$work/$tool/one" "$work/$tool/cluster"
  local began=$SECONDS
  "$tools/$tool" "${one[@]}" >"$work/$tool/one.log" 2>&1
  local one_seconds=$((SECONDS - began))
  local ids
  ids=$(cd "$work" && bash "$OLDPWD/scripts/slurm/submit.sh" "$tool" --shards "$shards" --cpus-per-task 1 --mem 2G \
    --logs "$work/$tool/logs" --parsable -- "${cluster[@]}")
  local array=${ids% *} merge=${ids#* }
  while [ -n "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; do sleep 1; done
  local result
  result=$(compare "$work/$tool/one" "$work/$tool/cluster") || failed=1
  printf '%-12s one process %4d s (2 threads); %d shards of 1 CPU %4d s, merge %3d s; %s\n' "$tool" "$one_seconds" "$shards" \
    "$(job_seconds "$array")" "$(job_seconds "$merge")" "$result"
}

"$tools/synth" --out "$work/capture" --frames 20 --cameras 3 --users 4 --sequence --seed 21 >/dev/null 2>&1
run_job synth --out OUT/train --frames 200 --users 4 --seed 22 --max-thickness-mm 8 --report OUT/report.json
run_job train-forest --data "$work/synth/one/train" --out OUT/forest.bin --trees 4 --height 20 --candidates 4000 \
  --pixels-per-image 600 --background-per-hand 5 --min-samples 50 --report OUT/report.json
run_job fit-dataset --data "$work/capture" --cameras 1,2,3 --init "$work/capture/coefficients.txt" --out OUT/fit \
  --report OUT/report.json
exit "$failed"
