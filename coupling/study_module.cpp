// focusjet coupling: the "comparison" run kind: its keys, its checks and its run (the pipeline of
// study.hpp: plan -> run -> gather -> fields).
#include <algorithm>
#include <sstream>

#include "common/parallel.hpp"
#include "coupling/study.hpp"

namespace fj::coupling {

namespace {

/// A point that maps to a grain count outside [50, comparison.dem_max_particles].
void check_grain_count(const Case& c, const StudyJob& j) {
  const std::int64_t nmax = c.integer("comparison.dem_max_particles");
  if (j.dem.n_particles > nmax) {
    std::ostringstream os;
    os << "L_G = " << j.pt.fill_height_m << " m with d = " << j.pt.particle_diameter_m
       << " m maps to N = " << j.dem.n_particles << " grains in the scaled tube, above "
       << "comparison.dem_max_particles = " << nmax
       << "; allowed: raise that key, or lower comparison.dem_tube_diameter_grains";
    throw c.error("comparison.fill_heights_m", os.str());
  }
  if (j.dem.n_particles < 50)
    throw c.error("comparison.fill_heights_m",
                  "L_G = " + std::to_string(j.pt.fill_height_m) + " m maps to only " +
                      std::to_string(j.dem.n_particles) +
                      " grains in the scaled tube; allowed: at least 50 (raise "
                      "comparison.dem_tube_diameter_grains or L_G)");
}

/// The run's own case, loaded and checked as `focusjet check` would.
void check_run_case(const Case& c, const Registry& reg, const StudyJob& j) {
  const std::string key = base_case_key(j.medium);
  try {
    const Case pc = load_case(j.case_file, to_set_arguments(j.overrides), *c.schema);
    if (pc.str("run.kind") != base_case_kind(j.medium))
      throw c.error(key, "'" + j.case_file.string() + "' has run.kind = \"" + pc.str("run.kind") +
                             "\"; allowed: \"" + base_case_kind(j.medium) + "\"");
    const Runner* r = reg.find(pc.str("run.kind"));
    if (r && r->validate) r->validate(pc);
  } catch (const CaseError& e) {
    throw c.error(key, "run " + j.name + ": " + e.what());
  }
}

void check_subset(const Case& c, const char* key) {
  const auto& d = c.reals("comparison.drop_heights_m");
  for (double H : c.reals(key))
    if (std::find(d.begin(), d.end(), H) == d.end())
      throw c.error(key, "H = " + std::to_string(H) +
                             " m is not in comparison.drop_heights_m; allowed: a subset of it");
}

/// Refuses a study whose runs would be refused: base cases of the wrong kind, a point that maps
/// to too many or too few grains, any run's case that its own run kind refuses.
void validate_comparison(const Case& c, const Registry& reg) {
  if (c.str("comparison.liquid_case").empty() && c.str("comparison.granular_case").empty() &&
      c.str("comparison.field_case").empty())
    throw c.error("comparison.liquid_case",
                  "a comparison needs at least one of comparison.liquid_case, "
                  "comparison.field_case, comparison.granular_case");
  for (const char* k : {"comparison.fill_heights_m", "comparison.drop_heights_m",
                        "comparison.particle_diameters_m"})
    if (c.reals(k).empty()) throw c.error(k, "needs at least one value");
  check_subset(c, "comparison.liquid_drop_heights_m");
  check_subset(c, "comparison.cavitation_drop_heights_m");
  for (const auto& j : plan_study(c, "/nonexistent", true)) {
    if (j.medium == Medium::granular_flat) continue;  // the case of its curved twin, validated
    if (j.medium == Medium::granular || j.medium == Medium::granular_sequence)
      check_grain_count(c, j);
    check_run_case(c, reg, j);
  }
}

void run_comparison(RunContext& ctx, const Registry& reg) {
  const Case& c = ctx.cfg;
  const auto jobs = plan_study(c, ctx.outdir);
  fs::create_directories(ctx.path("runs"));
  const int threads = c.integer("comparison.threads_per_run") > 0
                          ? static_cast<int>(c.integer("comparison.threads_per_run"))
                          : ctx.threads;
  ctx.log.info("comparison: " + std::to_string(jobs.size()) + " runs on " +
               std::to_string(par::size()) + " rank(s), " + std::to_string(threads) +
               " thread(s) each");
  std::vector<double> expected_s;
  for (const auto& j : jobs) expected_s.push_back(job_seconds(c, reg, j, threads).first);
  BatchCounts n;
  const auto res = run_study(jobs, expected_s, threads, ctx, n);
  if (par::rank() != 0) return;  // rank 0 gathers and writes
  {
    ScopedTimer t(ctx.timers, "gather");
    gather_study(c, jobs, res, ctx);
    compare_fields(c, jobs, res, ctx);
  }
  ctx.summary.set("comparison_runs_total", jobs.size());
  ctx.summary.set("comparison_runs_reused", n.reused);
  ctx.summary.set("comparison_runs_run", n.ran);
  ctx.summary.set("comparison_runs_failed", n.failed);
  ctx.summary.set("comparison_runs_incomplete", n.incomplete);  // results, reported as such
  ctx.log.info("comparison: " + std::to_string(jobs.size()) + " runs (" + std::to_string(n.reused) +
               " reused, " + std::to_string(n.ran) + " run, " + std::to_string(n.failed) +
               " failed) -> " + ctx.path("comparison.csv").string());
  if (n.failed)
    throw RunRefused(std::to_string(n.failed) + " comparison runs failed; rerun to retry them");
}

std::vector<PhysicsItem> comparison_physics(const Case& c) {
  std::vector<PhysicsItem> items;
  items.push_back({"liquid jet (" + c.str("comparison.liquid_case") + ")",
                   !c.str("comparison.liquid_case").empty(), "see its own `focusjet check`"});
  items.push_back(
      {"liquid jet with cavitation (" + c.str("comparison.liquid_cavitation_case") + ")",
       !c.str("comparison.liquid_cavitation_case").empty(),
       "the cavitating bottom history as a piston"});
  items.push_back({"image sequences (Figs. 2 and 4)",
                   !c.reals("comparison.sequence_fill_heights_m").empty() &&
                       !c.reals("comparison.sequence_drop_heights_m").empty(),
                   "comparison.sequence_*"});
  items.push_back({"pressure-impulse field (" + c.str("comparison.field_case") + ")",
                   !c.str("comparison.field_case").empty(), "Fig. 5 comparison"});
  items.push_back({"granular jet (" + c.str("comparison.granular_case") + ")",
                   !c.str("comparison.granular_case").empty(),
                   "scaled tube of comparison.dem_tube_diameter_grains grains"});
  items.push_back(
      {"granular jet with the pore gas, same packings",
       !c.str("comparison.granular_case").empty() && c.boolean("comparison.gas_reference"),
       "comparison.gas_reference: granular.gas = darcy, the scaled tube's viscosity"});
  return items;
}

void declare_grid_keys(Schema& s) {
  s.reals("comparison.fill_heights_m", std::vector<double>{0.025, 0.040, 0.060}, Range::positive(),
          0, "L_G values, measured at the wall in the real tube [m]");
  s.reals("comparison.drop_heights_m", std::vector<double>{0.030}, Range::nonnegative(), 0,
          "H values [m]; U0 = sqrt(2 g H) + scene.rebound_velocity_m_per_s");
  s.reals("comparison.liquid_drop_heights_m", std::vector<double>{}, Range::nonnegative(), 0,
          "the drop heights (among comparison.drop_heights_m) of the impulsive liquid runs [m]; "
          "empty: all");
  s.reals("comparison.cavitation_drop_heights_m", std::vector<double>{}, Range::nonnegative(), 0,
          "the drop heights (among comparison.drop_heights_m) of the cavitating liquid runs [m]; "
          "empty: those of comparison.liquid_drop_heights_m. Where no impulsive run is planned "
          "at the same point, the cavitating run carries its own incompressible twin");
  s.reals("comparison.particle_diameters_m", std::vector<double>{45e-6}, Range::positive(), 0,
          "grain diameters d of the DEM runs [m] (paper: 45 and 70 um)");
  s.integer("comparison.repeats", 1, Range::closed(1, 100),
            "DEM repeats per point on different random packings (seeds; paper: 5)");
  s.integer("comparison.seed0", 1, Range::closed(0, 9.0e18), "granular.seed of repeat 0");
  s.reals("comparison.contact_angles_deg", std::vector<double>{0.0, 30.0, 60.0},
          Range::closed(0, 90), 0,
          "contact angles of the liquid jet runs against theta (focusjet figures; 0 = the "
          "hemisphere, 90 = flat) at the middle L_G and first H [deg]; empty: none");
  s.reals("comparison.granular_fill_heights_m", std::vector<double>{}, Range::positive(), 0,
          "the fill heights (among comparison.fill_heights_m) of the DEM runs [m]; empty: all");
  s.reals("comparison.flat_fill_heights_m", std::vector<double>{}, Range::positive(), 0,
          "L_G of the flat-surface reference runs (among comparison.fill_heights_m; every seed, "
          "first H) [m]; empty: the first L_G");
}

void declare_case_keys(Schema& s) {
  s.string("comparison.liquid_case", "", {},
           "base liquid.jet case (relative to this file or the working dir; empty: none)");
  s.string("comparison.field_case", "", {},
           "base liquid.pressure_impulse case for the velocity field after the stop (empty: none)");
  s.string("comparison.granular_case", "", {}, "base granular.jet case (empty: none)");
  s.string("comparison.liquid_cavitation_case", "", {},
           "base liquid.jet case with jet.bottom_forcing = \"cavitation\" (cases/liquid/"
           "jet_cavitation.toml), run at the cavitation drop heights (empty: none)");
  auto conv = std::make_shared<Schema>(true);
  conv->string("name", std::nullopt, {}, "its directory under the figures output");
  conv->string("case", std::nullopt, {}, "the case (relative to this file) that `converge` runs");
  s.table_array("comparison.converge", conv,
                "[[comparison.converge]] name = ..., case = ...: the convergence studies behind "
                "the error-against-run-time figure (focusjet figures)");
  auto conv_set = std::make_shared<Schema>(true);
  conv_set->string("name", std::nullopt, {}, "the [[comparison.converge]] entry it applies to");
  conv_set->string("key", std::nullopt, {}, "case key of that study's case");
  conv_set->string("value", std::nullopt, {}, "its value, as on the command line of --set");
  s.table_array("comparison.converge_set", conv_set,
                "[[comparison.converge_set]] name = ..., key = ..., value = ...: overrides of a "
                "convergence study");
  auto set = std::make_shared<Schema>(true);
  set->string("medium", std::nullopt,
              {"liquid", "liquid_cavitation", "field", "granular", "granular_gas"},
              "which base case");
  set->string("key", std::nullopt, {}, "case key of that base case");
  set->string("value", std::nullopt, {}, "its value, as on the command line of --set");
  s.table_array("comparison.set", set,
                "[[comparison.set]] medium = ..., key = ..., value = ...: extra overrides");
}

void declare_sequence_keys(Schema& s) {
  s.reals("comparison.sequence_fill_heights_m", std::vector<double>{}, Range::positive(), 0,
          "L_G of the image sequences of Figs. 2 and 4 (paper: 25 and 100 mm) [m]; empty: none");
  s.reals("comparison.sequence_drop_heights_m", std::vector<double>{}, Range::nonnegative(), 0,
          "H of the image sequences (paper: 30 and 110 mm) [m]");
  s.reals("comparison.sequence_times_s",
          std::vector<double>{-3e-3, 0.0, 3e-3, 9e-3, 15e-3, 21e-3, 27e-3}, Range::closed(-1, 1), 0,
          "frame times of the sequences after the stop (paper: -3, 0, 3, 9, 15, 21, 27 ms; "
          "before the stop: the prepared state at rest in the falling tube) [s]");
  s.real("comparison.sequence_liquid_end_time_s", 0.0, Range::closed(-1, 1),
         "end of the liquid sequence runs [s]: 0 = the last sequence time, < 0 = no liquid "
         "sequences; frames after it are marked as beyond the run");
  s.real("comparison.sequence_granular_end_time_s", 0.0, Range::closed(-1, 1),
         "end of the granular sequence runs [s]: 0 = the last sequence time, < 0 = no granular "
         "sequences; frames after it are marked as beyond the run");
}

void declare_dem_and_field_keys(Schema& s) {
  s.real("comparison.dem_tube_diameter_grains", 20.0, Range::closed(4, 400),
         "DEM tube diameter D_dem in grain diameters (paper and anchor scene: 20) [-]");
  s.real("comparison.dem_packing_fraction", 0.574, Range::open(0.3, 0.74),
         "packing fraction that turns the scaled L_G into a grain count N [-]");
  s.integer("comparison.dem_max_particles", 100000, Range::closed(50, 1e8),
            "largest N a point may map to (refused above) [-]");
  s.real("comparison.field_time_s", 2e-4, Range::positive(),
         "time after the stop of the DEM snapshot compared with the pressure impulse [s]");
  s.real("comparison.field_kernel_width_d", 1.5, Range::closed(0.5, 5),
         "coarse-graining Gaussian width in grain diameters [-]");
  s.real("comparison.field_band_over_R", 1.0, Range::positive(),
         "field comparison: depth band below the liquid's free surface [tube radii]");
  s.boolean("comparison.reuse_packing", true,
            "DEM: prepare one packing (settle, meniscus, relax) per L_G, d and repeat at the first "
            "drop height and start the other drop heights from its stage checkpoint (the impact "
            "is the only stage that depends on H)");
  s.boolean("comparison.flat_reference", true,
            "DEM: also run a flat surface (granular.meniscus = flat) from the settled packing of "
            "the points of comparison.flat_fill_heights_m (the paper: a flat surface gives no "
            "jet)");
  s.boolean("comparison.gas_reference", false,
            "DEM: also run every curved granular point with the pore gas (granular.gas = darcy, "
            "granular.gas_viscosity_scale = tube_ratio against the real tube), from the "
            "prepared packing of its dry twin (medium granular_gas; docs/gas.md)");
  s.reals("comparison.gas_field_window_fractions", std::vector<double>{0.02, 0.25, 1.0},
          Range::closed(0, 1), 0,
          "the gas runs' pore-pressure snapshots at these fractions of the matched window "
          "(granular_jet.gas_field_window_fractions) [-]");
  s.integer("comparison.threads_per_run", 0, Range::closed(0, 4096),
            "OpenMP threads of each run (0 = the study's --threads)");
  s.real("comparison.estimate_particle_steps_per_s", 4.0e6, Range::positive(),
         "DEM throughput per thread behind the study's printed time estimate "
         "(bench/granular: 4e6 to 1e7 on one core) [particle-steps/s]");
  s.real("comparison.estimate_liquid_run_s", 10.0, Range::positive(),
         "run time of one liquid jet run over 10 ms behind the printed time estimate [s]");
}

}  // namespace

void register_study(Registry& r) {
  Schema& s = r.schema();
  declare_grid_keys(s);
  declare_case_keys(s);
  declare_sequence_keys(s);
  declare_dem_and_field_keys(s);
  Runner run;
  run.kind = "comparison";
  run.doc =
      "one scene, both media: liquid jet, pressure-impulse field and granular jet side by "
      "side (resumable; MPI distributes the runs)";
  run.validate = [&r](const Case& c) { validate_comparison(c, r); };
  run.physics = comparison_physics;
  run.run = [&r](RunContext& ctx) { run_comparison(ctx, r); };
  r.add(std::move(run));
}

}  // namespace fj::coupling
