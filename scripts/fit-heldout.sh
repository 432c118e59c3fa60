#!/usr/bin/env bash
# The fitting figures of docs/results.md, "Model fitting": held-out synthetic sequences of 40 frames
# and 3 cameras fitted by fit-dataset from a hand-posed start (frame 1's truth moved by (6, -5, 10) mm
# and 0.05, 0.1, 0.15, -0.1 rad on the orientation's x, the thumb's first angle and the little and
# middle fingers' flexion), then evaluated against synth's truth. Each mode says what is handed in:
#   oracle         the user's true shape and masks (--oracle-shape --dataset-masks: the truth in reach)
#   default-shape  the project's default shape (scale 1, --no-shape-estimate), the true masks
#   estimated      the shape estimated from the frames (fit-dataset's default), the true masks
#   none           the estimated shape and the shipped forest's masks: what a real capture gets
#   scripts/fit-heldout.sh [WORK_DIR]     (env SEEDS, MODES, CAMERAS, FIT_SEED, FRAMES, TOOLS)
# It builds what it needs into build/ (unless TOOLS names a folder of built tools), keeps every
# sequence and fit in WORK_DIR (resumes when rerun) and prints one line a sequence and mode (with the
# estimated scale against the truth's), then the mean of each mode.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/handpose-fit-heldout}
seeds=${SEEDS:-42 64 75 86 97 108}
modes=${MODES:-oracle default-shape estimated none}
cameras=${CAMERAS:-1,2,3}
fit_seed=${FIT_SEED:-1}
frames=${FRAMES:-40}
tools=${TOOLS:-build/tools}
if [[ -z ${TOOLS:-} ]]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j"$(nproc)" --target synth fit-dataset evaluate >/dev/null
fi
mkdir -p "$work"
results="$work/results-cameras${cameras//,/}.txt"
: >"$results"
for seed in $seeds; do
  data="$work/seq$seed"
  [[ -f "$data/coefficients.txt" ]] || "$tools/synth" --out "$data" --frames "$frames" --cameras 3 --sequence --seed "$seed" >/dev/null
  head -1 "$data/coefficients.txt" | awk '{ $1 += 6; $2 -= 5; $3 += 10; $4 += 0.05; $9 += 0.1; $16 += 0.15; $28 -= 0.1; print }' \
    >"$data/init.txt"
  for mode in $modes; do
    case $mode in
      oracle) flags=(--oracle-shape --dataset-masks) ;;
      default-shape) flags=(--no-shape-estimate --dataset-masks) ;;
      estimated) flags=(--dataset-masks) ;;
      none) flags=() ;;
      *) echo "fit-heldout.sh: unknown mode $mode (oracle, default-shape, estimated, none)" >&2; exit 2 ;;
    esac
    out="$work/fit-$seed-$mode-cameras${cameras//,/}-seed$fit_seed"
    start=$SECONDS
    "$tools/fit-dataset" --data "$data" --init "$data/init.txt" --out "$out" --cameras "$cameras" --seed "$fit_seed" \
      "${flags[@]}" --report "$out.run.json" >/dev/null
    "$tools/evaluate" fit --truth "$data" --pred "$out" --report "$out.evaluation.json" >/dev/null
    line=$(jq -r --arg seed "$seed" --arg mode "$mode" --argjson s $((SECONDS - start)) --slurpfile run "$out.run.json" \
      --slurpfile fit "$out/fit_report.json" --slurpfile truth "$data/manifest.json" \
      '"seq\($seed) \($mode): \(.mean_error_mm | . * 100 | round / 100) mm, over 10 mm \(.share_over_10mm * 100 | round) %, palm \(.part_errors_mm.palm | . * 10 | round / 10) mm, \($run[0].seconds_per_frame | . * 100 | round / 100) s a frame (\($s) s), scale \($fit[0].shapes[0].scale | . * 1000 | round / 1000) (truth \($truth[0].users[0].scale | . * 1000 | round / 1000))"' \
      "$out.evaluation.json")
    echo "$line" | tee -a "$results"
  done
done
for mode in $modes; do
  awk -v mode="$mode" '$2 == mode":" { sum += $3; n++ } END { if (n) printf "%s: mean %.2f mm over %d sequences\n", mode, sum / n, n }' "$results"
done
