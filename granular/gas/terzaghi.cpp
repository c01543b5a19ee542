// focusjet granular gas: the Terzaghi verification problem (see terzaghi.hpp).
#include "granular/gas/terzaghi.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fj::granular::gas {

double terzaghi_fraction(double zeta, double T) {
  double sum = 0;
  for (int m = 0; m < 100000; ++m) {
    const double M = (2 * m + 1) * std::numbers::pi / 2;
    const double decay = std::exp(-M * M * T);
    sum += 4 * (m % 2 ? -1.0 : 1.0) / ((2 * m + 1) * std::numbers::pi) * std::cos(M * zeta) * decay;
    if (decay < 1e-18) break;
  }
  return 1 - sum;
}

namespace {

TerzaghiProfile take_profile(const PorePressure& gas, const TerzaghiSetup& s, double T) {
  const AxiGrid& g = gas.grid();
  TerzaghiProfile out;
  out.time_factor = T;
  out.t_s = T * s.bed_height_m * s.bed_height_m / s.consolidation_coefficient();
  double sq = 0;
  for (int j = 0; j < g.nz; ++j) {
    double pv = 0, v = 0, lo = 1e300, hi = -1e300;
    for (int i = 0; i < g.nr; ++i) {
      const double p = gas.pressure_Pa()[g.index(i, j)];
      pv += p * g.volume(i);
      v += g.volume(i);
      lo = std::min(lo, p);
      hi = std::max(hi, p);
    }
    const double z = g.z_centre(j) - g.z_min_m;
    const double pe =
        s.initial_pressure_Pa + s.pressure_step_Pa * terzaghi_fraction(z / s.bed_height_m, T);
    out.z_m.push_back(z);
    out.p_Pa.push_back(pv / v);
    out.p_exact_Pa.push_back(pe);
    const double e = std::abs(pv / v - pe) / std::abs(s.pressure_step_Pa);
    out.err_max_rel = std::max(out.err_max_rel, e);
    sq += e * e;
    out.radial_spread_Pa = std::max(out.radial_spread_Pa, hi - lo);
  }
  out.err_rms_rel = std::sqrt(sq / g.nz);
  return out;
}

}  // namespace

TerzaghiResult run_terzaghi(const TerzaghiSetup& s) {
  const AxiGrid g(s.nr, s.nz, s.radius_m, 0.0, s.bed_height_m);
  PorePressureParams prm;
  prm.viscosity_Pa_s = s.viscosity_Pa_s;
  prm.top_pressure_Pa = s.initial_pressure_Pa + s.pressure_step_Pa;
  prm.max_picard = s.max_picard;
  prm.picard_tol = s.picard_tol;
  PorePressure gas(g, prm);
  gas.fill(s.initial_pressure_Pa);
  std::fill(gas.porosity().begin(), gas.porosity().end(), s.porosity);
  std::fill(gas.permeability_m2().begin(), gas.permeability_m2().end(), s.permeability_m2);
  const std::vector<double> eps = gas.porosity();
  const double c = s.consolidation_coefficient(), L = s.bed_height_m;
  const double dt = s.dt_time_factor * L * L / c;
  std::vector<double> Ts = s.time_factors;
  std::sort(Ts.begin(), Ts.end());
  TerzaghiResult r;
  const double m0 = gas.gas_content_Pa_m3();
  double outflow = 0, sq = 0;
  long n_prof = 0;
  for (double T : Ts) {
    const double steps_f = T / s.dt_time_factor;
    const long target = std::lround(steps_f);
    if (std::abs(steps_f - static_cast<double>(target)) > 1e-6 * std::max(1.0, steps_f))
      throw std::invalid_argument("time factor " + std::to_string(T) +
                                  " is not a multiple of the step's time factor");
    while (r.steps < target) {
      r.solves += gas.step(dt, eps);
      outflow += gas.last_outflow_Pa_m3();
      ++r.steps;
    }
    r.profiles.push_back(take_profile(gas, s, T));
    const TerzaghiProfile& pr = r.profiles.back();
    r.err_max_rel = std::max(r.err_max_rel, pr.err_max_rel);
    sq += pr.err_rms_rel * pr.err_rms_rel * s.nz;
    n_prof += s.nz;
  }
  r.err_rms_rel = std::sqrt(sq / static_cast<double>(std::max(1L, n_prof)));
  double vol = 0;
  for (int i = 0; i < g.nr; ++i) vol += g.volume(i) * g.nz;
  r.mass_balance_rel = std::abs(gas.gas_content_Pa_m3() - m0 + outflow) /
                       (s.porosity * std::abs(s.pressure_step_Pa) * vol);
  return r;
}

}  // namespace fj::granular::gas
