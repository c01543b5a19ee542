// focusjet granular: the vectorised pair-kernel lane loops (see pair_batch.hpp).
//
// Compiled with -ffp-contract=off (no FMA: every lane performs the scalar kernel's IEEE
// operations), -fno-math-errno (sqrt without an errno call) and -fno-trapping-math (GCC may then
// evaluate both sides of a lane's branch, which it must for a vector loop): none of them changes
// the value of any operation (not -ffast-math: no reassociation, no reciprocal approximations,
// IEEE NaN, infinity and signed-zero rules kept). Bitwise equality with the scalar kernel is
// tested (tests/granular/engine_test.cpp, GranularBatched).
#include "granular/pair_batch.hpp"

namespace fj::granular {

#define FJ_DEM_BATCH_CLONE(NAME, R, C, E)                                                         \
  __attribute__((target_clones("avx512f", "avx2", "default"))) void NAME(Batch& b, double dt_s) { \
    batch_lanes_impl<R, C, E>(b, dt_s);                                                           \
  }
FJ_DEM_BATCH_CLONE(batch_lanes_nn, false, false, true)
FJ_DEM_BATCH_CLONE(batch_lanes_ns, false, true, true)
FJ_DEM_BATCH_CLONE(batch_lanes_rn, true, false, true)
FJ_DEM_BATCH_CLONE(batch_lanes_rs, true, true, true)
FJ_DEM_BATCH_CLONE(batch_lanes_nn_untracked, false, false, false)
FJ_DEM_BATCH_CLONE(batch_lanes_ns_untracked, false, true, false)
FJ_DEM_BATCH_CLONE(batch_lanes_rn_untracked, true, false, false)
FJ_DEM_BATCH_CLONE(batch_lanes_rs_untracked, true, true, false)
#undef FJ_DEM_BATCH_CLONE

}  // namespace fj::granular
