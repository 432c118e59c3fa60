#!/usr/bin/env bash
# Measures what one core does in an hour, for the throughput model of docs/cluster.md: the seconds a
# frame of synth (a training frame, one camera) and of fit-dataset (one and three cameras, the
# default settings), the merges' seconds a frame, and each job's peak memory. Every job runs with one
# thread pinned to one core (taskset), as a 1-CPU task of an array job would; the 3-camera fit also
# runs on two threads and both cores, as a 2-CPU task would.
#   scripts/slurm/measure-costs.sh [FIT_FRAMES] [SYNTH_FRAMES]     defaults 6 and 100
# Environment: HANDPOSE_TOOLS (default build/tools); HANDPOSE_COSTS_DIR, a scratch folder kept
# afterwards (default: a mktemp folder, removed at the end). About 5 minutes with the defaults.
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/../.."
fit_frames=${1:-6}
synth_frames=${2:-100}
tools=$(realpath "${HANDPOSE_TOOLS:-build/tools}")
if [ -n "${HANDPOSE_COSTS_DIR:-}" ]; then
  work=$HANDPOSE_COSTS_DIR
  mkdir -p "$work"
else
  work=$(mktemp -d -t handpose-costs.XXXXXX)
  trap 'rm -rf "$work"' EXIT
fi
export HANDPOSE_NUM_THREADS=1

# Runs a command on core 0: prints "SECONDS PEAK_MB" of it (wall time, the peak resident set).
measure() {
  python3 - "$@" <<'PY'
import resource, subprocess, sys, time
began = time.monotonic()
done = subprocess.run(["taskset", "-c", "0"] + sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
seconds = time.monotonic() - began
if done.returncode != 0:
    sys.stderr.write(done.stderr.decode())
    sys.exit(done.returncode)
print("%.2f %.0f" % (seconds, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024))
PY
}

report() {  # name, frames, "SECONDS PEAK_MB"
  read -r seconds peak <<<"$3"
  awk -v name="$1" -v n="$2" -v s="$seconds" -v m="$peak" \
    'BEGIN { printf "%-34s %8d frames %9.2f s %9.4f s a frame %9.0f frames a core-hour  peak %5.0f MB\n", name, n, s, s / n, 3600 * n / s, m }'
}

rm -rf "$work/training" "$work/sequence" "$work/long" "$work/fit1" "$work/fit3" "$work/quick"
synth=(--out "$work/training" --frames "$synth_frames" --users 4 --seed 3)
report "synth, training frames (1 camera)" "$synth_frames" "$(measure "$tools/synth" "${synth[@]}")"
# The merge of a finished set reads every frame back and writes the summary files again.
report "synth merge" "$synth_frames" "$(measure "$tools/synth" "${synth[@]}" --merge-shards 1)"
"$tools/synth" --out "$work/sequence" --frames "$fit_frames" --cameras 3 --sequence --seed 4 >/dev/null 2>&1
init=$work/sequence/coefficients.txt
# A fit's time is its frames' and its sequence's shape estimate's, which the run report tells apart.
fit_report() {  # name, cameras, output
  local timing
  timing=$(measure "$tools/fit-dataset" --data "$work/sequence" --init "$init" --cameras "$2" --out "$work/$3" \
    --report "$work/$3.json")
  report "$1, all" "$fit_frames" "$timing"
  python3 - "$work/$3.json" "$fit_frames" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); n = int(sys.argv[2])
fitting = r["seconds_per_frame"] * r["frames_fitted"] - r["calibration_seconds"]
print("  of which the frames %.2f s a frame (%.0f frames a core-hour), the sequence's shape estimate %.1f s"
      % (fitting / n, 3600 * n / fitting, r["calibration_seconds"]))
PY
}
fit_report "fit-dataset, 3 cameras (defaults)" 1,2,3 fit3
fit_report "fit-dataset, 1 camera (defaults)" 1 fit1
# The peer: the same 3-camera fit on two threads and both cores, as a 2-CPU task would run it.
rm -rf "$work/fit3"
HANDPOSE_NUM_THREADS=2 "$tools/fit-dataset" --data "$work/sequence" --init "$init" --cameras 1,2,3 --out "$work/fit3" \
  --report "$work/fit3-2.json" >/dev/null 2>&1
python3 - "$work/fit3-2.json" "$fit_frames" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); n = int(sys.argv[2])
fitting = r["seconds_per_frame"] * r["frames_fitted"] - r["calibration_seconds"]
print("fit-dataset, 3 cameras, 2 threads on 2 cores: the frames %.2f s a frame, the shape estimate %.1f s"
      % (fitting / n, r["calibration_seconds"]))
PY
# The merge reads every frame's record: timed on a longer sequence fitted cheaply (3 cameras, so that
# the hand stays in view).
"$tools/synth" --out "$work/long" --frames "$synth_frames" --cameras 3 --sequence --seed 5 >/dev/null 2>&1
quick=(--data "$work/long" --init "$work/long/coefficients.txt" --cameras 1,2,3 --dataset-masks --no-shape-estimate
       --generations 1 --global-generations 0 --simplex-evaluations 0 --finger-generations 0 --out "$work/quick")
"$tools/fit-dataset" "${quick[@]}" >/dev/null 2>&1
report "fit-dataset merge" "$synth_frames" "$(measure "$tools/fit-dataset" "${quick[@]}" --merge-shards 1)"
