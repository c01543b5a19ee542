// focusjet: the comparison study (run.kind = "comparison"; issue "Comparison study").
//
// One case describes the scene once: the tube, the fill heights L_G, the drop heights H and the
// grain sizes, with a base case per solver: a liquid jet case (liquid.jet), a pressure-impulse
// case for the velocity field right after the stop (liquid.pressure_impulse) and a granular jet
// case (granular.jet). coupling/mapping.hpp gives every solver the same U0 and geometry (the DEM
// the scaled tube with the same L_G / D_T), the runs go through the resumable, MPI-distributed
// batch of apps/batch.hpp, and analysis/ puts the results side by side:
//   OUTDIR/comparison.csv        one row per run (medium, L_G, H, d, repeat, V_jet/U0, ...)
//   OUTDIR/comparison_stats.csv  mean and sample standard deviation over the DEM repeats
//   OUTDIR/field_comparison_LG<mm>.csv  pressure impulse against coarse-grained DEM (Fig. 5)
//   summary.json                 field_correlation, field_relative_l2 (first L_G), counts
// Paper: Kobayashi, Pradipto & Tagawa, "Granular focused jet" (Figs. 3 and 5).
#pragma once

#include "apps/batch.hpp"
#include "common/registry.hpp"

namespace fj {

/// Declares the comparison.* keys and the "comparison" run kind.
void register_comparison(Registry& r);

}  // namespace fj

namespace fj {

/// Expected run time of a comparison case [s], lower and upper bound: DEM runs from their grain
/// count, time step (granular_jet.dt_rayleigh_fraction x the Rayleigh time) and stage times
/// (minimum times for the lower bound, time limits for the upper) at `particle_steps_per_s`
/// per thread; liquid runs at `liquid_run_s` each. Printed by `focusjet figures --full` before
/// it starts.
/// Liquid jet runs of the comparison's liquid case at its middle fill height and first drop
/// height for each contact angle (the liquid's V_jet/U0 against theta), into outdir/theta*.
std::vector<BatchJob> contact_angle_jobs(const Case& c, const fs::path& outdir,
                                         const std::vector<double>& angles_deg);

std::pair<double, double> estimate_comparison_seconds(const Case& c, double particle_steps_per_s,
                                                      double liquid_run_s, int threads);

}  // namespace fj
