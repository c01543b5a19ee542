// focusjet granular/protocol: case keys (granular.meniscus, granular_jet.*) and the `granular.jet`
// run kind: the protocol of jet.hpp, its summary.json, CSV curves and HDF5/XDMF snapshots.
// Paper: Kobayashi, Pradipto & Tagawa, "Granular focused jet" (Eq. 2 for V_jet, Figs. 4-8).
#include "granular/protocol/module.hpp"

#include "granular/module.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iomanip>
#include <sstream>

#include "common/output.hpp"
#include "common/scene.hpp"
#include "granular/gas/module.hpp"
#include "granular/protocol/jet.hpp"
#include "granular/protocol/repose.hpp"
#include "granular/protocol/util.hpp"

namespace fj::granular::protocol {

namespace {

std::string resolve(const Case& c, const std::string& key) {
  const std::string v = c.str(key);
  if (v.empty()) return v;
  std::filesystem::path p(v);
  if (p.is_relative() && !c.file.empty()) p = c.file.parent_path() / p;
  return p.lexically_normal().string();
}

void validate(const Case& c) {
  if (!c.boolean("granular.energy_tracking"))
    throw c.error("granular.energy_tracking",
                  "false is for granular.particles runs: granular.jet always keeps the energy "
                  "bookkeeping (its dissipation buckets and energy-balance check need it)");
  if (c.real("granular_jet.vjet_window_start_s") + c.real("granular_jet.vjet_window_s") >
      c.real("granular_jet.measurement_time_s") * (1 + 1e-12))
    throw c.error("granular_jet.vjet_window_s",
                  "the V_jet window [start, start + window] ends after the measurement time " +
                      std::to_string(c.real("granular_jet.measurement_time_s")) +
                      " s; shorten the window or run longer");
  const double settle_mu = c.real("granular_jet.settle_friction");
  if (settle_mu < 0 && settle_mu != -1)
    throw c.error("granular_jet.settle_friction",
                  "a friction coefficient in [0, 10], or -1 for granular.friction throughout");
  const std::string pf = resolve(c, "granular_jet.packing_file");
  if (!pf.empty() && !std::filesystem::exists(pf))
    throw c.error("granular_jet.packing_file", "file not found: " + pf);
  const std::string ck = resolve(c, "granular_jet.from_checkpoint");
  if (!ck.empty() && !std::filesystem::exists(ck))
    throw c.error("granular_jet.from_checkpoint", "file not found: " + ck);
  if (!pf.empty() && !ck.empty())
    throw c.error("granular_jet.from_checkpoint", "give a packing file or a checkpoint, not both");
  if (!ck.empty()) {
    int done = 0;
    try {
      done = checkpoint_stages_done(ck);
    } catch (const RunRefused& e) {
      throw c.error("granular_jet.from_checkpoint", e.what());
    }
    if (done >= static_cast<int>(JetProtocol::stage_names().size()))
      throw c.error("granular_jet.from_checkpoint",
                    ck +
                        " was written after the impact stage (its bed has already been stopped); "
                        "allowed: a checkpoint of the settle, meniscus, relax or withdraw stage, "
                        "e.g. the prepared bed " +
                        prepared_checkpoint(fs::path(ck).parent_path().parent_path()).string());
  }
  // the step: a fraction of the Rayleigh time within the engine's stable limit
  const double frac = c.real("granular_jet.dt_rayleigh_fraction");
  const double fmax = c.real("granular.dt_max_rayleigh_fraction");
  if (frac > fmax * (1 + 1e-12) && !c.boolean("granular.force_dt"))
    throw c.error("granular_jet.dt_rayleigh_fraction",
                  format_number(frac) +
                      " T_R exceeds the stable limit granular.dt_max_rayleigh_fraction = " +
                      format_number(fmax) + ": allowed (0, " + format_number(fmax) +
                      "] (or set granular.force_dt = true)");
  if (c.real("granular_jet.sample_interval_s") > c.real("granular_jet.measurement_time_s"))
    throw c.error("granular_jet.sample_interval_s", "longer than the measurement time");
  for (double t : c.reals("granular_jet.slice_times_s"))
    if (t > c.real("granular_jet.measurement_time_s"))
      throw c.error("granular_jet.slice_times_s", "a slice time is after the measurement time");
  if (c.real("granular.particle_diameter_m") * 2 > c.real("granular_jet.tube_diameter_m"))
    throw c.error("granular.particle_diameter_m", "grains wider than the tube radius");
  if (pf.empty() && ck.empty()) {
    const double h = densest_bed_height_m(static_cast<int>(c.integer("granular.n_particles")),
                                          c.real("granular.particle_diameter_m"),
                                          c.real("granular_jet.tube_diameter_m"));
    // named at the key the case gives (the other one may be a default)
    const std::string key = c.where("granular_jet.tube_length_m").file.empty()
                                ? "granular.n_particles"
                                : "granular_jet.tube_length_m";
    if (h > c.real("granular_jet.tube_length_m"))
      throw c.error(key, std::to_string(c.integer("granular.n_particles")) +
                             " grains (granular.n_particles) fill the tube to at least " +
                             format_number(h) +
                             " m even at random close packing (0.64), above its rim at " +
                             format_number(c.real("granular_jet.tube_length_m")) +
                             " m (granular_jet.tube_length_m): raise it to > " + format_number(h) +
                             " m or use fewer grains");
  }
  if (!gas::gas_enabled(c) && !c.reals("granular_jet.gas_field_window_fractions").empty())
    throw c.error("granular_jet.gas_field_window_fractions",
                  "pore-pressure snapshots need the gas: set granular.gas = \"darcy\" or leave "
                  "the list empty");
  if (gas::gas_enabled(c)) {
    if (c.str("granular_jet.frame") != "tube")
      throw c.error("granular_jet.frame",
                    "granular.gas = \"darcy\" needs the tube frame (the gas grid is fixed to the "
                    "tube); allowed: tube");
    gas::validate_coupling(c, 0.5 * c.real("granular_jet.tube_diameter_m"),
                           c.real("granular_jet.tube_length_m"));
  }
}

std::vector<PhysicsItem> physics(const Case& c) {
  const bool flat = c.str("granular.meniscus") == "flat";
  const std::string coh = c.str("granular_jet.cohesion");
  return {
      {"Hertz-Mindlin contacts, restitution damping, Coulomb sliding", true,
       "LIGGGHTS conventions"},
      {"rolling friction " + c.str("granular_jet.rolling"), c.str("granular_jet.rolling") != "none",
       ""},
      {"cohesion " + coh, coh != "none",
       coh == "sjkr"  ? "energy density [J/m^3] in overlap (negligible at 1e-3)"
       : coh == "jkr" ? "JKR work of adhesion [J/m^2], neck survives to pull-off"
                      : "no cohesion"},
      {"settled packing from file", !c.str("granular_jet.packing_file").empty(),
       "else fill on a lattice and settle"},
      {"concave meniscus (" + c.str("granular_jet.meniscus_method") + ")", !flat,
       flat ? "flat surface: the cap is skipped" : "hemispherical cap of the tube's radius"},
      {"impulsive stop in the " + c.str("granular_jet.frame") + " frame", true,
       "U0 = sqrt(2 g H) + V'; gravity acts after the stop"},
      {"interstitial gas (isothermal ideal gas, Darcy, from the meniscus stage on)",
       gas::gas_enabled(c), "granular.gas = none: the dry DEM (the vacuum case)"},
      {"tube rebound, interstitial liquid", false, "rigid tube stopped instantly"},
  };
}

template <class F>
void csv(const fs::path& p, F&& body) {
  atomic_write(p, [&](std::ostream& os) {
    os << std::setprecision(10);
    body(os);
  });
}

/// summary.json of a jet run: every measured observable, <key>_missing_reason for the others.
void put_summary(RunContext& ctx, const JetConfig& cfg, const JetResults& r) {
  const double U0 = cfg.U0_m_per_s;
  auto& S = ctx.summary;
  S.set("U0_m_per_s", U0);
  // an observable that could not be measured: <key>_missing_reason instead of its value
  auto put_measured = [&](const std::string& key, double v) {
    if (std::isfinite(v)) S.set(key, v);
  };
  for (const auto& [key, why] : r.missing) {
    S.set(key + "_missing_reason", why);
    ctx.log.warn(key + " not measured: " + why);
  }
  if (r.missing.count("vjet_over_U0"))
    S.set("vjet_over_U0_matched_missing_reason", r.missing.at("vjet_over_U0"));
  put_measured("vjet_m_per_s", r.vjet_m_per_s);
  put_measured("vjet_over_U0", r.vjet_m_per_s / U0);
  put_measured("vjet_preimpact_frame_over_U0", (r.vjet_m_per_s + U0) / U0);
  S.set("vjet_window_s", cfg.vjet_window_s);
  put_measured("vjet_over_U0_matched", r.vjet_matched_m_per_s / U0);
  S.set("matched_window_s", r.matched_window_s);
  S.set("matched_window_t_U0_over_R", r.matched_window_s * U0 / (0.5 * cfg.tube_diameter_m));
  S.set("paper_window_s", cfg.paper_window_s);
  S.set("impact_time_s", cfg.impact_time_s());
  put_measured("vjet_late_slope_over_U0", r.vjet_slope_m_per_s / U0);
  double vmax = -1e300;
  for (double v : r.tip_vz_max_m_per_s) vmax = std::max(vmax, v);
  S.set("axial_max_upward_speed_over_U0", vmax / U0);
  put_measured("impulse_ratio_meniscus_over_bottom", r.impulse_ratio);
  S.set("impulse_window_s", cfg.impulse_window_s);
  put_measured("impulse_ratio_to_arrival_meniscus_over_bottom", r.impulse_ratio_to_arrival);
  put_measured("stress_wave_arrival_s", r.t_arrival_s);
  put_measured("stress_wave_speed_m_per_s", r.wave_speed_m_per_s);
  S.set("stress_wave_speed_chain_estimate_m_per_s", r.wave_speed_estimate_m_per_s);
  S.set("bed_mean_vz_end_over_U0", r.bed_mean_vz_end_m_per_s / U0);
  S.set("prestop_rms_speed_over_U0", r.prestop_rms_speed_m_per_s / U0);
  S.set("packing_fraction", r.packing_fraction);
  // (the process's peak over the grains it filled: those at the stop and those carved)
  const std::size_t filled = std::max<std::size_t>(1, r.n_particles + r.carved);
  S.set("peak_memory_per_grain_bytes", peak_resident_memory_bytes() / static_cast<double>(filled));
  put_measured("jet_width_over_d", r.jet_width_m / cfg.diameter_m);
  put_measured("jet_width_over_tube_diameter", r.jet_width_m / cfg.tube_diameter_m);
  S.set("jet_width_slab_grains", r.jet_width_slab_grains);
  if (r.crater_radius_m > 0)
    S.set("crater_roughness_d_over_Rc", cfg.diameter_m / r.crater_radius_m);
  S.set("packing_fraction_global", r.packing_fraction_global);
  S.set("n_particles", r.n_particles);
  S.set("carved_particles", r.carved);
  S.set("press_jammed", r.press_jammed);
  S.set("fill_height_m", r.fill_height_m);
  S.set("surface_height_axis_m", r.surface_axis_m);
  S.set("meniscus_contact_angle_deg", r.meniscus.contact_angle_deg);
  if (std::isfinite(r.meniscus.sphere_radius_m))
    S.set("meniscus_sphere_radius_m", r.meniscus.sphere_radius_m);
  S.set("meniscus_profile_bins", r.profile_bins);
  const Dissipation& dend = r.dissipated.back();
  S.set("dissipated_energy_fraction", dend.total() / r.impact_kinetic_J);
  S.set("impact_kinetic_energy_J", r.impact_kinetic_J);
  if (std::isfinite(r.energy_balance_residual)) {
    S.set("energy_balance_residual_fraction", r.energy_balance_residual);
    S.set("energy_balance_checked_until_s", r.energy_balance_until_s);
    // the dashpot buckets are exact for the scheme (contact.hpp, Dissipation); a residual left
    // is the first-order stiffness-change, Coulomb and geometry terms (docs/granular_jet.md,
    // "Energy balance")
    if (std::abs(r.energy_balance_residual) > 0.05)
      ctx.log.warn(
          "energy balance: the dissipation buckets differ from the loss of mechanical "
          "energy by " +
          std::to_string(100 * r.energy_balance_residual) +
          " % of the impact energy; the per-mechanism split is not reliable at this "
          "time step: lower granular_jet.dt_rayleigh_fraction (now " +
          std::to_string(cfg.dt_rayleigh_fraction) + ")");
  }
  auto put = [&](const std::string& phase, const Dissipation& d) {
    S.set("dissipated_" + phase + "_normal_damping_J", d.normal_damping);
    S.set("dissipated_" + phase + "_tangential_damping_J", d.tangential_damping);
    S.set("dissipated_" + phase + "_sliding_J", d.sliding);
    S.set("dissipated_" + phase + "_rolling_J", d.rolling);
    S.set("dissipated_" + phase + "_cohesion_J", d.cohesion);
    S.set("dissipated_" + phase + "_stiffness_change_J", d.stiffness_change);
  };
  put("total", dend);
  // dissipation split: force propagation (impact -> arrival) and jet (arrival -> end)
  if (std::isfinite(r.t_arrival_s)) {
    std::size_t ka = 0;
    while (ka + 1 < r.t_s.size() && r.t_s[ka] < r.t_arrival_s) ++ka;
    const Dissipation& da = r.dissipated[ka];
    put("propagation", da);
    put("jet", dend - da);
  } else {
    S.set("dissipated_propagation_missing_reason",
          "no stress-wave arrival at the meniscus: the split at it is undefined");
  }
  S.set("lost_particles", r.lost);
  S.set("time_steps", r.steps_total);
  S.set("impact_time_steps", r.impact_steps);
  for (const auto& st : r.stages) {
    S.set("stage_" + st.name + "_steps", st.steps);
    S.set("stage_" + st.name + "_ended_by", st.ended_by);
    S.set("stage_" + st.name + "_time_s", st.time_s);
  }
}

/// The CSV curves of a jet run (tip_trajectory.csv is written by JetProtocol::run).
void write_curves(RunContext& ctx, const JetConfig& cfg, const JetResults& r) {
  csv(ctx.path("force_profile.csv"), [&](std::ostream& os) {
    os << "# plane-averaged contact-force magnitude on horizontal slabs (Fig. 7)\n"
          "t_s,z_m,mean_force_N\n";
    for (std::size_t k = 0; k < r.t_s.size(); ++k)
      for (int s = 0; s < r.slabs.n; ++s)
        os << r.t_s[k] << ',' << r.slabs.centre(s) << ','
           << r.slab_force_N[k][static_cast<std::size_t>(s)] << '\n';
  });
  csv(ctx.path("impulse.csv"), [&](std::ostream& os) {
    os << "# impulse I(z) of the slab-averaged force (Fig. 8): impulse_N_s = integral of F(z,t) - "
          "F(z,0) over [t_a(z), t_a(z) + "
       << cfg.impulse_window_s
       << " s] (the front's passage; 0 where the front never arrived; slabs whose window is not "
          "covered by the measurement are left out); impulse_to_arrival_N_s = integral of F(z,t) "
          "from the stop to the arrival at the meniscus, t = "
       << r.t_arrival_s << " s\nz_m,arrival_s,impulse_N_s,impulse_to_arrival_N_s\n";
    for (int s = 0; s < r.slabs.n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      if (!std::isfinite(r.impulse_N_s[us])) continue;
      os << r.slabs.centre(s) << ',';
      if (std::isfinite(r.slab_arrival_s[us])) os << r.slab_arrival_s[us];
      os << ',' << r.impulse_N_s[us] << ',';
      if (std::isfinite(r.impulse_to_arrival_N_s[us])) os << r.impulse_to_arrival_N_s[us];
      os << '\n';
    }
  });
  csv(ctx.path("dissipation.csv"), [&](std::ostream& os) {
    os << "t_s,normal_damping_J,tangential_damping_J,sliding_J,rolling_J,cohesion_J,"
          "stiffness_change_J\n";
    for (std::size_t k = 0; k < r.t_s.size(); ++k) {
      const auto& d = r.dissipated[k];
      os << r.t_s[k] << ',' << d.normal_damping << ',' << d.tangential_damping << ',' << d.sliding
         << ',' << d.rolling << ',' << d.cohesion << ',' << d.stiffness_change << '\n';
    }
  });
}

/// The pore-pressure field at fractions of the matched window after the stop
/// (granular_jet.gas_field_window_fractions): gas_field_w<k>.csv, the gas state of the last
/// exchange at or before each time, listed in the summary with its time after the stop.
class GasFieldSnapshots {
 public:
  GasFieldSnapshots(const std::vector<double>& fractions, double window_s, RunContext& ctx)
      : ctx_(ctx) {
    for (double f : fractions) times_s_.push_back(f * window_s);
    std::sort(times_s_.begin(), times_s_.end());
  }
  /// After a DEM step: writes the snapshots whose time after the stop has come.
  void after_step(const gas::GasCoupling& g, const System& s, double t_stop_s) {
    if (!std::isfinite(t_stop_s)) return;  // before the stop
    const double after = s.t_s - t_stop_s;
    while (next_ < times_s_.size() && after >= times_s_[next_] - 0.5 * s.prm.dt_s) {
      const std::string file = "gas_field_w" + std::to_string(next_) + ".csv";
      g.write_field(ctx_.path(file));
      files_.push_back(file);
      written_s_.push_back(after);
      ++next_;
    }
  }
  void summarize(Summary& S) const {
    if (times_s_.empty()) return;
    std::vector<std::string> t;
    for (double x : written_s_) t.push_back(format_number(x, 9));
    S.set("gas_field_snapshot_files", files_);
    S.set("gas_field_snapshot_times_after_stop_s", t);
    if (next_ < times_s_.size())
      ctx_.log.warn(std::to_string(times_s_.size() - next_) +
                    " pore-pressure snapshots fall after the end of the run: not written");
  }

 private:
  RunContext& ctx_;
  std::vector<double> times_s_, written_s_;
  std::vector<std::string> files_;
  std::size_t next_ = 0;
};

void run(RunContext& ctx) {
  const Case& c = ctx.cfg;
  JetConfig cfg = jet_config_from(c);
  ctx.log.info(
      "granular jet: " + std::string(cfg.packing_file.empty() ? "fill " : "packing ") +
      (cfg.packing_file.empty() ? std::to_string(cfg.n_particles) + " grains" : cfg.packing_file) +
      ", meniscus " + cfg.meniscus + ", frame " + cfg.frame +
      ", U0 = " + std::to_string(cfg.U0_m_per_s) + " m/s, model hertz/mindlin/" + cfg.rolling +
      "/" + cfg.cohesion);
  JetProtocol proto(cfg, ctx.outdir, &ctx.log, &ctx.timers);
  std::unique_ptr<gas::GasCoupling> pore_gas;
  GasFieldSnapshots snapshots(c.reals("granular_jet.gas_field_window_fractions"),
                              cfg.matched_window_s(), ctx);
  if (gas::gas_enabled(c)) {
    pore_gas = std::make_unique<gas::GasCoupling>(
        gas::coupling_params(c, 0.5 * cfg.tube_diameter_m, cfg.tube_length_m));
    proto.step_hook = [&pore_gas, &snapshots, &proto](System& s) {
      pore_gas->after_step(s);
      snapshots.after_step(*pore_gas, s, proto.stop_time_s());
    };
    proto.step_hook_from = "meniscus";
    proto.external_work_J = [&pore_gas] { return pore_gas->work_J(); };
  }
  const JetResults r = proto.run();
  put_summary(ctx, cfg, r);
  if (pore_gas) {
    pore_gas->summarize(ctx.summary);
    snapshots.summarize(ctx.summary);
    ctx.summary.set("gas_work_since_stop_J", r.external_work_J);
    ctx.summary.set("gas_energy_taken_fraction", -r.external_work_J / r.impact_kinetic_J);
    pore_gas->write_field(ctx.path("gas_field.csv"));
    ctx.summary.set("gas_field_table", "gas_field.csv");
  }
  write_curves(ctx, cfg, r);
  const double U0 = cfg.U0_m_per_s;
  ctx.log.info(
      "V_jet/U0 = " + format_number(r.vjet_matched_m_per_s / U0) +
      " relative to the tube over the matched window " + format_number(r.matched_window_s) +
      " s (t U0 / R_T = " + format_number(r.matched_window_s * U0 / (0.5 * cfg.tube_diameter_m)) +
      ", the paper's " + format_number(cfg.paper_window_s) + " s in its tube)");
  ctx.log.info("V_jet/U0 = " + std::to_string(r.vjet_m_per_s / U0) + " relative to the tube, " +
               std::to_string((r.vjet_m_per_s + U0) / U0) + " in the pre-impact frame (window " +
               std::to_string(cfg.vjet_window_s) + " s); I_m/I_b = " +
               (std::isfinite(r.impulse_ratio) ? std::to_string(r.impulse_ratio) : "undefined") +
               " over the front's passage, " + std::to_string(r.impulse_ratio_to_arrival) +
               " to the arrival at the meniscus; phi = " + std::to_string(r.packing_fraction));
  // V_jet is what the run is for: without it the run is refused (every other output kept)
  if (r.missing.count("vjet_over_U0")) throw RunRefused(r.missing.at("vjet_over_U0"));
}

// ---------------------------------------------------------------- focusjet converge
// dt sweep of the impact: the preparation (settle, meniscus, relax, withdraw)
// runs once at the case's dt, or is the case's from_checkpoint; the impact stage then runs from
// that state at each granular_jet.converge_dt_fractions (as fractions of the Rayleigh time), and
// V_jet/U0 and I_m/I_b are compared with the finest level (no closed form), with the run time of
// each impact. Same bed, same start: the levels differ only by dt.
struct JetConvergeRow {
  double frac = 0, dt_s = 0, vjet = 0, imb = 0, residual = 0, dissipated = 0, run_s = 0;
  double err_vjet = 0, err_imb = 0;
};

/// Thrown by the on_stage callback to end the preparation run after its last stage.
struct PreparationDone {};

void converge(RunContext& ctx) {
  const Case& c = ctx.cfg;
  const JetConfig base = jet_config_from(c);
  std::vector<double> fr = c.reals("granular_jet.converge_dt_fractions");
  std::sort(fr.begin(), fr.end(), std::greater<>());
  if (fr.size() < 2)
    throw c.error("granular_jet.converge_dt_fractions", "needs at least two dt fractions");
  const double fmax = c.real("granular.dt_max_rayleigh_fraction");
  if (fr.front() > fmax * (1 + 1e-12) && !c.boolean("granular.force_dt"))
    throw c.error("granular_jet.converge_dt_fractions",
                  format_number(fr.front()) +
                      " T_R exceeds the stable limit granular.dt_max_rayleigh_"
                      "fraction = " +
                      format_number(fmax) + "; lower it or set granular.force_dt = true");
  std::string start = base.from_checkpoint;
  if (start.empty()) {
    ScopedTimer t(ctx.timers, "preparation");
    JetConfig pc = base;
    pc.write_checkpoints = true;
    const auto dir = ctx.path("preparation");
    JetProtocol proto(pc, dir, &ctx.log, &ctx.timers);
    proto.on_stage = [](const std::string& stage, const System&) {
      if (stage == "withdraw") throw PreparationDone{};
    };
    try {
      proto.run();
      throw RunRefused("focusjet converge: the preparation run ended without its withdraw stage");
    } catch (const PreparationDone&) {
    }
    start = prepared_checkpoint(dir).string();
    ctx.log.info("preparation done at dt = " + format_number(base.dt_rayleigh_fraction) +
                 " T_R; the impact levels start from " + start);
  }
  std::vector<JetConvergeRow> rows;
  Progress prog(ctx.log, "converge", static_cast<double>(fr.size()),
                static_cast<std::int64_t>(fr.size()));
  for (std::size_t k = 0; k < fr.size(); ++k) {
    ScopedTimer t(ctx.timers, "levels");
    JetConfig lc = base;
    lc.dt_rayleigh_fraction = fr[k];
    lc.from_checkpoint = start;
    lc.packing_file.clear();
    lc.write_checkpoints = false;
    lc.snapshot_interval_s = 0;
    JetProtocol proto(lc, ctx.path("dt_" + format_number(fr[k])), &ctx.log, &ctx.timers);
    const auto t0 = std::chrono::steady_clock::now();
    const JetResults r = proto.run();
    JetConvergeRow row;
    row.run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.frac = fr[k];
    row.dt_s = fr[k] * rayleigh_time_s(base.material, 0.5 * base.diameter_m);
    row.vjet = r.vjet_m_per_s / base.U0_m_per_s;
    row.imb = r.impulse_ratio;
    row.residual = r.energy_balance_residual;
    row.dissipated = r.dissipated.back().total() / r.impact_kinetic_J;
    rows.push_back(row);
    prog.update(static_cast<std::int64_t>(k + 1), static_cast<double>(k + 1));
  }
  prog.finish(static_cast<std::int64_t>(fr.size()), static_cast<double>(fr.size()));
  const JetConvergeRow& ref = rows.back();
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    rows[k].err_vjet = std::abs(rows[k].vjet - ref.vjet) / std::abs(ref.vjet);
    rows[k].err_imb = std::abs(rows[k].imb - ref.imb) / std::abs(ref.imb);
  }
  std::ostringstream csv, tab;
  csv << "dt_over_rayleigh_time,dt_s,vjet_over_U0,impulse_ratio_meniscus_over_bottom,"
         "err_vjet_rel,err_impulse_ratio_rel,energy_balance_residual_fraction,"
         "dissipated_energy_fraction,run_s\n";
  tab << "dt/T_R     dt [s]       V_jet/U0      I_m/I_b       |dV|/V      |dI|/I      "
         "residual    dissipated  run [s]\n";
  for (const auto& r : rows) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "%.6g,%.9e,%.9f,%.9f,%.6e,%.6e,%.6e,%.6e,%.6e\n", r.frac, r.dt_s,
                  r.vjet, r.imb, r.err_vjet, r.err_imb, r.residual, r.dissipated, r.run_s);
    csv << buf;
    std::snprintf(buf, sizeof buf,
                  "%-9.5g  %.4e   %-12.6f  %-12.6f  %.3e   %.3e   %+.3e  %.4f      %.2f\n", r.frac,
                  r.dt_s, r.vjet, r.imb, r.err_vjet, r.err_imb, r.residual, r.dissipated, r.run_s);
    tab << buf;
  }
  ctx.log.info("dt sweep of the impact against the finest dt (" + format_number(ref.frac) +
               " T_R): V_jet/U0 = " + format_number(ref.vjet, 8) +
               ", I_m/I_b = " + format_number(ref.imb, 8));
  ctx.log.info(tab.str());
  atomic_write(ctx.path("converge.csv"), csv.str());
  auto& S = ctx.summary;
  S.set("converge_table", "converge.csv");
  S.set("converge_reference",
        "the finest dt (" + format_number(ref.frac) + " T_R; no closed form)");
  S.set("reference_vjet_over_U0", ref.vjet);
  S.set("reference_impulse_ratio_meniscus_over_bottom", ref.imb);
  S.set("converge_start", start);
}

}  // namespace

JetConfig jet_config_from(const Case& c) {
  JetConfig j;
  j.n_particles = static_cast<int>(c.integer("granular.n_particles"));
  j.diameter_m = c.real("granular.particle_diameter_m");
  j.seed = static_cast<std::uint64_t>(c.integer("granular.seed"));
  j.material = material_from(c, "granular.", "glass");
  j.meniscus = c.str("granular.meniscus");
  const std::string g = "granular_jet.";
  j.rolling = c.str(g + "rolling");
  j.cohesion = c.str(g + "cohesion");
  j.cohesion_value = c.real(g + "cohesion_value");
  j.dt_rayleigh_fraction = c.real(g + "dt_rayleigh_fraction");
  j.tube_diameter_m = c.real(g + "tube_diameter_m");
  j.tube_length_m = c.real(g + "tube_length_m");
  const Scene sc = scene_from(c);
  j.gravity_m_per_s2 = sc.gravity_m_per_s2;
  j.U0_m_per_s = sc.U0_m_per_s();
  j.packing_file = resolve(c, g + "packing_file");
  j.packing_max_height_m = c.real(g + "packing_max_height_m");
  j.packing_scale = c.real(g + "packing_scale");
  j.lattice_spacing_d = c.real(g + "lattice_spacing_d");
  j.lattice_jitter_d = c.real(g + "lattice_jitter_d");
  j.settle_youngs_modulus_Pa = c.real(g + "settle_youngs_modulus_Pa");
  j.settle_friction = c.real(g + "settle_friction");
  j.handover_stages = static_cast<int>(c.integer(g + "handover_stages"));
  j.handover_stage_time_s = c.real(g + "handover_stage_time_s");
  j.settle_rms_speed_m_per_s = c.real(g + "settle_rms_speed_m_per_s");
  j.settle_min_time_s = c.real(g + "settle_min_time_s");
  j.settle_max_time_s = c.real(g + "settle_max_time_s");
  j.meniscus_method = c.str(g + "meniscus_method");
  j.cap_radius_over_RT = c.real(g + "cap_radius_over_RT");
  j.crater_contact_angle_deg = c.real(g + "crater_contact_angle_deg");
  j.press_speed_m_per_s = c.real(g + "press_speed_m_per_s");
  j.jam_overlap_fraction = c.real(g + "jam_overlap_fraction");
  j.cap_release = c.str(g + "cap_release");
  j.withdraw_speed_m_per_s = c.real(g + "withdraw_speed_m_per_s");
  j.stabilise_time_s = c.real(g + "stabilise_time_s");
  j.relax_rms_speed_over_U0 = c.real(g + "relax_rms_speed_over_U0");
  j.relax_min_time_s = c.real(g + "relax_min_time_s");
  j.relax_max_time_s = c.real(g + "relax_max_time_s");
  j.frame = c.str(g + "frame");
  j.reset_velocities_at_stop = c.boolean(g + "reset_velocities_at_stop");
  j.measurement_time_s = c.real(g + "measurement_time_s");
  j.vjet_window_s = c.real(g + "vjet_window_s");
  j.vjet_window_start_s = c.real(g + "vjet_window_start_s");
  j.paper_tube_diameter_m = sc.tube_inner_diameter_m;
  j.paper_window_s = c.real(g + "paper_window_s");
  j.tip.axis_radius_m = c.real(g + "tip_axis_radius_d") * j.diameter_m;
  j.tip.max_gap_m = c.real(g + "tip_max_gap_d") * j.diameter_m;
  j.tip.top_count = static_cast<int>(c.integer(g + "tip_top_count"));
  j.sample_interval_s = c.real(g + "sample_interval_s");
  j.early_sample_interval_s = c.real(g + "early_sample_interval_s");
  j.early_sampling_time_s = c.real(g + "early_sampling_time_s");
  j.slab_thickness_d = c.real(g + "slab_thickness_d");
  j.arrival_fraction = c.real(g + "arrival_fraction");
  j.impulse_window_s = c.real(g + "impulse_window_s");
  j.snapshot_interval_s = c.real(g + "snapshot_interval_s");
  j.slice_times_s = c.reals(g + "slice_times_s");
  j.check_every_steps = static_cast<int>(c.integer(g + "check_every_steps"));
  j.from_checkpoint = resolve(c, g + "from_checkpoint");
  j.write_checkpoints = c.boolean(g + "write_checkpoints");
  return j;
}

/// The particle-steps of a jet run: the stages before the stop (preparation) apart from the
/// impact (measurement), from jet_cost_estimate.
RunCost jet_run_cost(const Case& c) {
  RunCost cost;
  for (const StageCost& st : jet_cost_estimate(jet_config_from(c))) {
    if (st.stage == "impact") {
      cost.measure_particle_steps += st.particle_steps_max;
    } else {
      cost.prepare_particle_steps_lo += st.particle_steps_min;
      cost.prepare_particle_steps_hi += st.particle_steps_max;
    }
  }
  return cost;
}

void register_jet(Registry& r) {
  Schema& s = r.schema();
  s.string("granular.meniscus", std::string("hemisphere"), {"hemisphere", "flat"},
           "free surface before the impact: a hemispherical crater held by the cap, or flat");
  const std::string g = "granular_jet.";
  s.string(g + "rolling", std::string("epsd2"), {"none", "epsd2", "epsd"},
           "rolling friction model");
  s.string(g + "cohesion", std::string("sjkr"), {"none", "sjkr", "jkr"},
           "cohesion model: sjkr (value = energy density [J/m^3]) or jkr (value = work of "
           "adhesion W [J/m^2])");
  s.real(g + "cohesion_value", 1e-3, Range::nonnegative(),
         "the paper's cohesion value (Table I: 1e-3) [J/m^3 for sjkr, J/m^2 for jkr]");
  s.real(g + "dt_rayleigh_fraction", 0.2, Range::left_open(0.0, 1.0),
         "time step as a fraction of the Rayleigh time, at most granular.dt_max_rayleigh_fraction "
         "unless granular.force_dt [-]");
  s.real(g + "tube_diameter_m", 0.9e-3, Range::positive(),
         "inner diameter of the DEM tube D_T [m] (baseline: 20 d = 0.9 mm)");
  s.real(g + "tube_length_m", 6.533e-3, Range::positive(),
         "tube length L_T: the height of its open rim; grains above it fly free (a lattice fill "
         "taller than the tube settles in a sleeve that extends it) [m]");
  s.string(
      g + "packing_file", std::string(""), {},
      "settled packing (LAMMPS data file, .gz allowed; relative to the case file); empty: fill "
      "and settle granular.n_particles grains");
  s.real(g + "packing_max_height_m", 0.0, Range::nonnegative(),
         "packing file: keep the grains whose centre is below this height (0 = all): a shorter "
         "settled bed with a flat cut surface [m]");
  s.real(g + "packing_scale", 1.0, Range::positive(),
         "packing file: scale positions and diameters by this (the same packing for another "
         "grain size, e.g. 70/45) [-]");
  s.string(g + "from_checkpoint", std::string(""), {},
           "start from a stage checkpoint <run>/checkpoints/<stage>.restart (with its .json; the "
           "numbered <k>_<stage>.restart of older run directories too)");
  s.boolean(g + "write_checkpoints", true, "write a checkpoint after every stage");
  s.reals(g + "converge_dt_fractions", std::vector<double>{0.2, 0.1, 0.05}, Range::positive(), 0,
          "focusjet converge: the impact's dt as fractions of the Rayleigh time, one impact run "
          "each from the same prepared bed [-]");
  s.real(g + "lattice_spacing_d", 1.05, Range::closed(1.0, 3.0),
         "fill: lattice spacing [grain diameters]");
  s.real(g + "lattice_jitter_d", 0.02, Range::closed(0.0, 0.2),
         "fill: random horizontal jitter amplitude [grain diameters]");
  s.real(
      g + "settle_youngs_modulus_Pa", 0.0, Range::nonnegative(),
      "fill: Young's modulus while settling (0 = the material's; the baseline poured at 5e6) [Pa]");
  s.real(g + "settle_friction", -1.0, Range::closed(-1.0, 10.0),
         "fill: sliding friction of grains and walls while settling, then granular.friction "
         "(-1 = granular.friction throughout; 0 settles denser, rougher looser) [-]");
  s.integer(g + "handover_stages", 1, Range::closed(1, 50),
            "fill: the hand-over from settle_youngs_modulus_Pa to the material's modulus in this "
            "many geometric steps, each held handover_stage_time_s (1 = at once: the soft bed's "
            "overlaps then spring apart and the bed bounces, tapping itself denser) [-]");
  s.real(g + "handover_stage_time_s", 2e-4, Range::positive(),
         "fill: how long each intermediate modulus of the hand-over is held [s]");
  s.real(g + "settle_rms_speed_m_per_s", 2e-3, Range::nonnegative(),
         "settle ends when the rms grain speed is below this (0 = time only) [m/s]");
  s.real(g + "settle_min_time_s", 1e-3, Range::nonnegative(), "settle: minimum time [s]");
  s.real(g + "settle_max_time_s", 0.05, Range::positive(), "settle: time limit [s]");
  s.string(g + "meniscus_method", std::string("carve_hold"), {"carve_hold", "press"},
           "carve the crater and hold it with the cap, or press the cap (falls back to carving if "
           "it jams)");
  s.real(g + "cap_radius_over_RT", 0.98, Range::open(0.0, 1.0),
         "hemispherical cap radius / tube radius [-] (baseline cap.stl: 0.98)");
  s.real(g + "crater_contact_angle_deg", 0.0, Range::closed(0.0, 80.0),
         "carve_hold: 0 = the baseline hemisphere of cap_radius_over_RT R_T centred d/2 below the "
         "top; theta > 0 = a spherical crater of radius R_T/cos(theta) meeting the wall at the bed "
         "top at theta (the paper: ~30) [deg]");
  s.real(g + "press_speed_m_per_s", 0.05, Range::positive(), "press: cap speed [m/s]");
  s.real(g + "jam_overlap_fraction", 0.05, Range::positive(),
         "press: the cap jams when a grain overlaps it by more than this x r [-]");
  s.string(g + "cap_release", std::string("at_impact"), {"at_impact", "withdraw"},
           "remove the cap at the stop (baseline) or withdraw it slowly before");
  s.real(g + "withdraw_speed_m_per_s", 0.05, Range::positive(), "withdraw: cap speed [m/s]");
  s.real(g + "stabilise_time_s", 2e-4, Range::nonnegative(), "after withdrawal: wait [s]");
  s.real(g + "relax_rms_speed_over_U0", 5e-3, Range::closed(0.0, 1.0),
         "relax ends when the rms grain speed is below this x U0, so that every bed enters the "
         "impact in the same state (0 = at relax_max_time_s) [-]");
  s.real(g + "relax_min_time_s", 1e-4, Range::nonnegative(), "relax: minimum time [s]");
  s.real(g + "relax_max_time_s", 2e-3, Range::nonnegative(), "relax: time limit [s]");
  s.string(
      g + "frame", std::string("tube"), {"tube", "lab"},
      "impulsive stop: tube frame (grains get -U0) or pre-impact lab frame (walls move at +U0)");
  s.boolean(g + "reset_velocities_at_stop", false,
            "at the stop, set every grain to rest in the falling frame and zero its spin (drops "
            "the preparation's residual motion, as the LIGGGHTS deck)");
  s.real(g + "measurement_time_s", 10e-3, Range::positive(), "run time after the stop [s]");
  s.real(g + "vjet_window_s", 10e-3, Range::positive(),
         "Eq. 2 window dt: V_jet = tip displacement relative to the tube over dt [s]");
  s.real(g + "vjet_window_start_s", 0.0, Range::nonnegative(), "start of the V_jet window [s]");
  s.real(g + "paper_window_s", 10e-3, Range::positive(),
         "the paper's Eq. 2 window in the real tube (scene.tube_inner_diameter_m); the DEM tube's "
         "matched window, of the same t U0 / R_T, is this x tube_diameter_m / "
         "scene.tube_inner_diameter_m (vjet_over_U0_matched); the impact runs at least that long "
         "[s]");
  s.real(g + "tip_axis_radius_d", 3.0, Range::positive(),
         "tip: column radius about the axis [grain diameters]");
  s.real(g + "tip_max_gap_d", 2.0, Range::positive(),
         "tip: a vertical gap above this detaches ejecta [grain diameters]");
  s.integer(g + "tip_top_count", 5, Range::closed(1, 1000), "tip: grains averaged at the top");
  s.real(g + "sample_interval_s", 1e-5, Range::positive(), "observable sampling interval [s]");
  s.real(g + "early_sample_interval_s", 1e-7, Range::positive(),
         "sampling interval over the first early_sampling_time_s after the stop (the front's "
         "impulse I(z) needs ~0.1 us) [s]");
  s.real(g + "early_sampling_time_s", 3e-4, Range::nonnegative(),
         "duration of the early fine sampling after the stop (0 = none) [s]");
  s.real(g + "slab_thickness_d", 2.0, Range::positive(),
         "|F|(z,t) slab thickness [grain diameters]");
  s.real(g + "arrival_fraction", 0.1, Range::open(0.0, 1.0),
         "the stress front reaches a slab when the slab's force rise first exceeds this x its "
         "own peak rise, searched from the arrival at the slab below [-]");
  s.real(g + "impulse_window_s", 20e-6, Range::positive(),
         "I(z): each slab's force excess over its static load integrated for this long from the "
         "front's arrival at the slab (the passage of the front; Fig. 8) [s]");
  s.real(g + "snapshot_interval_s", 0.0, Range::nonnegative(),
         "HDF5/XDMF grain snapshots every this [s] (0 = none)");
  s.reals(g + "slice_times_s", std::vector<double>{}, Range::nonnegative(), 0,
          "times after the stop of the axial velocity slices (Fig. 5a) [s]");
  s.reals(g + "gas_field_window_fractions", std::vector<double>{}, Range::closed(0, 1), 0,
          "with granular.gas: the pore-pressure field written at these fractions of the matched "
          "window after the stop (gas_field_w<k>.csv; gas_field.csv is the end of the run) [-]");
  s.integer(g + "check_every_steps", 200, Range::closed(1, 1e9),
            "end criteria checked every this many steps");

  r.add(Runner{"granular.jet",
               "impact-induced granular jet in a tube (DEM): settle, meniscus, relax, withdraw, "
               "impulsive stop; V_jet, |F|(z,t), I_m/I_b, dissipation",
               validate, physics, run, converge, jet_run_cost});
}

void register_module(Registry& r) {
  register_jet(r);
  register_repose(r);
}

}  // namespace fj::granular::protocol
