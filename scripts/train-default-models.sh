#!/usr/bin/env bash
# Remakes the shipped models of data/models/ (their card: data/models/README.md) from nothing but the
# repository and ../shared/data, every seed fixed:
#   scripts/train-default-models.sh [WORK_DIR]    (default: $HOME/.cache/handpose/default-models)
# Steps, in order (each prints its time; about 2.5 h on 2 idle cores):
#   tools      builds the tools it runs (build/; set HANDPOSE_TOOLS to use others)
#   data       fits the model to NYU's test labels and makes the synthetic training sets
#              (scripts/make-experiment-data.sh): poses of NYU frames 1001-2000 and synth's own, never
#              of frames 1-1000, which stay held out (data-held-out makes those sets)
#   forest     the hand/background forest
#   convnet    the paper's ConvNet from random weights
#   data-restarts, convnet-restart-1 .. -3
#              more synthetic frames of the same poses, then warm restarts of the ConvNet on all of them
#   export     the last ConvNet with int8 fully connected weights, the forest as it is
#   evaluate   held-out figures of the exported models (heat maps, tracking, NYU frame 1)
#   install    copies the models into data/models/
# A finished step is marked WORK_DIR/<step>.done and skipped when the script runs again; an unfinished
# one resumes (synth, train-forest and train-convnet go on from what they wrote), so the script can be
# stopped at any point and run again.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
work=$(realpath -m "${1:-$HOME/.cache/handpose/default-models}")
shared=$(realpath -m "${HANDPOSE_SHARED_DATA_DIR:-../shared/data}")
export HANDPOSE_SHARED_DATA_DIR=$shared
mkdir -p "$work"
exec 9> "$work/.train-default-models.lock"
flock -n 9 || { echo "train-default-models: another run is working in $work" >&2; exit 1; }
[ -f "$shared/nyu/nyu_test_groundtruth_label_0001-2000.txt" ] ||
  { echo "train-default-models: $shared/nyu holds no NYU labels (set HANDPOSE_SHARED_DATA_DIR)" >&2; exit 1; }

started=$(date +%s)
elapsed() { local s=$(($(date +%s) - $1)); printf '%dh %02dm %02ds' $((s / 3600)) $((s % 3600 / 60)) $((s % 60)); }
# step NAME COMMAND...: runs COMMAND unless NAME is done, then marks it done and prints its time.
step() {
  local name=$1 t0
  shift
  if [ -f "$work/$name.done" ]; then
    echo "== $name: done in an earlier run"
    return 0
  fi
  t0=$(date +%s)
  echo "== $name ($(date +%H:%M:%S))"
  "$@"
  touch "$work/$name.done"
  echo "== $name took $(elapsed "$t0")"
}

build_tools() {
  bash scripts/install-deps.sh
  if [ -n "${HANDPOSE_TOOLS:-}" ]; then return 0; fi
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build build -j"$(nproc)" --target synth fit-keypoints train-forest train-convnet convert-convnet \
    evaluate track
}
# The tools step always runs: a source change since the last run must reach the tools.
echo "== tools ($(date +%H:%M:%S))"
build_tools
tools=$(realpath "${HANDPOSE_TOOLS:-build/tools}")
export HANDPOSE_TOOLS=$tools

# The sets, by their recipes in scripts/make-experiment-data.sh. The order of --data fixes the shuffles.
forest_data=(forest-nyu-poses forest-synth-poses)
base_data=(forest-nyu-poses forest-synth-poses nyu-any-orientation-1 nyu-any-orientation-2 nyu-any-orientation-3
           nyu-any-orientation-4 nyu-digit-mix-1 synth-any-orientation-1 nyu-digit-mix-2 synth-poses-1)
# The warm restarts' 51,000 frames: the base's and more of the same poses (synth's, sequences through
# the training fits that turn the hand edge-on as tracking does, more digit combinations).
restart_data=("${base_data[@]}" synth-poses-2 synth-poses-3 synth-any-orientation-2 nyu-sequence-1 nyu-sequence-2
              nyu-digit-mix-3 nyu-digit-mix-4)
restart_seeds=(11 12 13)
validation=convnet-validation
held_out=(nyu-heldout-sequence synth-heldout-sequence forest-heldout)
make_sets() { bash "$repo/scripts/make-experiment-data.sh" "$work" "$@"; }
# nyu-heldout-sequence's recipe through the SR305's intrinsics (another camera).
make_held_out() {
  make_sets "${held_out[@]}"
  "$tools/synth" --out "$work/nyu-heldout-sequence-sr305" --frames 200 --sequence --seed 13 \
    --example-poses "$work/nyu_poses_0001-1000.jsonl" --camera sr305 > "$work/nyu-heldout-sequence-sr305.log"
}
step data make_sets "${base_data[@]}" "$validation"

cd "$work"
train_forest() {
  "$tools/train-forest" "${forest_data[@]/#/--data=}" --out forest.bin --trees 4 --height 25 \
    --candidates 10000 --pixels-per-image 600 --background-per-hand 5 --seed 1 --max-offset 300000 \
    --min-samples 50 2>&1 | tee -a forest.log
}
step forest train_forest

adam="--arch paper --optimizer adam --weight-decay 0"
# train_convnet OUT DATA_ARRAY_NAME ARGS...: trains (or resumes) one network; the log gets every epoch.
train_convnet() {
  local out=$1 sets=$2[@]
  shift 2
  # shellcheck disable=SC2086  # the recipe is a list of words
  "$tools/train-convnet" "${!sets/#/--data=}" --val "$validation" --out "$out" "$@" --save-every-epoch \
    --curve "${out%.bin}.csv" 2>&1 | tee -a "${out%.bin}.log"
}
# From random weights: the recipe of docs/results.md, "ConvNet" (28,000 frames, 46 epochs).
# shellcheck disable=SC2086
step convnet train_convnet convnet-base.bin base_data $adam --learning-rate 0.0001 --lr-patience 3 \
  --lr-factor 0.5 --min-learning-rate 0.000001 --patience 12 --seed 7 --epochs 46 --lr-step-epochs 36 \
  --lr-step-factor 0.2
# Warm restarts (docs/results.md, "The shipped models"): each goes on from the last network for 9
# epochs of the 51,000 frames, at the base's first rate and a fifth of it after epoch 5, with a shuffle
# of its own; each lowered the held-out tracking error.
last=convnet-base.bin
step data-restarts make_sets "${restart_data[@]}"
for i in "${!restart_seeds[@]}"; do
  n=$((i + 1))
  # shellcheck disable=SC2086
  step "convnet-restart-$n" train_convnet "convnet-restart-$n.bin" restart_data $adam --init "$last" \
    --learning-rate 0.0001 --epochs 9 --lr-step-epochs 5 --lr-step-factor 0.2 --seed "${restart_seeds[$i]}"
  last=convnet-restart-$n.bin
done
export_models() {
  "$tools/convert-convnet" --in "$last" --out convnet.bin --fc-precision int8
  cp forest.bin forest.export.bin.part && mv forest.export.bin.part forest.export.bin
}
step export export_models
step data-held-out make_held_out

# figure NAME VALUE: one line of figures.txt (and the terminal).
figure() { printf '%-66s %s\n' "$1" "$2" | tee -a figures.txt; }
# mean_of FILE...: the mean of one number a file.
mean_of() { cat "$@" | awk '{ sum += $1 } END { printf "%.2f", sum / NR }'; }
# track_and_score INPUT TRUTH NAME SEED [TRACK ARGS...]: tracks INPUT with the exported models and
# writes NAME.mm / NAME.px (the mean 3D and 2D errors against TRUTH).
track_and_score() {
  local input=$1 truth=$2 name=$3 seed=$4
  shift 4
  "$tools/track" --forest forest.export.bin --convnet convnet.bin --input "$input" --out "$name.jsonl" \
    --seed "$seed" "$@" > /dev/null 2>&1
  "$tools/evaluate" joints --truth "$truth" --pred "$name.jsonl" --camera "${camera:-nyu}" --report "$name.json" \
    > /dev/null
  jq '.predictions[0].mean_error_mm' "$name.json" > "$name.mm"
  jq '.predictions[0].mean_error_px' "$name.json" > "$name.px"
}
evaluate_models() {
  local set seed
  rm -f figures.txt
  for set in "$validation" nyu-heldout-sequence; do
    "$tools/evaluate" heatmaps --convnet convnet.bin --data "$set" --precision int8 \
      --report "heatmaps_$set.json" > /dev/null
    figure "ConvNet heat maps, $set: mean keypoint error (heat-map px)" "$(jq .mean_uv_error_px "heatmaps_$set.json")"
  done
  "$tools/evaluate" segmentation --forest forest.export.bin --data forest-heldout --report segmentation_fbN.json > /dev/null
  figure "forest, forest-heldout (NYU poses 1-1000, 10 users): error ratio at stride 1" "$(jq .error_ratio segmentation_fbN.json)"
  # The tracker with the IK swarm's seeds 1-3.
  for set in nyu-heldout-sequence synth-heldout-sequence; do
    for seed in 1 2 3; do track_and_score "$set" "$set/joint_data.mat" "track_${set}_$seed" "$seed"; done
    figure "tracker, $set (seeds 1-3): mean 3D error (mm)" "$(mean_of track_"$set"_?.mm)"
    figure "tracker, $set (seeds 1-3): mean 2D error (px)" "$(mean_of track_"$set"_?.px)"
  done
  # The success curve of docs/results.md, "The shipped models" (seed 1; the file's name is the legend's).
  cp track_nyu-heldout-sequence_1.jsonl default-models.jsonl
  "$tools/evaluate" joints --truth nyu-heldout-sequence/joint_data.mat --pred default-models.jsonl \
    --plot success_nyu-heldout-sequence.png > /dev/null
  head -n 1 "$shared/nyu/nyu_test_groundtruth_label_0001-2000.txt" > nyu1_label.txt
  track_and_score "$shared/nyu" nyu1_label.txt track_nyu1 1
  figure "tracker, NYU test frame 1: mean 3D error (mm)" "$(cat track_nyu1.mm)"
  figure "tracker, NYU test frame 1: mean 2D error (px)" "$(cat track_nyu1.px)"
  # nyu-heldout-sequence's poses rendered through the SR305's intrinsics (synth writes mm): the forest's offsets
  # scaled to the camera's focal length, and as they are.
  jq '.depth_unit_mm = 1' "$repo/data/cameras/sr305.json" > sr305_mm.json
  local sr305=nyu-heldout-sequence-sr305
  camera=sr305_mm.json track_and_score $sr305 $sr305/joint_data.mat track_sr305 1 --camera sr305_mm.json
  camera=sr305_mm.json track_and_score $sr305 $sr305/joint_data.mat track_sr305_unscaled 1 \
    --camera sr305_mm.json --offset-scale 1
  figure "tracker, nyu-heldout-sequence through SR305's intrinsics (seed 1): mean 3D error (mm)" \
    "$(cat track_sr305.mm)"
  figure "  the same, the forest's offsets not scaled to the camera (mm)" "$(cat track_sr305_unscaled.mm)"
}
step evaluate evaluate_models

install_models() {
  mkdir -p "$repo/data/models"
  cp convnet.bin "$repo/data/models/convnet.bin.part" && mv "$repo/data/models/convnet.bin.part" "$repo/data/models/convnet.bin"
  cp forest.export.bin "$repo/data/models/forest.bin.part" && mv "$repo/data/models/forest.bin.part" "$repo/data/models/forest.bin"
  ls -l "$repo/data/models"
}
# Not marked done: a rerun copies the models again.
echo "== install ($(date +%H:%M:%S))"
install_models
echo "train-default-models: done in $(elapsed "$started") (this run); the work is in $work"
