// focusjet cavitation: the case keys of the cavitation physics, read in one place (params.hpp).
#include "liquid/cavitation/params.hpp"

#include <cmath>
#include <sstream>

namespace fj::liquid::cavitation {

namespace {

LiquidProps liquid_from(const Case& c) {
  LiquidProps l;
  l.density_kg_per_m3 = c.real("liquid.density_kg_per_m3");
  l.surface_tension_N_per_m = c.real("liquid.surface_tension_N_per_m");
  l.kinematic_viscosity_m2_per_s = c.real("liquid.kinematic_viscosity_m2_per_s");
  return l;
}

ColumnKeys column_from(const Case& c) {
  ColumnKeys k;
  k.reference_pressure_Pa = c.real("cavitation.reference_pressure_Pa");
  k.vapour_pressure_Pa = c.real("cavitation.vapour_pressure_Pa");
  k.sound_speed_m_per_s = c.real("cavitation.sound_speed_m_per_s");
  k.wall_compliance = c.boolean("cavitation.wall_compliance");
  k.tube_wall_thickness_m = c.real("cavitation.tube_wall_thickness_m");
  k.tube_youngs_modulus_Pa = c.real("cavitation.tube_youngs_modulus_Pa");
  k.tube_poisson_ratio = c.real("cavitation.tube_poisson_ratio");
  k.tube_density_kg_per_m3 = c.real("cavitation.tube_density_kg_per_m3");
  k.bottom_impedance = c.str("cavitation.bottom_impedance");
  k.bottom_impedance_Pa_s_per_m = c.real("cavitation.bottom_impedance_Pa_s_per_m");
  k.separation_threshold = c.str("cavitation.separation_threshold");
  k.grid_cells = static_cast<int>(c.integer("cavitation.grid_cells"));
  k.end_time_s = c.real("cavitation.end_time_s");
  return k;
}

BubbleKeys bubble_from(const Case& c) {
  BubbleKeys b;
  b.include = c.str("bubble.include");
  b.model_name = c.str("bubble.model");
  b.model = bubble_model_from(b.model_name);
  b.stepper = stepper_from(c.str("bubble.stepper"));
  b.tait_exponent = c.real("bubble.tait_exponent");
  b.tait_B_Pa = c.real("bubble.tait_B_Pa");
  b.rtol = c.real("bubble.rtol");
  b.atol = c.real("bubble.atol");
  b.max_steps = c.integer("bubble.max_steps");
  b.polytropic_exponent = c.real("bubble.polytropic_exponent");
  b.nuclei_count = static_cast<int>(c.integer("bubble.nuclei_count"));
  b.nucleus_median_radius_m = c.real("bubble.nucleus_median_radius_m");
  b.nucleus_log_std = c.real("bubble.nucleus_log_std");
  return b;
}

/// impact.model = table: the table file (relative to the case file), read and checked: its
/// integral must be U0 = sqrt(2 g H) + V' of the scene within 2 %.
ImpactLoading impact_table_from(const Case& c, const Scene& sc) {
  const std::string f = c.str("impact.table_file");
  if (f.empty()) throw c.error("impact.table_file", "required with impact.model = table");
  fs::path p(f);
  if (p.is_relative()) p = c.file.parent_path() / p;
  ImpactLoading L;
  try {
    L = table_loading(p);
  } catch (const std::runtime_error& e) {
    throw c.error("impact.table_file", e.what());
  }
  const double U0 = sc.U0_m_per_s();
  if (std::abs(L.U0_m_per_s() - U0) > 0.02 * U0) {
    std::ostringstream os;
    os << "the integral of a(t) is " << L.U0_m_per_s() << " m/s but U0 = sqrt(2 g H) + V' = " << U0
       << " m/s (more than 2% apart); fix the table or scene.rebound_velocity_m_per_s";
    throw c.error("impact.table_file", os.str());
  }
  return L;
}

/// impact.*, with the refusals of an impact that cannot be built.
ImpactKeys impact_from_keys(const Case& c, const Scene& sc) {
  ImpactKeys k;
  k.model = c.str("impact.model");
  const double v = sc.impact_speed_m_per_s();
  if (!(v > 0)) throw c.error("scene.drop_height_m", "the impact speed sqrt(2 g H) must be > 0");
  if (k.model != "hertz" && c.user_set("impact.restitution_coefficient"))
    throw c.error("impact.restitution_coefficient", "only used with impact.model = hertz");
  k.shell_stiffness_N_per_m = c.real("impact.shell_stiffness_N_per_m");
  k.pulse_shape = pulse_shape_from(c.str("impact.pulse_shape"));
  k.duration_s = c.real("impact.duration_s");
  if (k.model == "table") k.table = impact_table_from(c, sc);
  k.tube_mass_kg = c.real("impact.tube_mass_kg");
  k.floor_youngs_modulus_Pa = c.real("impact.floor_youngs_modulus_Pa");
  k.floor_poisson_ratio = c.real("impact.floor_poisson_ratio");
  k.restitution_coefficient = c.real("impact.restitution_coefficient");
  if (k.model == "hertz") {
    const double e = k.restitution_coefficient;
    if (e > 0 && sc.rebound_velocity_m_per_s > 0)
      throw c.error("impact.restitution_coefficient",
                    "give the rebound either as scene.rebound_velocity_m_per_s or as the Hertz "
                    "restitution coefficient, not both");
    if ((e > 0 ? e : sc.rebound_velocity_m_per_s / v) > 1.0)
      throw c.error("scene.rebound_velocity_m_per_s",
                    "with impact.model = hertz V' must not exceed sqrt(2 g H) (restitution <= 1)");
  }
  return k;
}

}  // namespace

CavitationParams cavitation_params_from(const Case& c) {
  CavitationParams p;
  p.scene = scene_from(c);
  p.liquid = liquid_from(c);
  p.column = column_from(c);
  p.impact = impact_from_keys(c, p.scene);
  p.bubble = bubble_from(c);
  if (p.column.separation_threshold == "blake" && !(p.liquid.surface_tension_N_per_m > 0))
    p.blake_refusal = c.error("cavitation.separation_threshold",
                              "blake needs a surface tension > 0 (liquid.surface_tension_N_per_m)");
  return p;
}

}  // namespace fj::liquid::cavitation
