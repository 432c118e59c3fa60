#!/usr/bin/env bash
# The main job on its embedded default, as far as the pipeline exists: evaluates the paper's own NYU
# predictions (test_predictions.mat) and DeepPrior++'s against the ground truth of NYU test frames
# 1-2000, and writes a table, a JSON report and a success-rate plot to out/demo/. Does all the set-up on
# a fresh Debian 12 machine (as root).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target evaluate

nyu=${HANDPOSE_SHARED_DATA_DIR:-../shared/data}/nyu
if [ ! -f "$nyu/nyu_test_groundtruth_label_0001-2000.txt" ]; then
  echo "run-demo: the NYU reference files are not in $nyu (set HANDPOSE_SHARED_DATA_DIR)" >&2
  exit 1
fi
mkdir -p out/demo
./build/tools/evaluate joints \
  --truth "$nyu/nyu_test_groundtruth_label_0001-2000.txt" \
  --pred "$nyu/test_predictions.mat" \
  --pred "$nyu/DeepPrior++_predictions_0001-2000.txt" \
  --camera nyu --plot out/demo/success_rate.png --report out/demo/report.json
echo "run-demo: wrote out/demo/report.json and out/demo/success_rate.png"
