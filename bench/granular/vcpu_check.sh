#!/usr/bin/env bash
# What two cores of this machine give together, against which the 2-thread scaling of
# run_bench.sh is to be read. For each round and N it runs the 1-thread tube scene alone, then two
# independent 1-thread runs at once (pinned to CPU 0 and CPU 1), then one 2-thread run. The sum of
# the two concurrent rates over the alone rate is the most two cores deliver to independent work;
# twice the slower concurrent rate over the alone rate is what a static 2-way split can reach.
#   bash bench/granular/vcpu_check.sh BENCH_DEM_SCENE SCRATCH_DIR
# env: NLIST ("10000 20000"), REPS (3), NSTEPS (1000), WARMUP (100), ARGS (more driver options,
#      e.g. "--no-energy")
# SCRATCH_DIR holds data/settled_N*.data and meshes/ (run_bench.sh prepares BUILD/bench-granular).
set -euo pipefail
B=$1 S=$2
NLIST=${NLIST:-10000 20000} REPS=${REPS:-3} NSTEPS=${NSTEPS:-1000} WARMUP=${WARMUP:-100}
run() {  # run THREADS [taskset cpu]
  local cmd=("$B" --data "$S/data/settled_N$N.data" --meshes "$S/meshes" --steps "$NSTEPS"
             --warmup "$WARMUP" --threads "$1" ${ARGS:-})
  if [ $# -gt 1 ]; then cmd=(taskset -c "$2" "${cmd[@]}"); fi
  OMP_NUM_THREADS=$1 "${cmd[@]}" | sed -n 's/.*psteps_per_s=\([^ ]*\).*/\1/p'
}
for r in $(seq "$REPS"); do
  for N in $NLIST; do
    alone=$(run 1)
    tmp=$(mktemp)
    run 1 0 > "$tmp" &
    c1=$(run 1 1)
    wait
    c0=$(cat "$tmp")
    rm -f "$tmp"
    two=$(run 2)
    awk -v N="$N" -v r="$r" -v a="$alone" -v c0="$c0" -v c1="$c1" -v t="$two" 'BEGIN {
      lo = c0 < c1 ? c0 : c1
      printf "round %d N=%s: alone %.3e | concurrent cpu0 %.3e cpu1 %.3e: sum/alone %.2f, " \
             "2 x slower/alone %.2f | 2 threads %.3e: %.2f\n", r, N, a, c0, c1, (c0 + c1) / a,
             2 * lo / a, t, t / a }'
  done
done
