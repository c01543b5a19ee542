#!/usr/bin/env bash
# Instruction counts of the tube-scene step by phase (valgrind/callgrind, 1 thread; load-
# independent). Builds a profiling copy of the driver in PROF (default /tmp/fj-dem-prof) with
# -DFJ_DEM_PROFILE_PHASES (forces.cpp keeps its per-entry lambdas out of line, so each phase is a
# function; the call overhead adds a few instructions per entry) and prints per particle-step:
#   filter   distance checks of the neighbour-list entries (row_entries)
#   gather   copying touching pairs into the structure-of-arrays batch (the visit lambda)
#   lanes    the vectorised contact kernel (batch_lanes_*)
#   commit   history, forces and dissipation written back in list order (flush)
#   scalar   pairs redone by the scalar kernel (ending contacts, lost grains)
#   mesh     triangle-mesh wall queries (TriangleMeshWall::*)
#   region   the rest of the force region: gravity, block weights, queued reactions, wall loop
#            and wall contact kernel, second half kick
#   step     the first half kick, drift, leak check, largest displacement (System::step loop)
#   rebuild  neighbour-list rebuilds and near-wall list builds
#   bash bench/granular/callgrind_phases.sh N STEPS [PROF]
set -euo pipefail
N=$1 STEPS=$2 PROF=${3:-/tmp/fj-dem-prof}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
S=${SCRATCH:-$SRC/build-dem/bench-granular}
cmake -S "$SRC" -B "$PROF" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG -g -DFJ_DEM_PROFILE_PHASES" > /dev/null
cmake --build "$PROF" -j2 --target bench_dem_scene > /dev/null
OUT=$PROF/cg_phases_N$N
OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$OUT" \
  --toggle-collect='fj::granular::System::step()' "$PROF/bench/granular/bench_dem_scene" \
  --data "$S/data/settled_N$N.data" --meshes "$S/meshes" --steps "$STEPS" --warmup 1 --threads 1 \
  > /dev/null 2>&1
# exclusive (self) counts per function, summed into the phases
callgrind_annotate --inclusive=no --auto=no --threshold=100 "$OUT" 2>/dev/null | awk -v n="$N" -v steps="$STEPS" '
  /PROGRAM TOTALS/ { gsub(",", "", $1); total = $1; next }
  /^ *[0-9,]+ / {
    c = $1; gsub(",", "", c); line = $0
    if (line ~ /batch_lanes_/) ph = "lanes"
    else if (line ~ /TriangleMeshWall::/) ph = "mesh"
    else if (line ~ /rebuild|build_near_walls|permute|sort_by_cell|sync_active/) ph = "rebuild"
    else if (line ~ /System::step\(\) \[clone \._omp_fn/) ph = "step"
    else if (line ~ /lambda\(unsigned long, auto:1&&\)/) ph = "filter"
    else if (line ~ /Vec3 const&, double, double\)#[0-9]+\}::operator\(\)/) ph = "gather"
    else if (line ~ /\{lambda\(\)#[0-9]+\}::operator\(\)/) ph = "commit"
    else if (line ~ /\{lambda\(unsigned long, unsigned long\)#[0-9]+\}::operator\(\)/) ph = "scalar"
    else if (line ~ /compute_forces_t/) ph = "region"
    else ph = "other"
    sum[ph] += c
  }
  END {
    printf "N=%d: %.0f instructions per particle-step\n", n, total / (n * steps)
    split("filter gather lanes commit scalar mesh region step rebuild other", order, " ")
    for (k = 1; k <= 10; ++k) printf "  %-8s %7.1f  (%4.1f %%)\n", order[k], sum[order[k]] / (n * steps), 100 * sum[order[k]] / total
  }'
