#!/usr/bin/env bash
# The shape-estimate figure of docs/results.md, "Model fitting": synthetic 3-camera sequences of one
# user each (synth's spread of shapes: scale 0.85-1.15, finger lengths 1 +- 0.08), each user's shape
# estimated by fit-dataset from the sequence's first frames (its default; the true masks, so that the
# figure is the estimate's, not the forest's), against the user's true shape in synth's manifest.
# It stops after the frames the estimate fits (--frames CANDIDATES), prints a line a sequence and the
# summary: the scale's and the finger lengths' errors and the share within 2 % and 4 %.
#   scripts/shape-accuracy.sh [WORK_DIR]     (env SEEDS, CAMERAS, FIT_SEED, CANDIDATES, TOOLS)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/handpose-shape-accuracy}
seeds=${SEEDS:-119 130 141 152 163 174 185 196 207 218}
cameras=${CAMERAS:-1,2,3}
fit_seed=${FIT_SEED:-1}
candidates=${CANDIDATES:-8}
tools=${TOOLS:-build/tools}
if [[ -z ${TOOLS:-} ]]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j"$(nproc)" --target synth fit-dataset >/dev/null
fi
mkdir -p "$work"
results="$work/shapes-cameras${cameras//,/}.tsv"
printf 'seed\ttrue_scale\tscale\tscale_error\tmean_finger_error\tmax_finger_error\tthickness_mm\tseconds\n' >"$results"
for seed in $seeds; do
  data="$work/seq$seed"
  [[ -f "$data/coefficients.txt" ]] || "$tools/synth" --out "$data" --frames 40 --cameras 3 --sequence --seed "$seed" >/dev/null 2>&1
  head -1 "$data/coefficients.txt" | awk '{ $1 += 6; $2 -= 5; $3 += 10; $4 += 0.05; $9 += 0.1; $16 += 0.15; $28 -= 0.1; print }' \
    >"$data/init.txt"
  out="$work/fit-$seed-cameras${cameras//,/}-seed$fit_seed"
  start=$SECONDS
  "$tools/fit-dataset" --data "$data" --init "$data/init.txt" --out "$out" --cameras "$cameras" --seed "$fit_seed" \
    --dataset-masks --frames "$candidates" --calibration-candidates "$candidates" >/dev/null 2>&1
  jq -r --arg seed "$seed" --argjson s $((SECONDS - start)) --slurpfile truth "$data/manifest.json" '
    $truth[0].users[0] as $t
    | [range(0; 5) as $i | (.finger_lengths[$i] - $t.finger_lengths[$i]) | fabs] as $f
    | [$seed, $t.scale, .scale, ((.scale - $t.scale) / $t.scale), ($f | add / length), ($f | max), .thickness_offset_mm, $s]
    | @tsv' "$out/fit/shape_0000001.json" | tee -a "$results"
done
awk -F'\t' 'NR > 1 { n++; e = $4 < 0 ? -$4 : $4; se += e; if (e > me) me = e; if (e <= 0.02) s2++; fe += $5; if ($6 <= 0.04) f4++ }
  END { if (n) printf "%d users: scale error mean %.1f %%, worst %.1f %%, within 2 %%: %d; finger lengths mean error %.3f, all five within 0.04: %d\n",
        n, 100 * se / n, 100 * me, s2, fe / n, f4 }' "$results"
