// focusjet cavitation module: keys and the liquid.cavitation run kind.
//
// Kiyama et al. 2016 (J. Fluid Mech. 787): 1-D water hammer and column separation in a falling
// tube; Pan et al. 2017 (PNAS 114): cavitation number Ca = (p_r - p_v)/(rho a L);
// Kurihara, Kiyama & Tagawa 2024: St = L/(c dt); bubble models in bubble.hpp.
#include "liquid/cavitation/module.hpp"
#include "common/format.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/scene.hpp"
#include "liquid/cavitation/check.hpp"
#include "liquid/cavitation/simulate.hpp"

namespace fj::liquid::cavitation {

namespace {

void validate(const Case& c) {
  const std::string m = c.str("impact.model");
  if (m != "pulse" && (c.user_set("impact.duration_s") || c.user_set("impact.pulse_shape")))
    throw c.error(c.user_set("impact.duration_s") ? "impact.duration_s" : "impact.pulse_shape",
                  "only used with impact.model = pulse (impact.model is " + m + ")");
  if (c.str("cavitation.bottom_impedance") != "value" &&
      c.user_set("cavitation.bottom_impedance_Pa_s_per_m"))
    throw c.error("cavitation.bottom_impedance_Pa_s_per_m",
                  "only used with cavitation.bottom_impedance = value");
  if (c.real("cavitation.vapour_pressure_Pa") >= c.real("cavitation.reference_pressure_Pa"))
    throw c.error("cavitation.vapour_pressure_Pa",
                  "must be below cavitation.reference_pressure_Pa (the liquid would boil)");
  if (c.str("cavitation.separation_threshold") == "blake" &&
      !(c.real("liquid.surface_tension_N_per_m") > 0))
    throw c.error("cavitation.separation_threshold",
                  "blake needs liquid.surface_tension_N_per_m > 0");
  validate_bubble_keys(c);
  (void)cavitation_check(c);  // impact table, Hertz and rebound consistency
}

std::vector<PhysicsItem> physics(const Case& c) {
  const CavitationParams p = cavitation_params_from(c);
  std::vector<PhysicsItem> v = cavitation_physics(p);
  std::ostringstream k;
  k.precision(4);
  k << "c_eff = " << effective_sound_speed(p) << " m/s"
    << (p.column.wall_compliance ? " (Korteweg, glass wall)" : " (rigid wall)") << ", bottom "
    << p.column.bottom_impedance;
  v.push_back(
      {"1-D column acoustics (method of characteristics, Kiyama et al. 2016)", true, k.str()});
  const std::string& thr = p.column.separation_threshold;
  v.push_back({"column separation and rejoining at the bottom", thr != "none",
               thr == "none" ? "cavitation.separation_threshold = none" : "threshold: " + thr});
  v.push_back({"coupling of the cavity to the jet (V_jet/U0 with cavitation)", false,
               "not implemented: needs the liquid jet solver (liquid/jet/)"});
  return v;
}

void run(RunContext& ctx) {
  const CavitationParams p = cavitation_params_from(ctx.cfg);
  CavitationRun r;
  {
    ScopedTimer t(ctx.timers, "cavitation");
    r = simulate_cavitation(p, &ctx.log);
  }
  const CavitationCheck& k = r.check;
  ctx.log.info("impact: " + k.impact_source + ", tau = " + format_number(k.impact_duration_s, 5) +
               " s, U0 = " + format_number(k.U0_m_per_s, 5) +
               " m/s, a = U0/tau = " + format_number(k.impact_acceleration_m_per_s2, 5) + " m/s^2");
  ctx.log.info("Ca = " + format_number(k.cavitation_number, 5) +
               ", St = " + format_number(k.strouhal_number, 5) +
               ", c_eff = " + format_number(k.sound_speed_effective_m_per_s, 5) +
               " m/s, rho c U0 = " + format_number(k.water_hammer_pressure_Pa, 5) + " Pa");
  ScopedTimer t(ctx.timers, "output");
  auto& s = ctx.summary;
  write_summary(k, s);
  s.set("impact_model", p.impact.model);
  s.set("rebound_velocity_m_per_s", r.impact.rebound_m_per_s);
  s.set("peak_pressure_Pa", r.column.peak_pressure_Pa);
  s.set("min_pressure_Pa", r.column.min_pressure_Pa);
  s.set("column_separation", r.column.separated);
  s.set("column_separations", r.column.separations);
  if (r.column.separated) {
    s.set("separation_time_s", r.column.first_separation_s);
    s.set("max_cavity_thickness_m", r.column.max_cavity_thickness_m);
  }
  if (r.column.first_rejoin_s >= 0) {
    s.set("rejoin_time_s", r.column.first_rejoin_s);
    s.set("second_pulse_peak_Pa", r.column.second_pulse_peak_Pa);
  }
  if (r.blake_pressure_Pa != 0) s.set("blake_threshold_median_nucleus_Pa", r.blake_pressure_Pa);
  s.set("bubble_model_included", r.bubbles_included);
  if (r.bubbles_included) {
    double Rmax = 0, Rmin = 1e300, vmax = 0;
    std::int64_t steps = 0, failed = 0;
    for (const auto& n : r.nuclei) {
      Rmax = std::max(Rmax, n.r.R_max_m);
      Rmin = std::min(Rmin, n.r.R_min_m);
      vmax = std::max(vmax, n.r.max_wall_speed_m_per_s);
      steps += n.r.steps;
      failed += n.r.failed_steps;
    }
    s.set("bubble_max_radius_m", Rmax);
    s.set("bubble_min_radius_m", Rmin);
    s.set("bubble_max_wall_speed_m_per_s", vmax);
    s.set("bubble_steps", steps);
    s.set("bubble_rejected_steps", failed);
    // Keller-Miksis (first order in R'/c) is valid for |R'| << c; a collapse at a rejoin pulse can
    // exceed it (then bubble.model = gilmore); Gilmore's Kirkwood-Bethe approximation itself
    // degrades beyond |R'| ~ c (bubble.hpp): reported, not hidden.
    const double c_l = r.check.sound_speed_liquid_m_per_s;
    s.set("bubble_max_wall_mach", vmax / c_l);
    const bool gilmore = p.bubble.model == BubbleModel::Gilmore;
    if (vmax > (gilmore ? 1.0 : 0.3) * c_l)
      ctx.log.warn("bubble wall speed reached " + std::to_string(vmax) +
                   " m/s = " + std::to_string(vmax / c_l) + " x the sound speed: " +
                   (gilmore ? "beyond ~1 the Kirkwood-Bethe approximation of Gilmore's model "
                              "loses accuracy"
                            : "outside the validity of Rayleigh-Plesset and Keller-Miksis "
                              "(|R'|/c << 1; use bubble.model = gilmore)") +
                   "; radii and speeds at the minima are model values only");
    double Vmax = 0;
    for (double x : r.bottom.cloud_volume_m3) Vmax = std::max(Vmax, x);
    s.set("cloud_max_volume_m3", Vmax);
  }
  // The jet coupling (vjet_over_U0, vjet_over_U0_incompressible) needs the liquid jet solver.
  s.set("jet_coupling_available", false);

  // bottom.csv: the coupling interface as a table.
  atomic_write(ctx.path("bottom.csv"), [&](std::ostream& os) {
    os << "t_s,a_m_per_s2,dv_m_per_s,p_bottom_Pa,gap_volume_m3,cloud_volume_m3,"
          "impulse_Pa_s,extra_impulse_Pa_s,u_surface_m_per_s\n";
    os << std::setprecision(10);
    const auto& B = r.bottom;
    double I = 0;
    for (std::size_t i = 0; i < B.t_s.size(); ++i) {
      if (i > 0)
        I += 0.5 * (B.p_bottom_Pa[i] + B.p_bottom_Pa[i - 1] - 2 * B.p_ref_Pa) *
             (B.t_s[i] - B.t_s[i - 1]);
      os << B.t_s[i] << ',' << r.impact.acceleration(B.t_s[i]) << ',' << B.dv_m_per_s[i] << ','
         << B.p_bottom_Pa[i] << ',' << B.gap_volume_m3[i] << ',' << B.cloud_volume_m3[i] << ',' << I
         << ',' << I - B.incompressible_impulse_Pa_s(B.t_s[i]) << ',' << B.u_surface_m_per_s[i]
         << '\n';
    }
  });
  // acoustics.h5: p(z, t) snapshots.
  H5Writer h5(ctx.path("acoustics.h5"));
  h5.write("/column/z_m", r.column.z_m);
  h5.write("/column/t_s", r.column.snapshot_t_s);
  h5.write("/column/p_Pa", r.column.p_field_Pa, r.column.z_m.size());
  h5.write("/bottom/t_s", r.bottom.t_s);
  h5.write("/bottom/p_Pa", r.bottom.p_bottom_Pa);
  h5.attribute("sound_speed_effective_m_per_s", k.sound_speed_effective_m_per_s);
  h5.commit();
}

}  // namespace

void register_module(Registry& r) {
  register_keys(r.schema());
  Runner x;
  x.kind = "liquid.cavitation";
  x.doc =
      "compressible impact of the liquid column: cavitation number, 1-D water hammer with "
      "column separation, nuclei dynamics at the bottom";
  x.validate = validate;
  x.physics = physics;
  x.run = run;
  r.add(std::move(x));
}

}  // namespace fj::liquid::cavitation
