// focusjet: parameter sweeps over any case (`focusjet sweep SWEEPCASE`).
//
// A sweep case names a base case and axes of values for any numeric case key; each grid point
// is run `repeats` times (repeat r sets the repeat key, by default granular.seed, to seed0 + r,
// like the paper's five DEM repeats on different random packings). Every run is a child
// `focusjet run` with its own run directory under OUTDIR/points/, so a crashed point never takes
// the sweep down. Resumable: a point whose summary.json exists with status ok is not run again
// (summary.json is written atomically, so its presence means the run finished). The sweep writes
// OUTDIR/sweep.csv (one row per run) and OUTDIR/sweep_stats.csv (mean and sample standard
// deviation over repeats of every numeric summary key, per grid point).
#pragma once

#include "common/registry.hpp"

namespace fj {

/// Declares the sweep.* keys and the "sweep" run kind.
void register_sweep(Registry& r);

}  // namespace fj
