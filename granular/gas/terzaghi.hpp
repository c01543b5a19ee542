// focusjet granular gas: Terzaghi's consolidation problem as a verification of the pore-pressure
// solver. A fixed bed of uniform porosity eps and height L, closed at the bottom, initially at
// p0, gets the pressure p0 + dp at its open top at t = 0. For dp << p0 the pore-pressure equation
// linearises to eps dp/dt = (k p0 / mu) d2p/dz2, the diffusion of Terzaghi (Theoretical Soil
// Mechanics, Wiley, 1943, ch. XIII) with consolidation coefficient c = k p0 / (mu eps):
//   p(z, t) = p0 + dp [1 - sum_m 4 (-1)^m / ((2m + 1) pi) cos(M z / L) exp(-M^2 T)],
//   M = (2m + 1) pi / 2, T = c t / L^2, z the height above the closed bottom.
#pragma once

#include <vector>

#include "granular/gas/pore_pressure.hpp"

namespace fj::granular::gas {

/// Terzaghi's excess (p - p0) / dp at height fraction zeta = z / L and time factor T.
double terzaghi_fraction(double zeta, double time_factor);

struct TerzaghiSetup {
  double bed_height_m = 0.05, radius_m = 7.1e-3, porosity = 0.45, permeability_m2 = 4e-12;
  double initial_pressure_Pa = 101325.0, pressure_step_Pa = 10.1325;
  double viscosity_Pa_s = 1.81e-5;
  int nr = 1, nz = 40;
  double dt_time_factor = 1e-3;  ///< the gas step as a time factor c dt / L^2
  std::vector<double> time_factors{0.05, 0.1, 0.2, 0.5, 1.0};
  int max_picard = 3;
  double picard_tol = 1e-9;
  double consolidation_coefficient() const {
    return permeability_m2 * initial_pressure_Pa / (viscosity_Pa_s * porosity);
  }
};

/// One output time: the ring-volume means of the pressure per layer, and their errors.
struct TerzaghiProfile {
  double time_factor = 0, t_s = 0;
  std::vector<double> z_m, p_Pa, p_exact_Pa;
  double err_max_rel = 0, err_rms_rel = 0;  ///< |p - p_exact| / dp over the layers
  double radial_spread_Pa = 0;              ///< the largest spread of p over a layer's rings
};

struct TerzaghiResult {
  std::vector<TerzaghiProfile> profiles;
  double err_max_rel = 0, err_rms_rel = 0;  ///< over every profile
  double mass_balance_rel = 0;              ///< |content change - inflow| / (eps dp V) over the run
  long steps = 0, solves = 0;
};

/// Runs the Terzaghi problem of s (the time factors must be multiples of dt_time_factor).
TerzaghiResult run_terzaghi(const TerzaghiSetup& s);

}  // namespace fj::granular::gas
