// focusjet granular gas module: case keys and the Terzaghi verification run kind (see
// terzaghi.hpp for the problem, pore_pressure.hpp for the solver, drag.hpp for the permeability).
#include "granular/gas/module.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/error.hpp"
#include "granular/gas/drag.hpp"
#include "granular/gas/terzaghi.hpp"

namespace fj::granular::gas {

namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

void gas_keys(Schema& s) {
  s.real("granular.gas_viscosity_Pa_s", 1.81e-5, Range::positive(),
         "dynamic viscosity mu of the pore gas [Pa s] (air at 20 C: 1.81e-5)");
  s.real("granular.gas_ambient_pressure_Pa", 101325.0, Range::positive(),
         "ambient pressure p0 of the gas [Pa]: the initial pore pressure and the open top's");
  s.real("granular.gas_density_kg_per_m3", 1.204, Range::positive(),
         "gas density at p0 [kg/m^3] (isothermal ideal gas: rho = rho0 p / p0; enters the "
         "inertial terms of the drag law)");
  s.integer("granular.gas_cells_radial", 4, Range::closed(1, 100000),
            "gas grid: cells across the radius [-]");
  s.integer("granular.gas_cells_axial", 40, Range::closed(1, 1000000),
            "gas grid: cells along the axis [-]");
  s.integer("granular.gas_max_picard", 3, Range::closed(1, 100),
            "gas step: at most this many linearised solves (Picard iterations) [-]");
  s.real("granular.gas_picard_tol", 1e-9, Range::positive(),
         "gas step: Picard iterations stop when the pressure changes by less than this "
         "fraction of p0 [-]");
  s.string("granular.gas", "none", {"none", "darcy"},
           "interstitial gas of the bed: none (dry DEM, the vacuum case) or darcy (isothermal "
           "ideal gas, Darcy flow in the pores, coupled from the meniscus stage on; docs/gas.md)");
  s.integer("granular.gas_coupling_steps", 100, Range::closed(1, 1e9),
            "DEM steps per gas step (the coupling interval) [-]");
  s.real("granular.gas_grid_height_m", 0.0, Range::nonnegative(),
         "height of the gas grid above the tube bottom [m]; 0 = twice the tube length (the "
         "tube and the space above it)");
  s.string("granular.gas_viscosity_scale", "none", {"none", "tube_ratio"},
           "coupled gas: tube_ratio multiplies the viscosity by the real tube's diameter over the "
           "DEM tube's (granular.gas_real_tube_diameter_m / granular_jet.tube_diameter_m), which "
           "keeps the drainage number R U0 / D and the drag number tau U0 / R of the real tube "
           "(docs/gas.md); none: the viscosity as given");
  s.real("granular.gas_real_tube_diameter_m", 0.0, Range::nonnegative(),
         "the real tube's inner diameter the tube_ratio scale derives from [m]; 0 = "
         "scene.tube_inner_diameter_m");
  s.real("granular.gas_porosity_floor", 0.2, Range::open(0.0, 1.0),
         "a deposited porosity below this is raised to it and counted [-]");
  s.real("granular.gas_terzaghi_bed_height_m", 0.05, Range::positive(),
         "granular.gas_terzaghi: height L of the fixed bed [m]");
  s.real("granular.gas_terzaghi_porosity", 0.45, Range::open(0.0, 1.0),
         "granular.gas_terzaghi: uniform porosity eps of the bed [-]");
  s.real("granular.gas_terzaghi_pressure_step_Pa", 10.1325, Range::any(),
         "granular.gas_terzaghi: pressure step dp at the open top, 0 < |dp| <= 1e-3 p0 (the "
         "linearised solution) [Pa]");
  s.reals("granular.gas_terzaghi_time_factors", std::vector<double>{0.05, 0.1, 0.2, 0.5, 1.0},
          Range::positive(), 0,
          "granular.gas_terzaghi: output at these time factors T = c t / L^2, each a multiple "
          "of granular.gas_terzaghi_dt_time_factor [-]");
  s.real("granular.gas_terzaghi_dt_time_factor", 1e-3, Range::positive(),
         "granular.gas_terzaghi: the gas step as a time factor c dt / L^2 [-]");
  s.reals("granular.gas_terzaghi_converge_cells", std::vector<double>{10, 20, 40, 80},
          Range::closed(1, 1e6), 0,
          "focusjet converge (granular.gas_terzaghi): axial cell counts of the grid study [-]");
  s.reals("granular.gas_terzaghi_converge_dt_time_factors",
          std::vector<double>{8e-3, 4e-3, 2e-3, 1e-3}, Range::positive(), 0,
          "focusjet converge (granular.gas_terzaghi): step time factors of the step study [-]");
}

/// The Terzaghi setup of a case (permeability from the drag law at the grain diameter).
TerzaghiSetup terzaghi_setup(const Case& c) {
  TerzaghiSetup s;
  s.bed_height_m = c.real("granular.gas_terzaghi_bed_height_m");
  s.radius_m = 0.5 * c.real("scene.tube_inner_diameter_m");
  s.porosity = c.real("granular.gas_terzaghi_porosity");
  s.viscosity_Pa_s = c.real("granular.gas_viscosity_Pa_s");
  s.initial_pressure_Pa = c.real("granular.gas_ambient_pressure_Pa");
  s.pressure_step_Pa = c.real("granular.gas_terzaghi_pressure_step_Pa");
  s.permeability_m2 =
      permeability_m2(s.porosity, c.real("granular.particle_diameter_m"),
                      c.real("granular.gas_density_kg_per_m3"), s.viscosity_Pa_s, 0.0);
  s.nr = static_cast<int>(c.integer("granular.gas_cells_radial"));
  s.nz = static_cast<int>(c.integer("granular.gas_cells_axial"));
  s.dt_time_factor = c.real("granular.gas_terzaghi_dt_time_factor");
  s.time_factors = c.reals("granular.gas_terzaghi_time_factors");
  s.max_picard = static_cast<int>(c.integer("granular.gas_max_picard"));
  s.picard_tol = c.real("granular.gas_picard_tol");
  return s;
}

/// Refuses a cell smaller than a grain (Darcy's continuum is undefined below the grain).
void check_cell_size(const Case& c, const std::string& key, double length_m, std::int64_t cells) {
  const double d = c.real("granular.particle_diameter_m");
  if (length_m / static_cast<double>(cells) < d)
    throw c.error(key, "a gas cell of " + num(length_m / static_cast<double>(cells)) +
                           " m is smaller than a grain (granular.particle_diameter_m = " + num(d) +
                           " m); allowed: 1 to " + num(std::floor(length_m / d)) + " cells");
}

void validate_terzaghi(const Case& c) {
  const double p0 = c.real("granular.gas_ambient_pressure_Pa");
  const double dp = c.real("granular.gas_terzaghi_pressure_step_Pa");
  if (!(dp != 0 && std::abs(dp) <= 1e-3 * p0))
    throw c.error("granular.gas_terzaghi_pressure_step_Pa",
                  "allowed: 0 < |dp| <= 1e-3 x granular.gas_ambient_pressure_Pa = " +
                      num(1e-3 * p0) + " Pa (the linearised solution)");
  check_cell_size(c, "granular.gas_cells_axial", c.real("granular.gas_terzaghi_bed_height_m"),
                  c.integer("granular.gas_cells_axial"));
  check_cell_size(c, "granular.gas_cells_radial", 0.5 * c.real("scene.tube_inner_diameter_m"),
                  c.integer("granular.gas_cells_radial"));
  const double dT = c.real("granular.gas_terzaghi_dt_time_factor");
  for (double T : c.reals("granular.gas_terzaghi_time_factors")) {
    const double n = T / dT;
    if (std::abs(n - std::round(n)) > 1e-6 * std::max(1.0, n))
      throw c.error("granular.gas_terzaghi_time_factors",
                    num(T) + " is not a multiple of granular.gas_terzaghi_dt_time_factor = " +
                        num(dT) + "; allowed: multiples of it");
  }
}

void write_profiles(RunContext& ctx, const TerzaghiResult& r) {
  std::ostringstream csv;
  csv << "t_s,z_m,p_Pa,p_terzaghi_Pa\n";
  char b[160];
  for (const auto& pr : r.profiles)
    for (std::size_t k = 0; k < pr.z_m.size(); ++k) {
      std::snprintf(b, sizeof b, "%.10e,%.10e,%.12e,%.12e\n", pr.t_s, pr.z_m[k], pr.p_Pa[k],
                    pr.p_exact_Pa[k]);
      csv << b;
    }
  atomic_write(ctx.path("pore_pressure.csv"), csv.str());
}

void run_terzaghi_case(RunContext& ctx) {
  const TerzaghiSetup s = terzaghi_setup(ctx.cfg);
  const double c = s.consolidation_coefficient();
  ctx.log.info("Terzaghi: L = " + num(s.bed_height_m) + " m, eps = " + num(s.porosity) + ", k = " +
               num(s.permeability_m2) + " m^2, c = " + num(c) + " m^2/s, " + std::to_string(s.nr) +
               " x " + std::to_string(s.nz) + " cells, dt = " + num(s.dt_time_factor) + " L^2/c");
  TerzaghiResult r;
  {
    ScopedTimer t(ctx.timers, "gas");
    r = run_terzaghi(s);
  }
  write_profiles(ctx, r);
  auto& S = ctx.summary;
  S.set("consolidation_coefficient_m2_per_s", c);
  S.set("bed_height_m", s.bed_height_m);
  S.set("pressure_step_Pa", s.pressure_step_Pa);
  S.set("initial_pressure_Pa", s.initial_pressure_Pa);
  S.set("porosity", s.porosity);
  S.set("permeability_m2", s.permeability_m2);
  S.set("drainage_time_s", s.bed_height_m * s.bed_height_m / c);
  S.set("gas_step_s", s.dt_time_factor * s.bed_height_m * s.bed_height_m / c);
  S.set("cells_radial", s.nr);
  S.set("cells_axial", s.nz);
  S.set("steps", static_cast<std::int64_t>(r.steps));
  S.set("gas_solves", static_cast<std::int64_t>(r.solves));
  S.set("error_max_rel", r.err_max_rel);
  S.set("error_rms_rel", r.err_rms_rel);
  S.set("mass_balance_error_rel", r.mass_balance_rel);
  double spread = 0;
  for (const auto& pr : r.profiles) {
    spread = std::max(spread, pr.radial_spread_Pa);
    ctx.log.info("T = " + num(pr.time_factor) + ": max |p - p_Terzaghi| / dp = " +
                 num(pr.err_max_rel) + ", rms " + num(pr.err_rms_rel));
  }
  S.set("radial_spread_Pa", spread);
  S.set("pore_pressure_table", "pore_pressure.csv");
}

}  // namespace

bool gas_enabled(const Case& c) {
  return c.str("granular.gas") == "darcy";
}

void validate_coupling(const Case& c, double tube_radius_m, double tube_length_m) {
  const double h = c.real("granular.gas_grid_height_m");
  if (h > 0 && h < tube_length_m)
    throw c.error("granular.gas_grid_height_m",
                  "the gas grid (" + num(h) + " m) does not cover the tube (length " +
                      num(tube_length_m) +
                      " m); allowed: 0 (twice the tube) or >= " + num(tube_length_m) + " m");
  check_cell_size(c, "granular.gas_cells_radial", tube_radius_m,
                  c.integer("granular.gas_cells_radial"));
  check_cell_size(c, "granular.gas_cells_axial", h > 0 ? h : 2 * tube_length_m,
                  c.integer("granular.gas_cells_axial"));
}

CouplingParams coupling_params(const Case& c, double tube_radius_m, double tube_length_m) {
  CouplingParams p;
  const double h = c.real("granular.gas_grid_height_m");
  p.grid = AxiGrid(static_cast<int>(c.integer("granular.gas_cells_radial")),
                   static_cast<int>(c.integer("granular.gas_cells_axial")), tube_radius_m, 0.0,
                   h > 0 ? h : 2 * tube_length_m);
  p.exchange.grain_diameter_m = c.real("granular.particle_diameter_m");
  p.viscosity_factor = 1;
  if (c.str("granular.gas_viscosity_scale") == "tube_ratio") {
    const double real = c.real("granular.gas_real_tube_diameter_m") > 0
                            ? c.real("granular.gas_real_tube_diameter_m")
                            : c.real("scene.tube_inner_diameter_m");
    p.viscosity_factor = real / (2 * tube_radius_m);
  }
  p.exchange.gas.viscosity_Pa_s = c.real("granular.gas_viscosity_Pa_s") * p.viscosity_factor;
  p.exchange.gas.ambient_pressure_Pa = c.real("granular.gas_ambient_pressure_Pa");
  p.exchange.gas.density_kg_per_m3 = c.real("granular.gas_density_kg_per_m3");
  p.exchange.min_porosity = c.real("granular.gas_porosity_floor");
  p.pressure.viscosity_Pa_s = p.exchange.gas.viscosity_Pa_s;
  p.pressure.top_pressure_Pa = p.exchange.gas.ambient_pressure_Pa;
  p.pressure.max_picard = static_cast<int>(c.integer("granular.gas_max_picard"));
  p.pressure.picard_tol = c.real("granular.gas_picard_tol");
  p.interval_steps = static_cast<int>(c.integer("granular.gas_coupling_steps"));
  return p;
}

void register_module(Registry& r) {
  gas_keys(r.schema());
  Runner run;
  run.kind = "granular.gas_terzaghi";
  run.doc = "pore-gas verification: Terzaghi consolidation of a fixed bed after a pressure step";
  run.validate = validate_terzaghi;
  run.physics = [](const Case&) {
    std::vector<PhysicsItem> v;
    v.push_back({"isothermal ideal pore gas, Darcy flow (backward Euler, CHOLMOD)", true, ""});
    v.push_back({"grains", false, "a fixed bed of uniform porosity (no DEM)"});
    v.push_back({"permeability from the Gidaspow drag law at zero slip", true, ""});
    return v;
  };
  run.run = run_terzaghi_case;
  r.add(std::move(run));
  // the granular run kinds without the coupled gas refuse it rather than leave it out
  for (const char* kind :
       {"granular.particles", "granular.angle_of_repose", "granular.gas_terzaghi"})
    r.add_preflight(kind, [kind](const Case& c) {
      if (gas_enabled(c))
        throw c.error("granular.gas", std::string("run kind ") + kind +
                                          " has no coupled gas; allowed here: none (the gas "
                                          "couples to granular.jet)");
    });
}

}  // namespace fj::granular::gas
