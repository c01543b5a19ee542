#!/usr/bin/env bash
# Load-independent profile of the tube-scene step: valgrind/callgrind instruction counts of
# System::step (1 thread) or of every parallel region per thread (2 threads, load balance).
#   bash bench/granular/callgrind_step.sh BIN N STEPS OUT [threads]
# BIN: a bench_dem_scene binary; data/meshes from SCRATCH (default build-dem/bench-granular,
# prepared by run_bench.sh). Prints the totals and the top functions (1 thread) or the
# per-thread totals (2 threads). Instruction counts ignore memory stalls: pair them with timings.
set -euo pipefail
BIN=$1 N=$2 STEPS=$3 OUT=$4 T=${5:-1}
S=${SCRATCH:-$(cd "$(dirname "$0")/../.." && pwd)/build-dem/bench-granular}
args=(--data "$S/data/settled_N$N.data" --meshes "$S/meshes" --steps "$STEPS" --warmup 1 --threads "$T")
if [ "$T" = 1 ]; then
  OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$OUT" \
    --toggle-collect='fj::granular::System::step()' "$BIN" "${args[@]}" 2>&1 | grep -E "Collected"
  callgrind_annotate "$OUT" 2>/dev/null | grep -E "^ *[0-9,]+ " | head -12 | cut -c1-160
else
  rm -f "$OUT"-*
  OMP_NUM_THREADS=$T valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$OUT" \
    --collect-atstart=no --toggle-collect='*omp_fn*' "$BIN" "${args[@]}" > /dev/null 2>&1
  for f in "$OUT"-*; do echo "$(basename "$f"): $(grep -m1 '^summary:' "$f")"; done
fi
