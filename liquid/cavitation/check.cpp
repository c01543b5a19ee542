// focusjet cavitation: case keys, impact from a case, and the cavitation check (see check.hpp).
#include "liquid/cavitation/check.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "liquid/cavitation/acoustics.hpp"
#include "liquid/cavitation/tube_impact.hpp"

namespace fj::liquid::cavitation {

double cavitation_number(double p_r, double p_v, double rho, double a, double L) {
  return (p_r - p_v) / (rho * a * L);
}

double strouhal_number(double L, double c, double tau) {
  return L / (c * tau);
}

void register_keys(Schema& s) {
  // cavitation.*: liquid compressibility, tube wall, column model.
  s.real("cavitation.reference_pressure_Pa", 101325.0, Range::positive(),
         "p_r, ambient pressure of the liquid before impact [Pa]");
  s.real("cavitation.vapour_pressure_Pa", 100.0, Range::nonnegative(),
         "p_v, vapour pressure of the liquid [Pa] (10 cSt PDMS: below ~1 mmHg = 133 Pa)");
  s.real("cavitation.sound_speed_m_per_s", 968.0, Range::positive(),
         "bulk sound speed of the liquid [m/s] (10 cSt PDMS ~968 m/s at 25 C)");
  s.boolean("cavitation.wall_compliance", true,
            "use the Korteweg sound speed of the liquid in the elastic tube");
  s.real("cavitation.tube_wall_thickness_m", 1.0e-3, Range::positive(),
         "glass wall thickness e [m] (Korteweg speed; outer radius D/2 + e for Hertz)");
  s.real("cavitation.tube_youngs_modulus_Pa", 63e9, Range::positive(),
         "Young's modulus of the tube glass [Pa] (borosilicate ~63 GPa)");
  s.real("cavitation.tube_poisson_ratio", 0.2, Range::right_open(0.0, 0.5),
         "Poisson ratio of the tube glass [-]");
  s.real("cavitation.tube_density_kg_per_m3", 2230.0, Range::positive(),
         "density of the tube glass [kg/m^3] (bottom impedance)");
  s.string("cavitation.bottom_impedance", std::string("glass"), {"glass", "rigid", "value"},
           "bottom boundary of the column: glass = sqrt(E rho) of the tube glass, rigid, or value");
  s.real("cavitation.bottom_impedance_Pa_s_per_m", 12e6, Range::positive(),
         "acoustic impedance of the bottom when cavitation.bottom_impedance = value [Pa s/m]");
  s.string("cavitation.separation_threshold", std::string("vapour"), {"vapour", "blake", "none"},
           "column separation at the bottom when p reaches p_v, the median nucleus' Blake "
           "threshold, or never");
  s.integer("cavitation.grid_cells", 200, Range::closed(4, 100000),
            "cells of the 1-D column (method of characteristics, dt = dz/c)");
  s.real("cavitation.end_time_s", 1e-3, Range::positive(),
         "simulated time after contact [s] (column and bubbles)");
  // impact.*: the tube's deceleration.
  s.string("impact.model", std::string("hertz"), {"hertz", "pulse", "table", "tube"},
           "deceleration history a(t): Hertz contact of the rounded bottom on the floor (tube and "
           "contents one rigid mass), a pulse of given shape and duration, a measured table, or "
           "tube: Hertz in series with the bottom shell's point-load stiffness driving the tube "
           "wall, two-way coupled to the 1-D column (tube_impact.hpp)");
  s.real("impact.shell_stiffness_N_per_m", 0.0, Range::nonnegative(),
         "impact.model = tube: point-load stiffness of the bottom shell [N/m]; 0 = Reissner's "
         "4 E h^2 / (R_m sqrt(3 (1 - nu^2))) with h = cavitation.tube_wall_thickness_m, "
         "R_m = R + h/2");
  s.string("impact.pulse_shape", std::string("half_sine"), {"half_sine", "triangle", "rectangle"},
           "shape of the pulse (impact.model = pulse)");
  s.real("impact.duration_s", 1e-4, Range::positive(),
         "impact duration tau of the pulse (impact.model = pulse) [s]");
  s.string("impact.table_file", std::string(""), {},
           "CSV t_s,a_m_per_s2 (impact.model = table), relative to the case file");
  s.real("impact.tube_mass_kg", 14e-3, Range::positive(),
         "mass of the empty tube [kg] (Hertz; estimate for a 16 x 150 mm glass tube)");
  s.real("impact.floor_youngs_modulus_Pa", 200e9, Range::positive(),
         "Young's modulus of the steel floor [Pa] (Hertz)");
  s.real("impact.floor_poisson_ratio", 0.3, Range::right_open(0.0, 0.5),
         "Poisson ratio of the floor [-] (Hertz)");
  s.real("impact.restitution_coefficient", 0.0, Range::closed(0.0, 1.0),
         "Hertz only: rebound V' = e sqrt(2 g H) (then leave scene.rebound_velocity_m_per_s "
         "unset)");
  // bubble.*: nuclei at the bottom.
  s.string("bubble.include", std::string("auto"), {"auto", "on", "off"},
           "bubble model: auto = only when cavitation is expected (Ca < 1)");
  s.string("bubble.model", std::string("keller_miksis"),
           {"rayleigh_plesset", "keller_miksis", "gilmore"},
           "bubble equation (gilmore: Tait liquid, for wall speeds near the sound speed)");
  s.real("bubble.tait_exponent", 10.2, Range::open(1.0, 100.0),
         "Gilmore only: Tait exponent n = dK/dp [-]; 10.2 = 1/C - 1 with the universal Tait "
         "constant C = 0.0894 of liquid polymers (Zoller & Walsh 1995), an estimate for PDMS; "
         "water 7.15 (Cole 1948)");
  s.real("bubble.tait_B_Pa", 0.0, Range::nonnegative(),
         "Gilmore only: Tait B [Pa]; 0 = from the bulk sound speed, B = rho c^2/n - p_r "
         "(75 MPa for the paper oil)");
  s.string("bubble.stepper", std::string("msbdf"),
           {"msbdf", "rk4imp", "bsimp", "rkf45", "rkck", "rk8pd"},
           "GSL odeiv2 stepper (msbdf, rk4imp, bsimp implicit; rkf45, rkck, rk8pd explicit)");
  s.real("bubble.rtol", 1e-8, Range::open(0.0, 1.0), "relative tolerance of the bubble ODE");
  s.real("bubble.atol", 1e-10, Range::open(0.0, 1.0),
         "absolute tolerance, relative to R0 (and R0/t_ref for R')");
  s.integer("bubble.max_steps", 20000000, Range::closed(100, 1000000000),
            "step limit per nucleus (the run stops with a message beyond it); each "
            "separation-rejoin collapse costs ~1e5 steps, the paper case ~6e5 per nucleus "
            "to 10 ms");
  s.real("bubble.polytropic_exponent", 1.0, Range::closed(1.0, 5.0 / 3.0),
         "kappa of the gas in the nuclei (1 = isothermal)");
  s.integer("bubble.nuclei_count", 5, Range::closed(1, 1000),
            "number of nuclei at the bottom (size classes of a log-normal distribution)");
  s.real("bubble.nucleus_median_radius_m", 5e-6, Range::positive(),
         "median equilibrium radius of the nuclei [m]");
  s.real("bubble.nucleus_log_std", 0.5, Range::nonnegative(),
         "standard deviation of ln(R0) of the nuclei [-]");
}

void validate_bubble_keys(const Case& c) {
  if (c.str("bubble.model") != "gilmore")
    for (const char* k : {"bubble.tait_exponent", "bubble.tait_B_Pa"})
      if (c.user_set(k))
        throw c.error(k, "only used with bubble.model = gilmore (bubble.model is " +
                             c.str("bubble.model") + ")");
  if (c.str("bubble.model") == "gilmore" && !(c.real("bubble.tait_B_Pa") > 0)) {
    const double rho = c.real("liquid.density_kg_per_m3"),
                 cl = c.real("cavitation.sound_speed_m_per_s");
    if (!(rho * cl * cl / c.real("bubble.tait_exponent") >
          c.real("cavitation.reference_pressure_Pa")))
      throw c.error("bubble.tait_exponent",
                    "the Tait B = rho c^2/n - p_r would not be positive; lower n or set "
                    "bubble.tait_B_Pa");
  }
}

double effective_sound_speed(const CavitationParams& p) {
  const ColumnKeys& k = p.column;
  if (!k.wall_compliance) return k.sound_speed_m_per_s;
  return korteweg_speed(k.sound_speed_m_per_s, p.liquid.density_kg_per_m3,
                        p.scene.tube_inner_diameter_m, k.tube_wall_thickness_m,
                        k.tube_youngs_modulus_Pa);
}

namespace {

/// impact.model = tube (tube_impact.hpp): the contact and column parameters of the case; the
/// acceleration history is scaled so that its integral is U0 = sqrt(2 g H) + V' of the scene (the
/// model's own elastic rebound is not used), its shape and duration are the model's.
ImpactLoading tube_impact_from(const CavitationParams& p) {
  const Scene& sc = p.scene;
  const ColumnKeys& col = p.column;
  const double R = sc.tube_radius_m(), h = col.tube_wall_thickness_m;
  const double E = col.tube_youngs_modulus_Pa;
  const double nu = col.tube_poisson_ratio;
  TubeImpactParams q;
  q.tube_mass_kg = p.impact.tube_mass_kg;
  q.impact_speed_m_per_s = sc.impact_speed_m_per_s();
  const double Es = hertz_effective_modulus(E, nu, p.impact.floor_youngs_modulus_Pa,
                                            p.impact.floor_poisson_ratio);
  q.hertz_K = 4.0 / 3.0 * Es * std::sqrt(R + h);
  const double ks = p.impact.shell_stiffness_N_per_m;
  q.shell_stiffness_N_per_m = ks > 0 ? ks : reissner_point_stiffness(E, nu, h, R + 0.5 * h);
  q.fill_height_m = sc.fill_height_m;
  q.rho_kg_per_m3 = p.liquid.density_kg_per_m3;
  q.c_m_per_s = effective_sound_speed(p);
  q.area_m2 = std::numbers::pi * R * R;
  q.p_ref_Pa = col.reference_pressure_Pa;
  q.p_cav_Pa = col.vapour_pressure_Pa;
  q.cells = col.grid_cells;
  TubeImpactResult r;
  try {
    r = tube_impact(q);
  } catch (const std::runtime_error& e) {
    throw RunRefused(std::string("impact.model = tube: ") + e.what());
  }
  ImpactLoading L = r.loading;
  const double U0 = sc.U0_m_per_s(), s = U0 / L.U0_m_per_s();
  for (double& a : L.a_m_per_s2) a *= s;
  for (double& d : L.dv_m_per_s) d *= s;
  L.rebound_m_per_s = sc.rebound_velocity_m_per_s;
  std::ostringstream os;
  os << L.source << ", scaled x" << s << " to U0 (model rebound " << r.rebound_m_per_s
     << " m/s, peak force " << r.peak_force_N << " N, shell deflection " << r.max_shell_deflection_m
     << " m, Hertz approach " << r.max_hertz_approach_m << " m)";
  L.source = os.str();
  return L;
}

/// impact.model = hertz: the rounded bottom on the floor, the tube and its contents one mass.
ImpactLoading hertz_impact_from(const CavitationParams& p) {
  const Scene& sc = p.scene;
  const double v = sc.impact_speed_m_per_s(), e = p.impact.restitution_coefficient;
  HertzParams h;
  const double R = sc.tube_radius_m();
  h.mass_kg = p.impact.tube_mass_kg +
              p.liquid.density_kg_per_m3 * std::numbers::pi * R * R * sc.fill_height_m;
  h.radius_m = R + p.column.tube_wall_thickness_m;
  h.E1_Pa = p.column.tube_youngs_modulus_Pa;
  h.nu1 = p.column.tube_poisson_ratio;
  h.E2_Pa = p.impact.floor_youngs_modulus_Pa;
  h.nu2 = p.impact.floor_poisson_ratio;
  h.impact_speed_m_per_s = v;
  h.restitution = e > 0 ? e : sc.rebound_velocity_m_per_s / v;
  return hertz_loading(h);
}

}  // namespace

ImpactLoading impact_from(const CavitationParams& p) {
  const Scene& sc = p.scene;
  const std::string& model = p.impact.model;
  if (model == "pulse")
    return pulse_loading(p.impact.pulse_shape, p.impact.duration_s, sc.impact_speed_m_per_s(),
                         sc.rebound_velocity_m_per_s);
  if (model == "table") {
    ImpactLoading L = p.impact.table;
    L.impact_speed_m_per_s = sc.impact_speed_m_per_s();
    L.rebound_m_per_s = sc.rebound_velocity_m_per_s;
    return L;
  }
  if (model == "tube") return tube_impact_from(p);
  return hertz_impact_from(p);
}

ImpactLoading impact_from(const Case& c) {
  return impact_from(cavitation_params_from(c));
}

CavitationCheck cavitation_check(const CavitationParams& p, const ImpactLoading& L) {
  CavitationCheck k;
  k.U0_m_per_s = L.U0_m_per_s();
  k.impact_duration_s = L.duration_s;
  k.impact_acceleration_m_per_s2 = L.mean_acceleration_m_per_s2();
  k.peak_acceleration_m_per_s2 = L.peak_acceleration_m_per_s2();
  k.sound_speed_liquid_m_per_s = p.column.sound_speed_m_per_s;
  k.sound_speed_effective_m_per_s = effective_sound_speed(p);
  k.fill_height_m = p.scene.fill_height_m;
  k.density_kg_per_m3 = p.liquid.density_kg_per_m3;
  k.reference_pressure_Pa = p.column.reference_pressure_Pa;
  k.vapour_pressure_Pa = p.column.vapour_pressure_Pa;
  k.cavitation_number =
      cavitation_number(k.reference_pressure_Pa, k.vapour_pressure_Pa, k.density_kg_per_m3,
                        k.impact_acceleration_m_per_s2, k.fill_height_m);
  k.strouhal_number =
      strouhal_number(k.fill_height_m, k.sound_speed_effective_m_per_s, k.impact_duration_s);
  k.water_hammer_pressure_Pa = k.density_kg_per_m3 * k.sound_speed_effective_m_per_s * k.U0_m_per_s;
  k.cavitation_expected = k.cavitation_number < 1.0;
  k.impact_source = L.source;
  return k;
}

CavitationCheck cavitation_check(const CavitationParams& p) {
  return cavitation_check(p, impact_from(p));
}

CavitationCheck cavitation_check(const Case& c) {
  return cavitation_check(cavitation_params_from(c));
}

void write_summary(const CavitationCheck& k, Summary& s) {
  s.set("cavitation_number", k.cavitation_number);
  s.set("strouhal_number", k.strouhal_number);
  s.set("cavitation_expected", k.cavitation_expected);
  s.set("impact_acceleration_m_per_s2", k.impact_acceleration_m_per_s2);
  s.set("impact_peak_acceleration_m_per_s2", k.peak_acceleration_m_per_s2);
  s.set("impact_duration_s", k.impact_duration_s);
  s.set("U0_m_per_s", k.U0_m_per_s);
  s.set("sound_speed_effective_m_per_s", k.sound_speed_effective_m_per_s);
  s.set("water_hammer_pressure_Pa", k.water_hammer_pressure_Pa);
}

bool bubbles_included(const BubbleKeys& b, const CavitationCheck& k) {
  return b.include == "on" || (b.include == "auto" && k.cavitation_expected);
}

double tait_B_Pa(const CavitationParams& p) {
  const BubbleKeys& b = p.bubble;
  return b.tait_B_Pa > 0 ? b.tait_B_Pa
                         : p.liquid.density_kg_per_m3 * std::pow(p.column.sound_speed_m_per_s, 2) /
                                   b.tait_exponent -
                               p.column.reference_pressure_Pa;
}

std::vector<PhysicsItem> cavitation_physics(const CavitationParams& p) {
  const CavitationCheck k = cavitation_check(p);
  std::ostringstream a, b;
  a.precision(4);
  b.precision(4);
  a << "Ca = " << k.cavitation_number << " with a = U0/tau = " << k.impact_acceleration_m_per_s2
    << " m/s^2 (tau = " << k.impact_duration_s << " s, " << k.impact_source
    << "), St = " << k.strouhal_number;
  const std::string& inc = p.bubble.include;
  const bool on = bubbles_included(p.bubble, k);
  b << (k.cavitation_expected ? "Ca < 1: cavitation expected" : "Ca >= 1: no cavitation expected")
    << "; bubble.include = " << inc << (on ? "" : ", left out");
  if (on) {
    b << "; " << p.bubble.model_name;
    if (p.bubble.model == BubbleModel::Gilmore)
      b << " (Tait n = " << p.bubble.tait_exponent << ", B = " << tait_B_Pa(p) << " Pa)";
  }
  return {{"cavitation check (Pan et al. 2017; Kurihara et al. 2024)", true, a.str()},
          {"bubble dynamics of the nuclei at the bottom", on, b.str()}};
}

std::vector<PhysicsItem> cavitation_physics(const Case& c) {
  return cavitation_physics(cavitation_params_from(c));
}

void append_incompressible_check(const Case& c, std::vector<PhysicsItem>& items) {
  const CavitationParams p = cavitation_params_from(c);
  items.push_back(cavitation_physics(p).front());
  items.push_back({"compressibility / cavitation", false,
                   cavitation_check(p).cavitation_expected
                       ? "Ca < 1: cavitation expected, which this incompressible run kind leaves "
                         "out (see run kind liquid.cavitation)"
                       : "Ca >= 1: not needed"});
}

void write_check(RunContext& ctx) {
  write_summary(cavitation_check(ctx.cfg), ctx.summary);
}

}  // namespace fj::liquid::cavitation
