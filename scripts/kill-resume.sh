#!/usr/bin/env bash
# Kills each long-running tool (synth, train-forest, fit-dataset, train-convnet) with SIGKILL at
# random moments and checks that it resumes (issue 47, item 3: long jobs killed at random):
#   scripts/kill-resume.sh [KILLS] [SEED]      KILLS a job (default 20), SEED of the kill moments (1)
# For each job on small inputs (a tiny synth sequence made first): one uninterrupted reference run,
# then KILLS times a run from an empty output folder, killed at a moment drawn uniformly in [0, the
# reference's duration) from SEED, checked, and run again with the same arguments to the end. After
# each kill every file with a final name (not a `.NAME.tmp.*` temporary of WriteFileAtomically) must
# be whole: PNGs decode, JSON parses, .mat and model files are complete with their checksums, the
# forest and the ConvNet load in `evaluate`. After each rerun the outputs must be byte-identical to
# the reference's, but for the fields that are timings or counts of one run (normalised below, each
# said why). Prints a line a job: kills, kills that landed before the job ended (mid-run), whether
# every rerun gave the reference's outputs, damaged files seen after the kills, temporaries left
# after the reruns (an error: a rerun removes what its killed predecessor left), the reference's
# seconds and the job's in all; exits 1 on any failure. Small jobs take 3-10 s each; the whole check
# about 14 minutes with 20 kills on 2 cores.
# Environment: HANDPOSE_TOOLS (default build/tools); HANDPOSE_KILL_RESUME_DIR, a scratch folder kept
# afterwards for a look (default: a mktemp folder, removed at the end); HANDPOSE_KILL_RESUME_JOBS, the
# jobs to run (default "synth train-forest fit-dataset train-convnet").
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/.."
kills=${1:-20}
seed=${2:-1}
tools=$(realpath "${HANDPOSE_TOOLS:-build/tools}")
jobs=${HANDPOSE_KILL_RESUME_JOBS:-synth train-forest fit-dataset train-convnet}
if [ -n "${HANDPOSE_KILL_RESUME_DIR:-}" ]; then
  work=$HANDPOSE_KILL_RESUME_DIR
  mkdir -p "$work"
  work=$(realpath "$work")
else
  work=$(mktemp -d -t handpose-kill-resume.XXXXXX)
  trap 'rm -rf "$work"' EXIT
fi
for tool in synth train-forest fit-dataset train-convnet evaluate; do
  [ -x "$tools/$tool" ] || { echo "kill-resume: $tools/$tool is missing (build the tools first)" >&2; exit 1; }
done

# The files' checks and comparisons (python3's standard library only).
checks=$(cat <<'PY'
import json, os, struct, sys, zlib

def temporary(name):
    # WriteFileAtomically's temporaries (.NAME.tmp.HOST.PID.ID) and train-forest's training cache.
    return (name.startswith(".") and ".tmp." in name) or name.startswith("handpose-forest-cache-")

def final_files(root):
    found = []
    for folder, _, names in os.walk(root):
        for name in names:
            if not temporary(name):
                found.append(os.path.relpath(os.path.join(folder, name), root))
    return sorted(found)

def temporaries(root):
    return sorted(os.path.relpath(os.path.join(f, n), root) for f, _, ns in os.walk(root) for n in ns if temporary(n))

def check_png(data):
    if data[:8] != b"\x89PNG\r\n\x1a\n": raise ValueError("no PNG signature")
    pos, idat, header = 8, [], None
    while True:
        if pos + 8 > len(data): raise ValueError("truncated before IEND")
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        crc = data[pos + 8 + length:pos + 12 + length]
        if len(body) < length or len(crc) < 4: raise ValueError("truncated chunk " + kind.decode("latin1"))
        if zlib.crc32(kind + body) != struct.unpack(">I", crc)[0]: raise ValueError("bad CRC")
        pos += 12 + length
        if kind == b"IHDR": header = struct.unpack(">IIBBBBB", body)
        if kind == b"IDAT": idat.append(body)
        if kind == b"IEND": break
    if pos != len(data): raise ValueError("bytes after IEND")
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[colour]
    raw = zlib.decompress(b"".join(idat))
    if interlace == 0 and len(raw) != height * (1 + (width * channels * depth + 7) // 8):
        raise ValueError("image data of the wrong size")

def check_mat(data):
    # MATLAB level 5: a 128-byte header, then elements (tag: type, size), compressed ones whole.
    if len(data) < 128 or data[126:128] != b"IM": raise ValueError("no little-endian MAT header")
    pos = 128
    while pos < len(data):
        if pos + 8 > len(data): raise ValueError("truncated element tag")
        kind, size = struct.unpack("<II", data[pos:pos + 8])
        if kind >> 16: raise ValueError("small element at the top level")
        if pos + 8 + size > len(data): raise ValueError("truncated element")
        if kind == 15:
            decompressor = zlib.decompressobj()
            decompressor.decompress(data[pos + 8:pos + 8 + size])
            if not decompressor.eof: raise ValueError("truncated compressed element")
            pos += 8 + size
        else:
            pos += 8 + (size + 7) // 8 * 8
    if pos != len(data): raise ValueError("element past the end")

def check_versioned(data):
    # handpose <kind> <version>\n<JSON>\n<uint64 size><payload><uint32 CRC-32>
    first = data.index(b"\n")
    if not data.startswith(b"handpose "): raise ValueError("no handpose header")
    second = data.index(b"\n", first + 1)
    json.loads(data[first + 1:second])
    (size,) = struct.unpack("<Q", data[second + 1:second + 9])
    payload = data[second + 9:second + 9 + size]
    if len(payload) != size or len(data) != second + 13 + size: raise ValueError("payload of the wrong size")
    if zlib.crc32(payload) != struct.unpack("<I", data[-4:])[0]: raise ValueError("bad checksum")

def check_table(text, separator, columns, header):
    # Numbers, `columns` a line (0: as many as the first line), after a header line if there is one.
    if not text.endswith("\n"): raise ValueError("no final newline")
    rows = [line.split(separator) for line in text.splitlines() if line and line[0] != "#"]
    if not rows: raise ValueError("no lines")
    for row in rows[1 if header else 0:]:
        if len(row) != (columns or len(rows[0])): raise ValueError("a line of %d fields" % len(row))
        for field in row: float(field)

def check_file(path):
    data = open(path, "rb").read()
    ext = os.path.splitext(path)[1]
    if ext == ".png": check_png(data)
    elif ext == ".json": json.loads(data)
    elif ext == ".mat": check_mat(data)
    elif ext in (".bin", ".ckpt"): check_versioned(data)
    elif ext == ".csv": check_table(data.decode(), ",", 0, True)
    elif ext == ".txt": check_table(data.decode(), None, 42, False)  # coefficient files
    else: raise ValueError("no check for this kind of file")

def check(root):
    damaged = 0
    for name in final_files(root):
        try:
            check_file(os.path.join(root, name))
        except Exception as e:
            damaged += 1
            print("damaged: %s: %s" % (os.path.join(root, name), e), file=sys.stderr)
    print(damaged)

def normalised(job, name, data):
    # The fields that legitimately differ between an uninterrupted and a resumed run.
    if not name.endswith(".json"): return data
    value = json.loads(data)
    if job == "synth" and name == "report.json":
        value.pop("frames_written")  # frames written by this run
    if job == "fit-dataset" and name.startswith("fit/fit/frame_"):
        value.pop("seconds")  # the frame's fitting time
    if job == "fit-dataset" and name == "fit/fit_report.json":
        for frame in value["per_frame"]: frame.pop("seconds")
    if job == "fit-dataset" and name == "report.json":
        # The run report is of this run only (frames fitted, their time, objective and restarts).
        value = {key: value[key] for key in ("frames", "frames_done", "complete")}
    if job == "train-convnet" and name == "report.json":
        value.pop("seconds")  # this run's time
        value.pop("resumed")  # whether this run found a checkpoint
        for evaluation in value["validation"]: evaluation.pop("mean_milliseconds")
    return json.dumps(value, sort_keys=True).encode()

def compare(job, reference, run):
    names, other = final_files(reference), final_files(run)
    differ = [n for n in sorted(set(names) ^ set(other))]
    for name in sorted(set(names) & set(other)):
        a = open(os.path.join(reference, name), "rb").read()
        b = open(os.path.join(run, name), "rb").read()
        try:
            same = normalised(job, name, a) == normalised(job, name, b)
        except (ValueError, KeyError, TypeError):
            same = False
        if not same: differ.append(name)
    for name in differ: print("differs from the uninterrupted run: %s" % os.path.join(run, name), file=sys.stderr)
    print(len(differ))

def moments(seed, job, count):
    import random
    rng = random.Random("%s %s" % (seed, job))
    print(" ".join("%.4f" % rng.random() for _ in range(count)))

mode = sys.argv[1]
if mode == "check": check(sys.argv[2])
elif mode == "compare": compare(sys.argv[2], sys.argv[3], sys.argv[4])
elif mode == "temporaries": print(len(temporaries(sys.argv[2])))
elif mode == "moments": moments(sys.argv[2], sys.argv[3], int(sys.argv[4]))
PY
)
py() { python3 -c "$checks" "$@"; }

# The inputs: a tiny 2-camera sequence of 2 users (the training and fitting data) and 4 held-out frames.
inputs=$work/inputs
if [ ! -f "$inputs/data/manifest.json" ] || [ ! -f "$inputs/val/manifest.json" ]; then
  rm -rf "$inputs"
  "$tools/synth" --out "$inputs/data" --frames 8 --cameras 2 --users 2 --sequence --seed 1 > /dev/null 2>&1
  "$tools/synth" --out "$inputs/val" --frames 4 --seed 2 > /dev/null 2>&1
fi
# A ConvNet between the tests' 'small' and the paper's: 48/24/12 px banks, 9 x 9 heat maps, 1.3 M weights.
cat > "$inputs/arch.json" <<'EOF'
{"banks": [{"input": 48, "stages": [{"filter": 5, "maps": 8, "pool": 2}, {"filter": 5, "maps": 16, "pool": 2}]},
           {"input": 24, "stages": [{"filter": 5, "maps": 8, "pool": 2}, {"filter": 2, "maps": 16, "pool": 1}]},
           {"input": 12, "stages": [{"filter": 3, "maps": 8, "pool": 1}, {"filter": 2, "maps": 16, "pool": 1}]}],
 "fc": [256, 1134], "heatmap_size": 9, "heatmaps": 14}
EOF

# The command of a job writing everything into folder $1, in the array `command`.
job_command() {
  local o=$1
  case $job in
    synth) command=("$tools/synth" --out "$o/data" --frames 24 --cameras 2 --users 3 --color --seed 5
                    --report "$o/report.json" --preview "$o/preview.png") ;;
    train-forest) command=("$tools/train-forest" --data "$inputs/data" --validation "$inputs/val" --out "$o/forest.bin"
                           --trees 6 --height 20 --candidates 8000 --pixels-per-image 6000 --memory-budget-mb 1
                           --report "$o/report.json" --curve "$o/curve.csv" --curve-plot "$o/curve.png") ;;
    fit-dataset) command=("$tools/fit-dataset" --data "$inputs/data" --cameras 1,2 --init "$inputs/data/coefficients.txt"
                          --dataset-masks --generations 30 --global-generations 10 --simplex-evaluations 400 --follow-hand
                          --out "$o/fit" --report "$o/report.json") ;;
    train-convnet) command=("$tools/train-convnet" --data "$inputs/data" --val "$inputs/val" --arch "$inputs/arch.json"
                            --epochs 30 --batch 4 --dropout 0.2 --lr-patience 2 --save-every-epoch --out "$o/convnet.bin"
                            --report "$o/report.json" --curve "$o/curve.csv" --curve-plot "$o/curve.png") ;;
  esac
}

# Every file of folder $1 whole: the structural checks, and the models loaded by the tools.
damaged_files() {
  local o=$1 count
  count=$(py check "$o")
  if [ -f "$o/forest.bin" ] && ! "$tools/evaluate" segmentation --forest "$o/forest.bin" --data "$inputs/val" > /dev/null 2>&1; then
    echo "damaged: $o/forest.bin does not load in evaluate segmentation" >&2
    count=$((count + 1))
  fi
  if [ -f "$o/convnet.bin" ] && ! "$tools/evaluate" heatmaps --convnet "$o/convnet.bin" --data "$inputs/val" > /dev/null 2>&1; then
    echo "damaged: $o/convnet.bin does not load in evaluate heatmaps" >&2
    count=$((count + 1))
  fi
  echo "$count"
}

now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }'; }
failed=0
printf '%-14s %5s %8s %9s %8s %12s %9s %8s\n' job kills mid-run identical damaged temporaries ref_s total_s
for job in $jobs; do
  # Every run writes into the same folder, $dir/out (outputs may name their paths); the reference's
  # outputs are then moved to $dir/reference.
  dir=$work/$job
  run=$dir/out
  rm -rf "$dir"
  mkdir -p "$run"
  job_command "$run"
  began=$(now)
  if ! "${command[@]}" > "$dir/reference.log" 2>&1; then
    echo "kill-resume: the reference run of $job failed ($dir/reference.log):" >&2
    tail -3 "$dir/reference.log" >&2
    exit 1
  fi
  duration=$(since "$began")
  mv "$run" "$dir/reference"
  mid_run=0 identical=yes damaged=0 left=0
  for fraction in $(py moments "$seed" "$job" "$kills"); do
    rm -rf "$run"
    mkdir -p "$run"
    "${command[@]}" > "$dir/killed.log" 2>&1 &
    pid=$!
    sleep "$(awk -v f="$fraction" -v d="$duration" 'BEGIN { printf "%.3f", f * d }')"
    kill -KILL "$pid" 2> /dev/null || true
    status=0
    wait "$pid" 2> /dev/null || status=$?
    if [ "$status" -eq 137 ]; then
      mid_run=$((mid_run + 1))
    elif [ "$status" -ne 0 ]; then
      echo "kill-resume: $job failed on its own before the kill ($dir/killed.log):" >&2
      tail -3 "$dir/killed.log" >&2
      identical=no
    fi
    damaged=$((damaged + $(damaged_files "$run")))
    if ! "${command[@]}" > "$dir/resumed.log" 2>&1; then
      echo "kill-resume: $job did not resume after a kill at ${fraction} of its run ($dir/resumed.log):" >&2
      tail -3 "$dir/resumed.log" >&2
      identical=no
      continue
    fi
    left=$((left + $(py temporaries "$run")))
    [ "$(py compare "$job" "$dir/reference" "$run")" -eq 0 ] || identical=no
  done
  total=$(since "$began")
  printf '%-14s %5d %8d %9s %8d %12d %9.1f %8.0f\n' "$job" "$kills" "$mid_run" "$identical" "$damaged" "$left" \
    "$duration" "$total"
  if [ "$identical" != yes ] || [ "$damaged" -ne 0 ] || [ "$left" -ne 0 ]; then failed=1; fi
done
exit $failed
