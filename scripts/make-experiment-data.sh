#!/usr/bin/env bash
# Makes the synthetic datasets that docs/results.md's figures were measured on (forests, ConvNets,
# tracking), by name, with the recorded commands and seeds. Each name says what the set holds:
#   forest-*        the forest's training sets          convnet-validation  the ConvNet's validation set
#   nyu-*, synth-*  ConvNet training sets, through NYU poses 1001-2000 or synth's own poses
#   pool-*          the same through NYU's whole test set's poses (needs NYU_FULL_TEST_LABELS)
#   *-heldout*      held-out sets (NYU poses 1-1000 or new seeds); *-tuning-* the tracker's tuning sets
# On the 2 idle cores a 200-frame sequence takes about 1 min, a 3,000-frame training set 5-8 min.
#   scripts/make-experiment-data.sh OUT_DIR [SET ...]      (no SET: every set in `order` below)
# Environment: HANDPOSE_TOOLS (default build/tools), HANDPOSE_SHARED_DATA_DIR (default ../shared/data),
# JOBS (sets made side by side, default the number of cores), NYU_FULL_TEST_LABELS (the pN* sets only).
# First fits the default hand to NYU's test labels (42 DOF, independent frames) and splits the fits
# into frames 1-1000 (held-out poses) and 1001-2000 (training poses). A set whose synth run finished
# is skipped; an unfinished one resumes (synth writes atomically and resumes).
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 OUT_DIR [SET ...]" >&2
  exit 2
fi
out=$1
shift
tools=$(realpath "${HANDPOSE_TOOLS:-build/tools}")
nyu=$(realpath -m "${HANDPOSE_SHARED_DATA_DIR:-../shared/data}/nyu")
jobs=${JOBS:-$(nproc)}
mkdir -p "$out"
cd "$out"
# One run at a time on a folder: a second one would start synth on the sets the first is making. The
# lock is held until the last child exits (an orphaned xargs still holds it).
exec 9> .make-experiment-data.lock
flock -n 9 || { echo "make-experiment-data: another run is making sets in $PWD" >&2; exit 1; }

labels="$nyu/nyu_test_groundtruth_label_0001-2000.txt"
if [ ! -f nyu_poses_1001-2000.jsonl ]; then
  [ -f "$labels" ] || { echo "make-experiment-data: $labels is missing (set HANDPOSE_SHARED_DATA_DIR)" >&2; exit 1; }
  "$tools/fit-keypoints" --labels "$labels" --camera nyu --dof 42 --method lm --independent --out nyufit.jsonl > nyufit.log
  head -n 1000 nyufit.jsonl > nyu_poses_0001-1000.jsonl.part && mv nyu_poses_0001-1000.jsonl.part nyu_poses_0001-1000.jsonl
  tail -n +1001 nyufit.jsonl > nyu_poses_1001-2000.jsonl.part && mv nyu_poses_1001-2000.jsonl.part nyu_poses_1001-2000.jsonl
fi

# Optional: NYU's whole test set (8,252 frames of two people: frames 1-2440 and 2441-8252). Its labels
# are not in ../shared/data, which has frames 1-2000; NYU_FULL_TEST_LABELS names the file (e.g.
# evaluation/groundtruth/nyu/nyu_test_groundtruth_label.txt of github.com/xinghaochen/awesome-hand-pose-
# estimation, whose first 2,000 lines are ../shared/data's). The pose pool of the pN* sets: the fits of
# frames 1001-2440 and 2441-8252 (each person's scale estimated on their own frames), never 1-1000.
if [ -n "${NYU_FULL_TEST_LABELS:-}" ] && [ ! -f nyu_pool_1001-8252.jsonl ]; then
  full=$(realpath "$NYU_FULL_TEST_LABELS")
  head -n 2440 "$full" > nyu_full_0001-2440.txt
  tail -n +2441 "$full" > nyu_full_2441-8252.txt
  "$tools/fit-keypoints" --labels nyu_full_0001-2440.txt --camera nyu --dof 42 --method lm --independent \
    --out nyu_full_fit_0001-2440.jsonl > nyu_full_fit.log
  "$tools/fit-keypoints" --labels nyu_full_2441-8252.txt --camera nyu --dof 42 --method lm --independent \
    --out nyu_full_fit_2441-8252.jsonl >> nyu_full_fit.log
  # The second person's fits are numbered from 1; the pool's frames must increase.
  { tail -n +1001 nyu_full_fit_0001-2440.jsonl
    awk '{ sub(/^\{"frame":[0-9]+/, "{\"frame\":" (NR + 2440)); print }' nyu_full_fit_2441-8252.jsonl
  } > nyu_pool_1001-8252.jsonl.part && mv nyu_pool_1001-8252.jsonl.part nyu_pool_1001-8252.jsonl
fi

thick="--min-thickness-mm 0 --max-thickness-mm 8"
train_poses="--example-poses nyu_poses_1001-2000.jsonl"
pool_poses="--example-poses nyu_pool_1001-8252.jsonl"
held_out_poses="--example-poses nyu_poses_0001-1000.jsonl"
mix="--example-orientation-mix 0.5 --example-digit-mix 0.5 --example-rotation-spread 0.25 --example-angle-spread 0.08"
digits="--example-orientation-mix 0.5 --example-digit-mix 1.0 --example-rotation-spread 0.25 --example-angle-spread 0.08"
declare -A recipe=(
  # Training sets of the forest (docs/results.md, "Hand segmentation forest") and the ConvNet.
  [forest-nyu-poses]="--frames 1500 --users 50 --seed 1 $thick $train_poses"
  [forest-synth-poses]="--frames 1500 --users 50 --seed 1 $thick"
  [nyu-poses-1]="--frames 4000 --users 40 --seed 11 $thick $train_poses"
  [nyu-poses-2]="--frames 3700 --users 37 --seed 12 $thick $train_poses"
  [synth-poses-1]="--frames 4000 --users 40 --seed 13 $thick"
  [nyu-poses-wide-angles]="--frames 4000 --users 40 --seed 31 $thick $train_poses --example-angle-spread 0.15"
  [synth-poses-2]="--frames 4000 --users 40 --seed 21 $thick"
  [synth-poses-3]="--frames 4000 --users 40 --seed 22 $thick"
  [nyu-mixed-1]="--frames 3000 --users 30 --seed 31 $thick $train_poses $mix"
  [nyu-mixed-2]="--frames 3000 --users 30 --seed 32 $thick $train_poses $mix"
  [synth-any-orientation-1]="--frames 2000 --users 20 --seed 41 $thick --max-rotation 3.14159"
  [synth-any-orientation-2]="--frames 2000 --users 20 --seed 42 $thick --max-rotation 3.14159"
  [nyu-any-orientation-1]="--frames 3000 --users 30 --seed 51 $thick $train_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [nyu-any-orientation-2]="--frames 3000 --users 30 --seed 52 $thick $train_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [nyu-any-orientation-3]="--frames 3000 --users 30 --seed 53 $thick $train_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [nyu-any-orientation-4]="--frames 3000 --users 30 --seed 54 $thick $train_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  # Every digit from another training fit: new combinations of familiar digits.
  [nyu-digit-mix-1]="--frames 4000 --users 40 --seed 61 $thick $train_poses $digits"
  [nyu-digit-mix-2]="--frames 3000 --users 30 --seed 62 $thick $train_poses $digits"
  # More frames of the training fits for warm restarts of the shipped network (data/models/README.md):
  # smooth sequences through them, which turn the hand edge-on as the tracking sequences do, and more
  # digit combinations.
  [nyu-sequence-1]="--frames 3000 --users 30 --sequence --seed 71 $thick $train_poses"
  [nyu-sequence-2]="--frames 3000 --users 30 --sequence --seed 72 $thick $train_poses"
  [nyu-digit-mix-3]="--frames 3500 --users 35 --seed 63 $thick $train_poses $digits"
  [nyu-digit-mix-4]="--frames 3500 --users 35 --seed 64 $thick $train_poses $digits"
  # From the pose pool of NYU's whole test set (needs NYU_FULL_TEST_LABELS, above).
  [pool-any-orientation-1]="--frames 3000 --users 30 --seed 151 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-any-orientation-2]="--frames 3000 --users 30 --seed 152 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-any-orientation-3]="--frames 3000 --users 30 --seed 153 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-digit-mix-1]="--frames 3500 --users 35 --seed 161 $thick $pool_poses $digits"
  [pool-digit-mix-2]="--frames 3500 --users 35 --seed 162 $thick $pool_poses $digits"
  [pool-digit-mix-3]="--frames 3500 --users 35 --seed 163 $thick $pool_poses $digits"
  [pool-digit-mix-4]="--frames 3500 --users 35 --seed 164 $thick $pool_poses $digits"
  [pool-poses-1]="--frames 2000 --users 20 --seed 111 $thick $pool_poses"
  # More new combinations of the pool's digits.
  [pool-digit-mix-5]="--frames 3500 --users 35 --seed 165 $thick $pool_poses $digits"
  [pool-digit-mix-6]="--frames 3500 --users 35 --seed 166 $thick $pool_poses $digits"
  # The pool's poses in any orientation, and more digit combinations (pool-restart-5).
  [pool-any-orientation-4]="--frames 3000 --users 30 --seed 154 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-any-orientation-5]="--frames 3000 --users 30 --seed 155 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-digit-mix-7]="--frames 3500 --users 35 --seed 167 $thick $pool_poses $digits"
  [pool-digit-mix-8]="--frames 3500 --users 35 --seed 168 $thick $pool_poses $digits"
  # More of the pool in any orientation and more digit combinations (pool-restart-6).
  [pool-any-orientation-6]="--frames 3000 --users 30 --seed 156 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-any-orientation-7]="--frames 3000 --users 30 --seed 157 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-any-orientation-8]="--frames 3000 --users 30 --seed 158 $thick $pool_poses $mix --example-random-orientation 0.7 --max-rotation 3.14159"
  [pool-digit-mix-9]="--frames 3500 --users 35 --seed 169 $thick $pool_poses $digits"
  # Smooth sequences through the pool's poses (pool-restart-7), which pass through
  # poses between them and turn the hand edge-on, as the tracking sequences do (the pool's poses
  # only: never poses 1-1000).
  [pool-sequence-1]="--frames 3000 --users 30 --sequence --seed 171 $thick $pool_poses"
  [pool-sequence-2]="--frames 3000 --users 30 --sequence --seed 172 $thick $pool_poses"
  [pool-sequence-3]="--frames 3000 --users 30 --sequence --seed 173 $thick $pool_poses"
  [pool-sequence-4]="--frames 3000 --users 30 --sequence --seed 174 $thick $pool_poses"
  # Validation and held-out sets: poses 1-1000 or new seeds, never trained on.
  [convnet-validation]="--frames 300 --users 3 --seed 3 $held_out_poses"
  [forest-heldout]="--frames 300 --users 10 --seed 5 $held_out_poses"
  [nyu-train-poses-check]="--frames 200 --users 2 --seed 4 $thick $train_poses"
  [synth-heldout]="--frames 200 --users 2 --seed 2"
  [nyu-heldout-sequence]="--frames 200 --sequence --seed 13 $held_out_poses"
  [synth-heldout-sequence]="--frames 200 --sequence --seed 13"
  # The tracker's tuning sequences (docs/results.md, "Tracking"): never trained on nor reported
  # as held out.
  [nyu-tuning-sequence-21]="--frames 200 --sequence --seed 21 $held_out_poses"
  [nyu-tuning-sequence-31]="--frames 200 --sequence --seed 31 $held_out_poses"
  [nyu-tuning-sequence-41]="--frames 200 --sequence --seed 41 $held_out_poses"
  [nyu-tuning-sequence-51]="--frames 200 --sequence --seed 51 $held_out_poses"
  [synth-tuning-sequence]="--frames 200 --sequence --seed 21"
  # The tracker's thickness tuning sequences: one user each, thickness offsets drawn in [-2, 6] mm.
  [thickness-tuning-sequence-21]="--frames 200 --sequence --seed 21 $held_out_poses --min-thickness-mm -2 --max-thickness-mm 6"
  [thickness-tuning-sequence-22]="--frames 200 --sequence --seed 22 $held_out_poses --min-thickness-mm -2 --max-thickness-mm 6"
  [thickness-tuning-sequence-23]="--frames 200 --sequence --seed 23 $held_out_poses --min-thickness-mm -2 --max-thickness-mm 6"
  [thickness-tuning-sequence-24]="--frames 200 --sequence --seed 24 $held_out_poses --min-thickness-mm -2 --max-thickness-mm 6"
)
pool_sets=(pool-any-orientation-1 pool-any-orientation-2 pool-any-orientation-3 pool-any-orientation-4 pool-any-orientation-5 pool-any-orientation-6 pool-any-orientation-7 pool-any-orientation-8 pool-digit-mix-1 pool-digit-mix-2 pool-digit-mix-3 pool-digit-mix-4 pool-digit-mix-5 pool-digit-mix-6 pool-digit-mix-7 pool-digit-mix-8 pool-digit-mix-9 pool-poses-1 pool-sequence-1 pool-sequence-2 pool-sequence-3 pool-sequence-4)  # only by name, with NYU_FULL_TEST_LABELS
order=(forest-nyu-poses forest-synth-poses convnet-validation forest-heldout nyu-train-poses-check synth-heldout nyu-heldout-sequence synth-heldout-sequence nyu-tuning-sequence-21 nyu-tuning-sequence-31 nyu-tuning-sequence-41 nyu-tuning-sequence-51 synth-tuning-sequence nyu-any-orientation-1 nyu-any-orientation-2 nyu-poses-1 nyu-poses-2 synth-poses-1 nyu-mixed-1 nyu-mixed-2 synth-any-orientation-1 synth-any-orientation-2 synth-poses-2 synth-poses-3 nyu-poses-wide-angles nyu-any-orientation-3 nyu-any-orientation-4 nyu-digit-mix-1 nyu-digit-mix-2 nyu-sequence-1 nyu-sequence-2 nyu-digit-mix-3 nyu-digit-mix-4)
sets=("$@")
[ ${#sets[@]} -gt 0 ] || sets=("${order[@]}")
for set in "${sets[@]}"; do
  if [[ $set == pN* && ! -f nyu_pool_1001-8252.jsonl ]]; then
    echo "make-experiment-data: $set needs NYU's whole test set: set NYU_FULL_TEST_LABELS (see the script)" >&2
    exit 2
  fi
  [ -n "${recipe[$set]:-}" ] || { echo "make-experiment-data: no recipe named '$set' (known: ${order[*]} ${pool_sets[*]})" >&2; exit 2; }
done

make_set() {
  local set=$1 args=$2
  if [ -f "$set.done" ]; then return 0; fi
  # shellcheck disable=SC2086  # the recipe is a list of words
  if "$tools/synth" --out "$set" $args > "$set.log" 2>&1; then
    touch "$set.done" && echo "$set done ($(date +%H:%M:%S))"
  else
    echo "make-experiment-data: $set failed: $(tail -n 1 "$set.log") (log: $PWD/$set.log)" >&2
    return 1
  fi
}
export -f make_set
export tools
for set in "${sets[@]}"; do printf '%s\0%s\0' "$set" "${recipe[$set]}"; done |
  xargs -0 -n 2 -P "$jobs" bash -c 'make_set "$0" "$1"'
