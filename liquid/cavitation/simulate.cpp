// focusjet cavitation: one case end to end (see simulate.hpp).
#include "liquid/cavitation/simulate.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "liquid/cavitation/acoustics.hpp"

namespace fj::liquid::cavitation {

double BottomHistory::p_bottom_at(double t) const {
  return interp_linear(t_s, p_bottom_Pa, t);
}
double BottomHistory::cavity_volume_at(double t) const {
  return interp_linear(t_s, gap_volume_m3, t) + interp_linear(t_s, cloud_volume_m3, t);
}
double BottomHistory::impulse_Pa_s(double t) const {
  double I = 0;
  for (std::size_t i = 1; i < t_s.size() && t_s[i - 1] < t; ++i) {
    const double t1 = std::min(t_s[i], t);
    I += 0.5 * (p_bottom_Pa[i - 1] + p_bottom_at(t1) - 2 * p_ref_Pa) * (t1 - t_s[i - 1]);
  }
  return I;
}
double BottomHistory::incompressible_impulse_Pa_s(double t) const {
  return rho_kg_per_m3 * fill_height_m * interp_linear(t_s, dv_m_per_s, t);
}

std::vector<double> nucleus_radii(int n, double median, double s) {
  std::vector<double> r;
  for (int i = 0; i < n; ++i)
    r.push_back(median * std::exp(s * gsl_cdf_ugaussian_Pinv((i + 0.5) / n)));
  return r;
}

namespace {

/// The 1-D column of the parameters: the liquid at rest at p_r, the effective sound speed of
/// the check, the separation threshold (p_v, the Blake threshold of the median nucleus, or none)
/// and the bottom impedance.
ColumnParams column_params_of(const CavitationParams& p, const CavitationRun& run) {
  const ColumnKeys& k = p.column;
  ColumnParams P;
  P.length_m = p.scene.fill_height_m;
  P.rho_kg_per_m3 = p.liquid.density_kg_per_m3;
  P.c_m_per_s = run.check.sound_speed_effective_m_per_s;
  P.p_ref_Pa = k.reference_pressure_Pa;
  if (k.separation_threshold == "vapour") P.p_cav_Pa = k.vapour_pressure_Pa;
  if (k.separation_threshold == "blake") {
    if (p.blake_refusal) throw *p.blake_refusal;
    P.p_cav_Pa = run.blake_pressure_Pa;
  }
  if (k.bottom_impedance == "glass")
    P.bottom_impedance = std::sqrt(k.tube_youngs_modulus_Pa * k.tube_density_kg_per_m3);
  if (k.bottom_impedance == "value") P.bottom_impedance = k.bottom_impedance_Pa_s_per_m;
  P.cells = k.grid_cells;
  P.t_end_s = k.end_time_s;
  return P;
}

/// The coupling interface from the column's history (the cloud volume still 0).
BottomHistory bottom_of(const CavitationParams& p, const CavitationRun& run) {
  const Scene& sc = p.scene;
  BottomHistory B;
  B.p_ref_Pa = p.column.reference_pressure_Pa;
  B.rho_kg_per_m3 = p.liquid.density_kg_per_m3;
  B.fill_height_m = sc.fill_height_m;
  B.area_m2 = std::numbers::pi * sc.tube_radius_m() * sc.tube_radius_m();
  B.t_s = run.column.t_s;
  B.p_bottom_Pa = run.column.p_bottom_Pa;
  B.u_surface_m_per_s = run.column.u_surface_m_per_s;
  for (std::size_t i = 0; i < B.t_s.size(); ++i) {
    B.dv_m_per_s.push_back(run.impact.velocity_change(B.t_s[i]));
    B.gap_volume_m3.push_back(run.column.cavity_thickness_m[i] * B.area_m2);
  }
  B.cloud_volume_m3.assign(B.t_s.size(), 0.0);
  return B;
}

/// The nucleus of equilibrium radius R0 in the liquid of the parameters.
BubbleParams nucleus_of(const CavitationParams& p, const CavitationRun& run, double R0_m) {
  const LiquidProps& l = p.liquid;
  const double p_ref = p.column.reference_pressure_Pa, p_v = p.column.vapour_pressure_Pa;
  BubbleParams b;
  b.R0_m = R0_m;
  b.rho_kg_per_m3 = l.density_kg_per_m3;
  b.mu_Pa_s = l.density_kg_per_m3 * l.kinematic_viscosity_m2_per_s;
  b.sigma_N_per_m = l.surface_tension_N_per_m;
  b.p_v_Pa = p_v;
  b.c_m_per_s = run.check.sound_speed_liquid_m_per_s;
  b.p_ref_Pa = p_ref;
  b.tait_n = p.bubble.tait_exponent;
  b.tait_B_Pa = p.bubble.tait_B_Pa;
  b.kappa = p.bubble.polytropic_exponent;
  b.p_g0_Pa = BubbleParams::equilibrium_gas_pressure(p_ref, p_v, l.surface_tension_N_per_m, R0_m);
  return b;
}

/// The nuclei driven by the bottom pressure of the column, their volumes added to the cloud.
void integrate_nuclei(const CavitationParams& p, CavitationRun& run, Log* log) {
  const BubbleKeys& bk = p.bubble;
  IntegrateOptions opt;
  opt.model = bk.model;
  opt.stepper = bk.stepper;
  opt.rtol = bk.rtol;
  opt.atol = bk.atol;
  opt.max_steps = bk.max_steps;
  opt.t_end_s = run.column_params.t_end_s;
  opt.record = true;
  const ColumnResult& col = run.column;
  const Drive drive = [&col](double t) { return col.p_bottom_at(t); };
  const auto radii = nucleus_radii(bk.nuclei_count, bk.nucleus_median_radius_m, bk.nucleus_log_std);
  std::unique_ptr<Progress> prog;
  if (log) prog = std::make_unique<Progress>(*log, "nuclei", opt.t_end_s, radii.size());
  BottomHistory& B = run.bottom;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const BubbleParams b = nucleus_of(p, run, radii[i]);
    if (!(b.p_g0_Pa > 0))
      throw RunRefused("nucleus " + std::to_string(i) + ": no gas pressure for equilibrium at p_r");
    NucleusResult n{b.R0_m, integrate_bubble(b, drive, b.R0_m, 0.0, opt)};
    if (!n.r.completed) {
      std::ostringstream os;
      os << "nucleus " << i << " (R0 = " << b.R0_m << " m, " << to_string(opt.stepper)
         << "): " << n.r.message << "; steps " << n.r.steps << ", rejected " << n.r.failed_steps;
      throw RunRefused(os.str());
    }
    for (std::size_t k = 0; k < B.t_s.size(); ++k) {
      const double R = interp_linear(n.r.t_s, n.r.R_m, B.t_s[k]);
      B.cloud_volume_m3[k] += 4.0 / 3.0 * std::numbers::pi * R * R * R;
    }
    run.nuclei.push_back(std::move(n));
    if (prog) prog->update(static_cast<std::int64_t>(i + 1), opt.t_end_s * (i + 1) / radii.size());
  }
  if (prog) prog->finish(static_cast<std::int64_t>(radii.size()), opt.t_end_s);
}

}  // namespace

CavitationRun simulate_cavitation(const CavitationParams& p, Log* log) {
  CavitationRun run;
  run.impact = impact_from(p);
  run.check = cavitation_check(p, run.impact);
  const double sigma = p.liquid.surface_tension_N_per_m;
  const double p_ref = p.column.reference_pressure_Pa, p_v = p.column.vapour_pressure_Pa;
  if (sigma > 0 && p_ref > p_v)
    run.blake_pressure_Pa =
        blake_threshold(p.bubble.nucleus_median_radius_m, p_ref, p_v, sigma).critical_pressure_Pa;
  run.column_params = column_params_of(p, run);
  const ImpactLoading& L = run.impact;
  run.column = simulate_column(run.column_params, [&L](double t) { return L.velocity_change(t); });
  run.bottom = bottom_of(p, run);
  run.bubbles_included = bubbles_included(p.bubble, run.check);
  if (run.bubbles_included) integrate_nuclei(p, run, log);
  return run;
}

CavitationRun simulate_cavitation(const Case& c, Log* log) {
  return simulate_cavitation(cavitation_params_from(c), log);
}

BottomHistory bottom_history(const Case& c) {
  return simulate_cavitation(c).bottom;
}

}  // namespace fj::liquid::cavitation
