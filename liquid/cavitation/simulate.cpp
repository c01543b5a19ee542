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
#include "common/scene.hpp"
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

CavitationRun simulate_cavitation(const Case& c, Log* log) {
  CavitationRun run;
  run.check = cavitation_check(c);
  run.impact = impact_from(c);
  const Scene sc = scene_from(c);
  const double rho = c.real("liquid.density_kg_per_m3");
  const double sigma = c.real("liquid.surface_tension_N_per_m");
  const double mu = rho * c.real("liquid.kinematic_viscosity_m2_per_s");
  const double p_ref = c.real("cavitation.reference_pressure_Pa");
  const double p_v = c.real("cavitation.vapour_pressure_Pa");
  const double R_med = c.real("bubble.nucleus_median_radius_m");
  if (sigma > 0 && p_ref > p_v)
    run.blake_pressure_Pa = blake_threshold(R_med, p_ref, p_v, sigma).critical_pressure_Pa;

  ColumnParams& P = run.column_params;
  P.length_m = sc.fill_height_m;
  P.rho_kg_per_m3 = rho;
  P.c_m_per_s = run.check.sound_speed_effective_m_per_s;
  P.p_ref_Pa = p_ref;
  const std::string thr = c.str("cavitation.separation_threshold");
  if (thr == "vapour") P.p_cav_Pa = p_v;
  if (thr == "blake") {
    if (!(sigma > 0))
      throw c.error("cavitation.separation_threshold",
                    "blake needs a surface tension > 0 (liquid.surface_tension_N_per_m)");
    P.p_cav_Pa = run.blake_pressure_Pa;
  }
  const std::string zb = c.str("cavitation.bottom_impedance");
  if (zb == "glass")
    P.bottom_impedance = std::sqrt(c.real("cavitation.tube_youngs_modulus_Pa") *
                                   c.real("cavitation.tube_density_kg_per_m3"));
  if (zb == "value") P.bottom_impedance = c.real("cavitation.bottom_impedance_Pa_s_per_m");
  P.cells = static_cast<int>(c.integer("cavitation.grid_cells"));
  P.t_end_s = c.real("cavitation.end_time_s");
  const ImpactLoading& L = run.impact;
  run.column = simulate_column(P, [&L](double t) { return L.velocity_change(t); });

  BottomHistory& B = run.bottom;
  B.p_ref_Pa = p_ref;
  B.rho_kg_per_m3 = rho;
  B.fill_height_m = sc.fill_height_m;
  B.area_m2 = std::numbers::pi * sc.tube_radius_m() * sc.tube_radius_m();
  B.t_s = run.column.t_s;
  B.p_bottom_Pa = run.column.p_bottom_Pa;
  B.u_surface_m_per_s = run.column.u_surface_m_per_s;
  for (std::size_t i = 0; i < B.t_s.size(); ++i) {
    B.dv_m_per_s.push_back(L.velocity_change(B.t_s[i]));
    B.gap_volume_m3.push_back(run.column.cavity_thickness_m[i] * B.area_m2);
  }
  B.cloud_volume_m3.assign(B.t_s.size(), 0.0);

  const std::string inc = c.str("bubble.include");
  run.bubbles_included = inc == "on" || (inc == "auto" && run.check.cavitation_expected);
  if (!run.bubbles_included) return run;

  IntegrateOptions opt;
  opt.model = bubble_model_from(c.str("bubble.model"));
  opt.stepper = stepper_from(c.str("bubble.stepper"));
  opt.rtol = c.real("bubble.rtol");
  opt.atol = c.real("bubble.atol");
  opt.max_steps = c.integer("bubble.max_steps");
  opt.t_end_s = P.t_end_s;
  opt.record = true;
  const ColumnResult& col = run.column;
  const Drive drive = [&col](double t) { return col.p_bottom_at(t); };
  const auto radii = nucleus_radii(static_cast<int>(c.integer("bubble.nuclei_count")), R_med,
                                   c.real("bubble.nucleus_log_std"));
  std::unique_ptr<Progress> prog;
  if (log) prog = std::make_unique<Progress>(*log, "nuclei", P.t_end_s, radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) {
    BubbleParams b;
    b.R0_m = radii[i];
    b.rho_kg_per_m3 = rho;
    b.mu_Pa_s = mu;
    b.sigma_N_per_m = sigma;
    b.p_v_Pa = p_v;
    b.c_m_per_s = run.check.sound_speed_liquid_m_per_s;
    b.p_ref_Pa = p_ref;
    b.tait_n = c.real("bubble.tait_exponent");
    b.tait_B_Pa = c.real("bubble.tait_B_Pa");
    b.kappa = c.real("bubble.polytropic_exponent");
    b.p_g0_Pa = BubbleParams::equilibrium_gas_pressure(p_ref, p_v, sigma, b.R0_m);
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
    if (prog) prog->update(static_cast<std::int64_t>(i + 1), P.t_end_s * (i + 1) / radii.size());
  }
  if (prog) prog->finish(static_cast<std::int64_t>(radii.size()), P.t_end_s);
  return run;
}

BottomHistory bottom_history(const Case& c) {
  return simulate_cavitation(c).bottom;
}

}  // namespace fj::liquid::cavitation
