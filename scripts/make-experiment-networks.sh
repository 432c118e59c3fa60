#!/usr/bin/env bash
# Trains the ConvNets of docs/results.md, "ConvNet" again, in order, with the recorded commands and
# seeds, so that the best network can be rebuilt by name:
#   convnet-base     from random weights, 28,000 frames, 46 epochs (also the shipped network's base)
#   pool-finetune    fine-tuned with NYU's whole-test-set pose pool, 46,000 frames, 10 epochs
#   pool-restart-1..3  warm restarts on the same 53,000 frames, 9 epochs each
#   pool-restart-4   one more with synth's own poses and more pool digits, 70,000 frames
#   pool-restart-5   one more with the pool in any orientation and more of its digits, 83,000 frames:
#                    the pool network, the best measured in the tracker
#   pool-restart-6   pool-restart-5's frames and 12,500 new pool frames (95,500): level with it
#   pool-restart-7   pool-restart-6's frames and 12,000 frames of smooth sequences through the pool
#                    (107,500): the best heat maps, behind pool-restart-5 in the tracker
#   scripts/make-experiment-networks.sh OUT_DIR [NETWORK]   (no NETWORK: the chain up to pool-restart-5)
# NETWORK stops the chain after it. Environment: as scripts/make-experiment-data.sh, which makes each
# network's datasets into OUT_DIR before it trains; pool-finetune and after need NYU_FULL_TEST_LABELS.
# Each network is OUT_DIR/<NETWORK>.bin, marked finished by <NETWORK>.done; an unfinished one resumes
# from its checkpoint, so the script can be stopped and run again at any point. On the 2 idle cores:
# about 50 min for the data, then convnet-base 106 min, pool-finetune 36, pool-restart-1..3 42 each,
# pool-restart-4 51, pool-restart-5 39 (its sets 8), pool-restart-6 82 (its sets 10), pool-restart-7
# 78 (its sets 12).
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 OUT_DIR [NETWORK]  (networks: convnet-base pool-finetune pool-restart-1..7)" >&2
  exit 2
fi
out=$(realpath -m "$1")
shift
here=$(dirname "$(realpath "$0")")
tools=$(realpath "${HANDPOSE_TOOLS:-build/tools}")
mkdir -p "$out"
# One run at a time on a folder: a second would make the same sets and train the same network beside
# the first. The lock is held until the last child exits.
exec 9> "$out/.make-experiment-networks.lock"
flock -n 9 || { echo "make-experiment-networks: another run is working in $out" >&2; exit 1; }

# Absolute, since the loop below works in OUT_DIR.
export HANDPOSE_TOOLS=$tools
HANDPOSE_SHARED_DATA_DIR=$(realpath -m "${HANDPOSE_SHARED_DATA_DIR:-../shared/data}")
export HANDPOSE_SHARED_DATA_DIR
if [ -n "${NYU_FULL_TEST_LABELS:-}" ]; then
  NYU_FULL_TEST_LABELS=$(realpath -m "$NYU_FULL_TEST_LABELS")
  export NYU_FULL_TEST_LABELS
fi
chain=(convnet-base pool-finetune pool-restart-1 pool-restart-2 pool-restart-3 pool-restart-4 pool-restart-5
       pool-restart-6 pool-restart-7)
last=${1:-pool-restart-5}
case " ${chain[*]} " in
  *" $last "*) ;;
  *) echo "make-experiment-networks: no network named '$last' (known: ${chain[*]})" >&2; exit 2 ;;
esac

# The datasets, in the order the recorded commands list them (the order fixes the shuffles).
base_data=(forest-nyu-poses forest-synth-poses nyu-any-orientation-1 nyu-any-orientation-2 nyu-any-orientation-3
           nyu-any-orientation-4 nyu-digit-mix-1 synth-any-orientation-1 nyu-digit-mix-2 synth-poses-1)
finetune_data=("${base_data[@]}" pool-any-orientation-1 pool-any-orientation-2 pool-any-orientation-3
               pool-digit-mix-1 pool-digit-mix-2 pool-poses-1)
restart_data=("${finetune_data[@]}" pool-digit-mix-3 pool-digit-mix-4)
restart4_data=("${restart_data[@]}" synth-poses-2 synth-poses-3 synth-any-orientation-2 pool-digit-mix-5 pool-digit-mix-6)
restart5_data=("${restart4_data[@]}" pool-any-orientation-4 pool-any-orientation-5 pool-digit-mix-7 pool-digit-mix-8)
restart6_data=("${restart5_data[@]}" pool-any-orientation-6 pool-any-orientation-7 pool-any-orientation-8 pool-digit-mix-9)
restart7_data=("${restart6_data[@]}" pool-sequence-1 pool-sequence-2 pool-sequence-3 pool-sequence-4)
adam="--arch paper --optimizer adam --weight-decay 0"
restart="$adam --learning-rate 0.0001 --epochs 9 --lr-step-epochs 5 --lr-step-factor 0.2"
declare -A data=([convnet-base]="${base_data[*]}" [pool-finetune]="${finetune_data[*]}"
                 [pool-restart-1]="${restart_data[*]}" [pool-restart-2]="${restart_data[*]}"
                 [pool-restart-3]="${restart_data[*]}" [pool-restart-4]="${restart4_data[*]}"
                 [pool-restart-5]="${restart5_data[*]}" [pool-restart-6]="${restart6_data[*]}"
                 [pool-restart-7]="${restart7_data[*]}")
declare -A recipe=(
  [convnet-base]="$adam --learning-rate 0.0001 --lr-patience 3 --lr-factor 0.5 --min-learning-rate 0.000001
                  --patience 12 --seed 7 --epochs 46 --lr-step-epochs 36 --lr-step-factor 0.2"
  [pool-finetune]="$adam --init convnet-base.bin --learning-rate 0.00005 --seed 9 --epochs 10 --lr-step-epochs 6
                   --lr-step-factor 0.2"
  [pool-restart-1]="$restart --init pool-finetune.bin --seed 11"
  [pool-restart-2]="$restart --init pool-restart-1.bin --seed 12"
  [pool-restart-3]="$restart --init pool-restart-2.bin --seed 13"
  [pool-restart-4]="$restart --init pool-restart-3.bin --seed 14"
  [pool-restart-5]="$restart --init pool-restart-4.bin --seed 15"
  [pool-restart-6]="$restart --init pool-restart-5.bin --seed 16"
  [pool-restart-7]="$restart --init pool-restart-6.bin --seed 17"
)

for net in "${chain[@]}"; do
  if [ ! -f "$out/$net.done" ]; then
    # shellcheck disable=SC2086  # the list of sets is a list of words
    "$here/make-experiment-data.sh" "$out" convnet-validation ${data[$net]}
    cd "$out"  # the recorded commands name the sets relative to it
    args=()
    for set in ${data[$net]}; do args+=(--data "$set"); done
    echo "make-experiment-networks: training $net ($(date +%H:%M:%S))"
    # shellcheck disable=SC2086  # the recipe is a list of words
    if ! "$tools/train-convnet" "${args[@]}" --val convnet-validation --out "$net.bin" ${recipe[$net]} --save-every-epoch \
        --curve "$net.csv" >> "$net.log" 2>&1; then
      echo "make-experiment-networks: $net failed: $(tail -n 1 "$net.log") (log: $PWD/$net.log)" >&2
      exit 1
    fi
    touch "$net.done"
    echo "make-experiment-networks: $net done ($(date +%H:%M:%S)): $(tail -n 1 "$net.log")"
  fi
  [ "$net" = "$last" ] && break
done
