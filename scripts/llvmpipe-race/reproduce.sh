#!/bin/bash
# Reproduces, in seconds, the heap corruption that Mesa's threaded llvmpipe rasteriser causes about
# once in 80 sequence fits, and shows that handpose's default (no rasteriser threads) avoids it.
#   scripts/llvmpipe-race/reproduce.sh BUILD_DIR SEQUENCE_DIR INIT_FILE
# SEQUENCE_DIR: a 3-camera `synth --sequence` output; INIT_FILE: a coefficient file for frame 1.
# Each run fits 6 frames with the race window widened (widen_race.c) and glibc's per-thread caches
# and fast bins off, so a write into a freed small block is caught at the next allocation:
#   LP_NUM_THREADS=2 (Mesa's rasteriser threads): expected to die (SIGSEGV or "corrupted ...").
#   the default (LP_NUM_THREADS=0, two drawing threads of our own): expected to finish.
set -u
build=$1 data=$2 init=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gcc -O2 -shared -fPIC "$(dirname "$0")/widen_race.c" -o "$work/widen_race.so" -ldl
run() {
  local name=$1; shift
  env GLIBC_TUNABLES=glibc.malloc.tcache_count=0:glibc.malloc.mxfast=0 LD_PRELOAD="$work/widen_race.so" "$@" \
    "$build/tools/fit-dataset" --data "$data" --out "$work/$name" --init "$init" --cameras 1,2,3 --frames 6 --dataset-masks \
    > "$work/$name.log" 2>&1
  local status=$?
  echo "$name: exit status $status ($(grep -ho 'corrupted.*\|[0-9]* of [0-9]* frames fitted' "$work/$name.log" | tail -1))"
}
run threaded-rasteriser LP_NUM_THREADS=2
run default
