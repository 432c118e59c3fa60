#!/usr/bin/env bash
# The main job: the shipped models (data/models/, their card data/models/README.md) track real depth
# frames and a synthetic held-out sequence, with a picture of every frame and one summary page:
#   1. NYU's test frame 1 (../shared/data/nyu), evaluated against its label (3D and 2D);
#   2. the three RealSense SR305 frames (../shared/data/sr305: their own camera, 0.125 mm depth unit),
#      which have no labels: how well the fitted model explains their depth is the figure;
#   3. a 200-frame synthetic sequence through NYU's poses of test frames 1-1000 (never trained on;
#      docs/results.md's held-out recipe), evaluated against its truth.
# Every frame's label-free figures (the share of mask pixels within 10 mm of the fitted model, the mean
# depth difference, the silhouette IoU) come from rendering the fitted model with EGL: on a GPU where
# there is one, else on the CPU through Mesa's llvmpipe (the script says which).
# Does all the set-up on a fresh Debian 12 machine (as root), builds only the tools it runs, and after
# the build takes about 2 minutes on 2 cores. Everything lands in out/demo/; open out/demo/index.html.
# To train models of your own instead: scripts/train-your-own.sh (small, ten minutes) or
# scripts/train-default-models.sh (the shipped ones, hours).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target track evaluate synth fit-keypoints

started=$(date +%s)
shared=$(realpath -m "${HANDPOSE_SHARED_DATA_DIR:-../shared/data}")
out=out/demo
tools=build/tools
labels=$shared/nyu/nyu_test_groundtruth_label_0001-2000.txt
for need in "$shared/nyu/depth_1_0000001.png" "$labels" "$shared/sr305"; do
  [ -e "$need" ] || { echo "run-demo: $need is missing (set HANDPOSE_SHARED_DATA_DIR to the reference data)" >&2; exit 1; }
done
rm -rf "$out"
mkdir -p "$out"
stage() { printf '\n== %s (%ss)\n' "$1" "$(($(date +%s) - started))"; }
# track_set NAME INPUT [ARGS...]: tracks INPUT into out/demo/NAME with pictures and a report.
track_set() {
  local name=$1 input=$2
  shift 2
  mkdir -p "$out/$name"
  "$tools/track" --input "$input" --out "$out/$name/poses.jsonl" --viz "$out/$name/viz" \
    --report "$out/$name/track.json" "$@" 2> "$out/$name/track.log" | tail -n 3
  grep -v '^track: forest' "$out/$name/track.log" >&2 || true
}

stage "1. NYU test frame 1"
track_set nyu "$shared/nyu" --camera nyu
head -n 1 "$labels" > "$out/nyu/label_0000001.txt"
"$tools/evaluate" joints --truth "$out/nyu/label_0000001.txt" --pred "$out/nyu/poses.jsonl" --camera nyu \
  --report "$out/nyu/evaluation.json" | tail -n 2

stage "2. RealSense SR305 frames (no labels)"
track_set sr305 "$shared/sr305" --camera sr305

stage "3. synthetic held-out sequence through NYU's poses of frames 1-1000"
mkdir -p "$out/synthetic"
"$tools/fit-keypoints" --labels "$labels" --camera nyu --dof 42 --method lm --independent \
  --out "$out/synthetic/nyu_fits.jsonl" > "$out/synthetic/fit-keypoints.log"
head -n 1000 "$out/synthetic/nyu_fits.jsonl" > "$out/synthetic/nyu_poses_0001-1000.jsonl"
"$tools/synth" --out "$out/synthetic/frames" --frames 200 --sequence --seed 13 \
  --example-poses "$out/synthetic/nyu_poses_0001-1000.jsonl" > "$out/synthetic/synth.log"
track_set synthetic "$out/synthetic/frames" --camera nyu
"$tools/evaluate" joints --truth "$out/synthetic/frames/joint_data.mat" --pred "$out/synthetic/poses.jsonl" \
  --camera nyu --plot "$out/synthetic/success_rate.png" --report "$out/synthetic/evaluation.json" | tail -n 2

stage "4. summary"
renderer=$(jq -r '.depth_agreement.renderer // "none"' "$out/nyu/track.json")
case $renderer in
  *llvmpipe*) gpu="no GPU: the model was rendered on the CPU by Mesa's llvmpipe ($renderer)" ;;
  none) gpu="no EGL renderer could be opened: the label-free figures are missing" ;;
  *) gpu="rendered on $renderer" ;;
esac
figure() { jq -r "$1" "$2"; }
{
  cat <<EOF
<!doctype html>
<html><head><meta charset="utf-8"><title>handpose: the shipped models on real frames</title>
<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #999;
padding:4px 8px;text-align:right}th{background:#eee}img{width:320px;margin:4px}</style></head><body>
<h1>handpose: the shipped models on real frames</h1>
<p>Models: $(sed -n 's/^track: forest \(.*\), ConvNet \(.*\)$/forest \1, ConvNet \2/p' "$out/nyu/track.log").
Depth agreement: $gpu. Made by scripts/run-demo.sh on $(date -u +%F) in $(($(date +%s) - started)) s.</p>
<h2>Against labels</h2>
<table><tr><th></th><th>frames</th><th>tracked</th><th>mean 3D error (mm)</th><th>mean 2D error (px)</th></tr>
EOF
  for set in nyu synthetic; do
    printf '<tr><th>%s</th><td>%s</td><td>%s</td><td>%.2f</td><td>%.2f</td></tr>\n' \
      "$([ $set = nyu ] && echo 'NYU test frame 1' || echo 'synthetic held-out sequence (200 frames)')" \
      "$(figure .frames "$out/$set/track.json")" "$(figure .tracked "$out/$set/track.json")" \
      "$(figure '.predictions[0].mean_error_mm' "$out/$set/evaluation.json")" \
      "$(figure '.predictions[0].mean_error_px' "$out/$set/evaluation.json")"
  done
  cat <<EOF
</table>
<h2>Without labels: how well the fitted model explains the depth</h2>
<table><tr><th>frame</th><th>mask pixels</th><th>within 10 mm of the model</th><th>mean |difference| (mm)</th>
<th>silhouette IoU</th></tr>
EOF
  for set in nyu sr305 synthetic; do
    # Every real frame; the synthetic sequence's mean only.
    [ "$set" = synthetic ] || jq -r --arg set "$set" '.depth_agreement.per_frame[]? |
      "<tr><th>\($set) \(.frame)</th><td>\(.mask_pixels)</td>" +
      "<td>\(.within_10mm * 1000 | round / 10) %</td><td>\(.mean_abs_difference_mm * 10 | round / 10)</td>" +
      "<td>\(.silhouette_iou * 1000 | round / 1000)</td></tr>"' "$out/$set/track.json"
    jq -r --arg set "$set" '.depth_agreement | select(.frames? > 1) |
      "<tr><th>\($set), mean of \(.frames)</th><td>\(.mean.mask_pixels)</td>" +
      "<td>\(.mean.within_10mm * 1000 | round / 10) %</td><td>\(.mean.mean_abs_difference_mm * 10 | round / 10)</td>" +
      "<td>\(.mean.silhouette_iou * 1000 | round / 1000)</td></tr>"' "$out/$set/track.json"
  done
  echo '</table><h2>Pictures (track_*: depth, mask, keypoints, the fitted model; agreement_*: mask pixels the model explains within 10 mm green, further off orange, missed red, the model outside the mask blue)</h2>'
  for picture in "$out"/nyu/viz/*.png "$out"/sr305/viz/*.png; do
    echo "<img src=\"${picture#"$out"/}\" title=\"${picture#"$out"/}\">"
  done
  echo '<p>The synthetic sequence: synthetic/viz/ (every frame), synthetic/success_rate.png:</p>'
  echo '<img src="synthetic/success_rate.png"></body></html>'
} > "$out/index.html.part"
mv "$out/index.html.part" "$out/index.html"

printf '\nrun-demo: %s\n' "$gpu"
printf 'run-demo: label-free figures (share of mask pixels within 10 mm, mean |difference|, silhouette IoU):\n'
for set in nyu sr305; do
  jq -r --arg set "$set" '.depth_agreement.per_frame[]? | "  \($set) frame \(.frame): " +
    "\(.within_10mm * 1000 | round / 10) %, \(.mean_abs_difference_mm * 10 | round / 10) mm, IoU \(.silhouette_iou * 1000 | round / 1000)"' \
    "$out/$set/track.json"
done
printf 'run-demo: done in %s s after the build. Open %s/index.html\n' "$(($(date +%s) - started))" "$out"
