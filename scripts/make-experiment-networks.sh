#!/usr/bin/env bash
# Trains the ConvNets of docs/results.md's experiments again, in order, with the commands and seeds
# recorded there, so that a session whose /tmp was wiped can rebuild the best network by name:
#   Jx (session 24: from random weights, 28,000 frames, 46 epochs)
#   -> P (session 26: fine-tuned with NYU's whole-test-set pose pool, 46,000 frames, 10 epochs)
#   -> Q -> R -> S (session 27: warm restarts, 53,000 frames, 9 epochs each)
#   -> T (session 28: one more with synth's own poses and more pool digits, 70,000 frames, 9 epochs)
#   -> V (session 31: one more with the pool in any orientation and more of its digits, 83,000 frames;
#   session 28's U, one more cycle on T's frames, did not pay and is not in the chain)
#   -> W (session 32: V's frames and 12,500 new pool frames, 95,500; level with V, behind it on the
#   tracking tuning sequences).
#   -> X (session 35: W's frames and 12,000 frames of smooth sequences through the pool's poses,
#   107,500; the best heat maps, behind V in the tracker through one bad cold start).
#   scripts/make-experiment-networks.sh OUT_DIR [NETWORK]   (no NETWORK: the chain up to V, the best
#   measured in the tracker; W and X by name)
# NETWORK stops the chain after it (X: all nine). Environment: as
# scripts/make-experiment-data.sh, which makes each network's datasets into OUT_DIR before it trains; P and after need
# NYU_FULL_TEST_LABELS. Each network is OUT_DIR/cn<NAME>.bin, marked finished by cn<NAME>.done; an
# unfinished one resumes from its checkpoint (train-convnet resumes when run again), so the script can
# be stopped and run again at any point. On the 2-core dev machine, idle: about 50 min for the data,
# then Jx 106 min, P 36, Q, R and S 42 each, T 51, V's sets 8 and V 39, W's sets 10 and W 82 with tracking runs beside it, X's sets 12 and X 78 (docs/results.md, "ConvNet").
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 OUT_DIR [NETWORK]  (networks: Jx P Q R S T V W X)" >&2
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
chain=(Jx P Q R S T V W X)
last=${1:-V}
case " ${chain[*]} " in
  *" $last "*) ;;
  *) echo "make-experiment-networks: no network named '$last' (known: ${chain[*]})" >&2; exit 2 ;;
esac

# The datasets, in the order the recorded commands list them (the order fixes the shuffles).
jx_data=(ftN ftD cNr1 cNr2 cNr3 cNr4 cNx1 cDr1 cNx2 cDa)
p_data=("${jx_data[@]}" pNr1 pNr2 pNr3 pNx1 pNx2 pNa)
q_data=("${p_data[@]}" pNx3 pNx4)
t_data=("${q_data[@]}" cDb cDc cDr2 pNx5 pNx6)
v_data=("${t_data[@]}" pNr4 pNr5 pNx7 pNx8)
w_data=("${v_data[@]}" pNr6 pNr7 pNr8 pNx9)
x_data=("${w_data[@]}" pNs1 pNs2 pNs3 pNs4)
adam="--arch paper --optimizer adam --weight-decay 0"
restart="$adam --learning-rate 0.0001 --epochs 9 --lr-step-epochs 5 --lr-step-factor 0.2"
declare -A data=([Jx]="${jx_data[*]}" [P]="${p_data[*]}" [Q]="${q_data[*]}" [R]="${q_data[*]}" [S]="${q_data[*]}"
                 [T]="${t_data[*]}" [V]="${v_data[*]}" [W]="${w_data[*]}" [X]="${x_data[*]}")
declare -A recipe=(
  [Jx]="$adam --learning-rate 0.0001 --lr-patience 3 --lr-factor 0.5 --min-learning-rate 0.000001 --patience 12
        --seed 7 --epochs 46 --lr-step-epochs 36 --lr-step-factor 0.2"
  [P]="$adam --init cnJx.bin --learning-rate 0.00005 --seed 9 --epochs 10 --lr-step-epochs 6 --lr-step-factor 0.2"
  [Q]="$restart --init cnP.bin --seed 11"
  [R]="$restart --init cnQ.bin --seed 12"
  [S]="$restart --init cnR.bin --seed 13"
  [T]="$restart --init cnS.bin --seed 14"
  [V]="$restart --init cnT.bin --seed 15"
  [W]="$restart --init cnV.bin --seed 16"
  [X]="$restart --init cnW.bin --seed 17"
)

for net in "${chain[@]}"; do
  if [ ! -f "$out/cn$net.done" ]; then
    # shellcheck disable=SC2086  # the list of sets is a list of words
    "$here/make-experiment-data.sh" "$out" cNv ${data[$net]}
    cd "$out"  # the recorded commands name the sets relative to it
    args=()
    for set in ${data[$net]}; do args+=(--data "$set"); done
    echo "make-experiment-networks: training $net ($(date +%H:%M:%S))"
    # shellcheck disable=SC2086  # the recipe is a list of words
    if ! "$tools/train-convnet" "${args[@]}" --val cNv --out "cn$net.bin" ${recipe[$net]} --save-every-epoch \
        --curve "cn$net.csv" >> "cn$net.log" 2>&1; then
      echo "make-experiment-networks: $net failed: $(tail -n 1 "cn$net.log") (log: $PWD/cn$net.log)" >&2
      exit 1
    fi
    touch "cn$net.done"
    echo "make-experiment-networks: $net done ($(date +%H:%M:%S)): $(tail -n 1 "cn$net.log")"
  fi
  [ "$net" = "$last" ] && break
done
