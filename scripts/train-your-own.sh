#!/usr/bin/env bash
# Trains models of your own on small defaults: the whole chain of the paper on synthetic data, then
# the NYU reference figures. About 10 minutes on 2 cores. Everything lands in out/train-your-own/ (the
# shipped models on real frames: scripts/run-demo.sh):
#   1. synth         a training set (independent poses, several users), a held-out test sequence
#                    and a short 3-camera sequence for the offline fitting
#   2. train-forest  the per-pixel hand/background forest; evaluate segmentation on the test sequence
#   3. fit-dataset   the offline model fit (PrPSO + Nelder-Mead against EGL renderings) of the
#                    3-camera sequence; evaluate fit against its ground truth
#   4. train-convnet the multi-resolution heat-map network (the paper's architecture)
#   5. track         forest -> ConvNet -> IK on the held-out sequence, with pictures (--viz)
#   6. evaluate      joints of the tracked poses against the sequence's truth; the paper's own NYU
#                    predictions and DeepPrior++'s against the NYU ground truth
# Does all the set-up on a fresh Debian 12 machine (as root). HANDPOSE_DEMO_SCALE=2 doubles the data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target synth train-forest fit-dataset train-convnet track evaluate

scale=${HANDPOSE_DEMO_SCALE:-1}
out=out/train-your-own
tools=build/tools
mkdir -p "$out"
stage() { printf '\n== %s (%s)\n' "$1" "$(date +%H:%M:%S)"; }

stage "1. synthetic data"
"$tools/synth" --out "$out/train" --frames $((600 * scale)) --users $((6 * scale)) --seed 1
"$tools/synth" --out "$out/test" --frames 60 --sequence --seed 2 --preview "$out/test_frame1.png"
"$tools/synth" --out "$out/fit_truth" --frames 4 --cameras 3 --sequence --seed 3

stage "2. forest"
"$tools/train-forest" --data "$out/train" --out "$out/forest.bin" --trees 2 --height 18 --candidates 2000 \
  --pixels-per-image 1000 --seed 1
"$tools/evaluate" segmentation --forest "$out/forest.bin" --data "$out/test" --report "$out/segmentation.json" | tail -3

stage "3. offline model fitting (3 cameras)"
head -1 "$out/fit_truth/coefficients.txt" > "$out/fit_init.txt"
"$tools/fit-dataset" --data "$out/fit_truth" --out "$out/fit" --init "$out/fit_init.txt" --cameras 1 2 3 \
  --forest "$out/forest.bin" --report "$out/fit.json"
"$tools/evaluate" fit --truth "$out/fit_truth" --pred "$out/fit" --report "$out/fit_evaluation.json" | tail -4

stage "4. ConvNet"
"$tools/train-convnet" --data "$out/train" --val "$out/test" --out "$out/convnet.bin" --arch paper \
  --epochs $((6 * scale)) --seed 1 --report "$out/convnet.json" --curve "$out/convnet_curve.csv" \
  --curve-plot "$out/convnet_curve.png" | tail -4

stage "5. tracking"
"$tools/track" --forest "$out/forest.bin" --convnet "$out/convnet.bin" --input "$out/test" \
  --out "$out/poses.jsonl" --viz "$out/viz" --report "$out/track.json"

stage "6. evaluation"
"$tools/evaluate" joints --truth "$out/test/joint_data.mat" --pred "$out/poses.jsonl" --camera nyu \
  --plot "$out/track_success_rate.png" --report "$out/track_evaluation.json"
nyu=${HANDPOSE_SHARED_DATA_DIR:-../shared/data}/nyu
if [ -f "$nyu/nyu_test_groundtruth_label_0001-2000.txt" ]; then
  "$tools/evaluate" joints --truth "$nyu/nyu_test_groundtruth_label_0001-2000.txt" --pred "$nyu/test_predictions.mat" \
    --pred "$nyu/DeepPrior++_predictions_0001-2000.txt" --camera nyu --plot "$out/nyu_success_rate.png" \
    --report "$out/nyu_report.json"
else
  echo "train-your-own: the NYU reference files are not in $nyu (set HANDPOSE_SHARED_DATA_DIR); skipped"
fi
printf '\ntrain-your-own: done. Pictures: %s/viz/track_*.png (tracking), %s/test_frame1.png, %s/convnet_curve.png,\n' "$out" "$out" "$out"
printf '          %s/track_success_rate.png, %s/nyu_success_rate.png; reports: %s/*.json\n' "$out" "$out" "$out"
