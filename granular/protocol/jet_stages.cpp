// focusjet granular/protocol: the jet protocol's system, checkpoints and preparation stages
// (settle, meniscus, relax, withdraw); see jet_impl.hpp and jet.hpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

#include "common/error.hpp"
#include "granular/mesh/lammps_data.hpp"
#include "granular/protocol/jet_impl.hpp"
#include "granular/protocol/lattice_fill.hpp"
#include "granular/protocol/util.hpp"
#include "granular/walls.hpp"

namespace fj::granular::protocol {

namespace {

using json = nlohmann::json;

json to_json(const MotionSchedule& s) {
  json a = json::array();
  for (const auto& g : s.segments)
    a.push_back({g.t_start_s, g.offset_m.x, g.offset_m.y, g.offset_m.z, g.velocity_m_per_s.x,
                 g.velocity_m_per_s.y, g.velocity_m_per_s.z, g.enabled});
  return a;
}
void from_json_sched(const json& a, MotionSchedule& s) {
  s.segments.clear();
  for (const auto& g : a)
    s.segments.push_back({g[0].get<double>(),
                          {g[1].get<double>(), g[2].get<double>(), g[3].get<double>()},
                          {g[4].get<double>(), g[5].get<double>(), g[6].get<double>()},
                          g[7].get<bool>()});
}

/// Refuses a fill that cannot settle below the rim even at random close packing.
void check_fits_below_rim(const JetConfig& C) {
  const double h = densest_bed_height_m(C.n_particles, C.diameter_m, C.tube_diameter_m);
  if (h > C.tube_length_m)
    throw RunRefused(std::to_string(C.n_particles) + " grains of " + format_number(C.diameter_m) +
                     " m fill the tube to at least " + format_number(h) +
                     " m even at random close packing (0.64), above its rim at " +
                     format_number(C.tube_length_m) + " m (granular_jet.tube_length_m): raise it");
}

}  // namespace

JetProtocol::Impl::Impl(JetConfig c, std::filesystem::path out, Log* lg, Timers* tm)
    : cfg(std::move(c)), outdir(std::move(out)), log(lg), timers(tm) {
  R_T = 0.5 * cfg.tube_diameter_m;
  r = 0.5 * cfg.diameter_m;
  Rc = cfg.cap_radius_over_RT * R_T;
  cap_sched->set(0, {0, 0, 0}, {}, false);
}

// ------------------------------------------------------------------ the driver's steps

void JetProtocol::Impl::start() {
  std::filesystem::create_directories(outdir);
  if (!cfg.from_checkpoint.empty()) restore(cfg.from_checkpoint);
}

void JetProtocol::Impl::stage(const std::string& name, Stage body) {
  const auto& names = stage_names();
  const auto k = std::find(names.begin(), names.end(), name) - names.begin() + 1;
  if (stages_done >= k) return;  // done before the checkpoint this run started from
  running = k;
  records.push_back((this->*body)());
  ++stages_done;
  checkpoint(*sys, records.back());  // its sidecar holds every record, this stage's too
  if (on_stage) on_stage(records.back().name, *sys);
}

void JetProtocol::Impl::restore(const std::string& restart) {
  const json j = read_checkpoint_sidecar(restart);
  if (j["stages_done"].get<int>() >= static_cast<int>(stage_names().size()))
    throw RunRefused(
        "checkpoint " + restart +
        " was written after the impact stage: its bed has already been stopped, and a second "
        "impact would start from the grains in flight; start from the prepared bed " +
        prepared_checkpoint(std::filesystem::path(restart).parent_path().parent_path()).string() +
        " (granular_jet.from_checkpoint)");
  if (j["model"] != model() || j["diameter_m"].get<double>() != cfg.diameter_m ||
      j["youngs_modulus_Pa"].get<double>() != cfg.material.youngs_modulus_Pa)
    throw RunRefused("checkpoint " + restart +
                     " was written with another contact model, grain diameter or modulus");
  if (j["meniscus"] != cfg.meniscus && j["stages_done"].get<int>() > 1)
    throw RunRefused("checkpoint " + restart +
                     " was prepared with meniscus = " + j["meniscus"].get<std::string>());
  stages_done = j["stages_done"];
  z_top_m = j["z_top_m"];
  carved = j["carved"];
  press_jammed = j["press_jammed"];
  cap_centre_z = j["cap_centre_z"];
  if (j.contains("cap_radius_m")) Rc = j["cap_radius_m"];
  from_json_sched(j["tube_schedule"], *tube_sched);
  from_json_sched(j["cap_schedule"], *cap_sched);
  for (const auto& rj : j["records"]) {
    StageRecord rec;
    rec.name = rj[0];
    rec.ended_by = std::string("restored:") + rj[1].get<std::string>();
    rec.steps = rj[2];
    rec.time_s = rj[3];
    rec.rms_speed_m_per_s = rj[4];
    records.push_back(rec);
  }
  // a checkpoint taken after settling is independent of the meniscus: a flat run may start from
  // a settle checkpoint of a hemisphere case and vice versa
  sys = make_system(0);
  sys->load(restart);
  if (sys->prm.dt_s != sys->loaded_dt_s()) {
    // another step than the checkpoint's (focusjet converge): the clock t = steps dt must not
    // run backwards, or the walls' schedules (the cap's removal at the stop, the tube's motion
    // in the lab frame) would replay; restart it at a step count whose time is not earlier
    // than the checkpoint's, as transfer() does
    sys->set_clock(static_cast<std::int64_t>(std::ceil(sys->t_s / sys->prm.dt_s)));
  }
  sync_wall_time(*sys);
  sys->init();
  info("restarted from " + restart + " after stage " +
       stage_names()[static_cast<std::size_t>(stages_done - 1)] +
       " (t = " + format_number(sys->t_s) + " s, " + std::to_string(sys->p.size()) + " grains)");
}

// ------------------------------------------------------------------ settle

StageRecord JetProtocol::Impl::settle() {
  return cfg.packing_file.empty() ? fill_and_settle() : load_packing();
}

/// The settled packing of cfg.packing_file (scaled, cut at packing_max_height_m).
StageRecord JetProtocol::Impl::load_packing() {
  const JetConfig& C = cfg;
  ScopedTimerOpt t(timers, "read packing");
  const mesh::Packing pk = mesh::read_lammps_data(C.packing_file);
  sys = make_system(0);
  const double sc = C.packing_scale;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pk.size(); ++i) {
    if (std::abs(sc * pk.diameter_m[i] - C.diameter_m) > 1e-9 * C.diameter_m)
      throw RunRefused("packing " + C.packing_file + " has grains of diameter " +
                       format_number(sc * pk.diameter_m[i]) + " m (scale " + format_number(sc) +
                       "), the case says " + format_number(C.diameter_m) +
                       " m (granular.particle_diameter_m)");
    const Vec3 x = sc * pk.position_m[i];
    if (C.packing_max_height_m > 0 && x.z >= C.packing_max_height_m) continue;
    if (std::hypot(x.x, x.y) > R_T - 0.9 * r)  // an overlap with the wall above 0.1 r
      throw RunRefused("packing " + C.packing_file + ": grain " + std::to_string(pk.id[i]) +
                       " (scaled by " + format_number(sc) + ") lies outside the tube of diameter " +
                       format_number(C.tube_diameter_m) + " m (granular_jet.tube_diameter_m)");
    // velocities scale with sqrt(scale) under gravity (Froude); they are ~1e-3 U0 anyway
    sys->add_particle(static_cast<std::uint64_t>(pk.id[i]), x,
                      std::sqrt(sc) * pk.velocity_m_per_s[i], pk.omega_rad_per_s[i] / std::sqrt(sc),
                      0.5 * sc * pk.diameter_m[i], 0);
    ++kept;
  }
  if (kept == 0)
    throw RunRefused("no grain of " + C.packing_file + " lies below packing_max_height_m = " +
                     format_number(C.packing_max_height_m) + " m");
  check_below_rim(*sys, "packing " + C.packing_file);
  sys->init();
  StageRecord rec;
  rec.name = "settle";
  rec.ended_by = "loaded";
  rec.rms_speed_m_per_s = rms_speed(*sys);
  info("settle: read " + std::to_string(pk.size()) + " grains from " + C.packing_file + ", kept " +
       std::to_string(kept) + " (cut at " + format_number(C.packing_max_height_m) + " m, scale " +
       format_number(sc) + ")" + " (rms speed " + format_number(rec.rms_speed_m_per_s) + " m/s)");
  return rec;
}

/// n_particles grains on the jittered lattice, settled under gravity (at the soft modulus if
/// one is given, then handed to the real one); ends by the rms criterion or the time limit.
StageRecord JetProtocol::Impl::fill_and_settle() {
  const JetConfig& C = cfg;
  // jittered square lattice, layer by layer, inside R_T - r - jitter
  const double a = C.lattice_spacing_d * C.diameter_m, jit = C.lattice_jitter_d * C.diameter_m;
  const LatticeFill fill =
      lattice_fill(C.n_particles, R_T - r - jit - 1e-3 * r, a, jit, r + jit + 1e-3 * r, C.seed);
  if (fill.per_layer == 0)
    throw RunRefused("tube of diameter " + format_number(C.tube_diameter_m) +
                     " m is too narrow for grains of " + format_number(C.diameter_m) + " m");
  check_fits_below_rim(C);
  fill_top_m = fill.top_centre_m;
  sleeve = true;  // the lattice may stand above the rim until it has settled
  sys = make_system(C.settle_youngs_modulus_Pa, C.settle_friction);
  for (std::size_t n = 0; n < fill.x_m.size(); ++n)
    sys->add_particle(static_cast<std::uint64_t>(n + 1), fill.x_m[n], {}, {}, r, 0);
  sys->init();
  info("settle: " + std::to_string(C.n_particles) + " grains on a lattice of " +
       std::to_string(fill.per_layer) + " per layer (" + format_number(fill.top_centre_m) +
       " m tall), dt = " + format_number(sys->prm.dt_s) + " s" +
       (C.settle_youngs_modulus_Pa > 0
            ? " (soft E = " + format_number(C.settle_youngs_modulus_Pa) + " Pa)"
            : std::string()) +
       (C.settle_friction >= 0 ? " (friction " + format_number(C.settle_friction) + ")"
                               : std::string()));
  StageRecord rec = run_steps(*sys, "settle", C.settle_min_time_s, C.settle_max_time_s,
                              C.settle_rms_speed_m_per_s);
  sleeve = false;  // the tube ends at its rim from now on
  tube_wall->set_rim_height_m(C.tube_length_m);
  check_below_rim(*sys, "the settled bed");
  const bool soft =
      C.settle_youngs_modulus_Pa > 0 && C.settle_youngs_modulus_Pa != C.material.youngs_modulus_Pa;
  const bool other_friction = C.settle_friction >= 0 && C.settle_friction != C.material.friction;
  if (soft)
    hand_over_to_the_material(rec);
  else if (other_friction)
    sys = transfer(*sys, 0, nullptr);
  return rec;
}

/// The settled bed from the settling modulus (and friction) to the material's: at once, or
/// through handover_stages - 1 intermediate moduli E_soft (E / E_soft)^(k / K), each held for
/// handover_stage_time_s, so that the soft overlaps relax as the bed stiffens; the steps count
/// towards the settle stage.
void JetProtocol::Impl::hand_over_to_the_material(StageRecord& settle) {
  const JetConfig& C = cfg;
  const int K = C.handover_stages;
  const double E0 = C.settle_youngs_modulus_Pa, E1 = C.material.youngs_modulus_Pa;
  for (int k = 1; k < K; ++k) {
    const double E = E0 * std::pow(E1 / E0, static_cast<double>(k) / K);
    sys = transfer(*sys, E, nullptr, C.settle_friction);
    const StageRecord held =
        run_steps(*sys, "settle hand-over", C.handover_stage_time_s, C.handover_stage_time_s, 0);
    settle.steps += held.steps;
    settle.time_s += held.time_s;
    settle.wall_s += held.wall_s;
    settle.rms_speed_m_per_s = held.rms_speed_m_per_s;
  }
  sys = transfer(*sys, 0, nullptr);
}

// ------------------------------------------------------------------ meniscus

/// The concave surface (skipped when flat): the crater carved and held by the cap, or the cap
/// pressed in (carved instead if it jams).
StageRecord JetProtocol::Impl::meniscus() {
  const JetConfig& C = cfg;
  StageRecord rec;
  rec.name = "meniscus";
  z_top_m = bed_top(*sys);
  if (C.meniscus == "flat") {
    rec.ended_by = "skipped";
    return rec;
  }
  // as in.jet.liggghts: centre d/2 below the top centre (hemisphere of R_c); with a crater
  // contact angle theta > 0, a sphere of R_s = R_T / cos(theta) meeting the wall at the bed top
  double zc = z_top_m - r;
  if (C.crater_contact_angle_deg > 0) {
    Rc = R_T / std::cos(C.crater_contact_angle_deg * kPi / 180.0);
    zc = z_top_m + r + std::sqrt(Rc * Rc - R_T * R_T);
    sys->walls[kWallCap] = std::make_unique<ScheduledWall>(
        std::make_unique<HemisphereCap>(Vec3{0, 0, 0}, Rc, 1), cap_sched);
  }
  const bool carve = C.meniscus_method == "carve_hold" || !press_cap(zc, rec);
  if (carve) carve_crater(zc, rec);
  return rec;
}

bool JetProtocol::Impl::press_cap(double zc, StageRecord& rec) {
  const JetConfig& C = cfg;
  // press: cap pole starts one grain above the top, moves down until its equator is at zc
  const double t0 = sys->t_s;
  const double start = z_top_m + r + Rc + 0.5 * r;
  cap_sched->set(t0, {0, 0, start}, {0, 0, -C.press_speed_m_per_s}, true);
  const double travel = start - zc;
  const double t_press = travel / C.press_speed_m_per_s;
  double worst = 0;
  rec = run_steps(*sys, "meniscus", t_press, t_press, 0, [&](std::int64_t k) {
    if (k % C.check_every_steps != 0) return true;
    worst = cap_overlap(*sys);
    return worst <= C.jam_overlap_fraction * r;
  });
  if (rec.ended_by == "hook") {
    press_jammed = true;
    const double pole = cap_sched->offset(sys->t_s).z - Rc;
    const double depth = (z_top_m + r) - pole;
    info("meniscus: the pressed cap JAMMED at a depth of " +
         format_number(depth / C.diameter_m, 3) + " d below the bed top (a grain overlap of " +
         format_number(worst / r, 3) + " r > the limit " + format_number(C.jam_overlap_fraction) +
         " r; the cap-wall gap is " + format_number((R_T - Rc) / C.diameter_m, 3) +
         " d): carving the crater instead");
    return false;
  }
  cap_sched->change(sys->t_s, {}, true);
  cap_centre_z = zc;
  return true;
}

void JetProtocol::Impl::carve_crater(double zc, StageRecord& rec) {
  const double rad = Rc + r;
  std::vector<bool> keep(sys->p.size(), true);
  std::size_t n_cut = 0;
  for (std::size_t i = 0; i < sys->p.size(); ++i)
    if (norm(sys->p.x_m[i] - Vec3{0, 0, zc}) < rad) {
      keep[i] = false;
      ++n_cut;
    }
  carved = n_cut;
  cap_sched->set(sys->t_s, {0, 0, zc}, {}, true);
  cap_centre_z = zc;
  sys = transfer(*sys, 0, &keep);
  info("meniscus: carved " + std::to_string(n_cut) + " grains within " +
       format_number(rad / cfg.diameter_m, 3) + " d of z = " + format_number(zc) +
       " m; the cap (radius " + format_number(Rc / R_T, 3) + " R_T) holds the crater");
  if (rec.ended_by.empty())
    rec.ended_by = "carved";
  else
    rec.ended_by += "+carved";
}

// ------------------------------------------------------------------ relax, withdraw

/// Every bed enters the impact in the same state: the relax stage ends when the rms grain speed
/// falls below relax_rms_speed_over_U0 x U0 (after relax_min_time_s).
StageRecord JetProtocol::Impl::relax() {
  const JetConfig& C = cfg;
  const double thr = C.relax_rms_speed_over_U0 * C.U0_m_per_s;
  StageRecord rec = run_steps(*sys, "relax", C.relax_min_time_s, C.relax_max_time_s, thr);
  if (thr > 0 && rec.ended_by != "criterion")
    info("warning: the relax stage reached its time limit granular_jet.relax_max_time_s = " +
         format_number(C.relax_max_time_s) + " s at an rms grain speed of " +
         format_number(rec.rms_speed_m_per_s / C.U0_m_per_s) + " U0, above its criterion " +
         format_number(C.relax_rms_speed_over_U0) + " U0 (granular_jet.relax_rms_speed_over_U0)");
  return rec;
}

/// cap_release = "withdraw": the cap rises until clear, then the bed stabilises; else skipped.
StageRecord JetProtocol::Impl::withdraw() {
  const JetConfig& C = cfg;
  StageRecord rec;
  rec.name = "withdraw";
  if (C.meniscus == "flat" || C.cap_release == "at_impact") {
    rec.ended_by = "skipped";
    return rec;
  }
  const double t0 = sys->t_s;
  cap_sched->change(t0, {0, 0, C.withdraw_speed_m_per_s}, true);
  const double lift = Rc + 2 * r;
  const double tw = lift / C.withdraw_speed_m_per_s;
  rec = run_steps(*sys, "withdraw", tw, tw, 0);
  cap_sched->change(sys->t_s, {}, false);
  StageRecord st = run_steps(*sys, "stabilise", C.stabilise_time_s, C.stabilise_time_s, 0);
  rec.steps += st.steps;
  rec.time_s += st.time_s;
  rec.wall_s += st.wall_s;
  rec.rms_speed_m_per_s = st.rms_speed_m_per_s;
  return rec;
}

// ------------------------------------------------------------------ the system

Material JetProtocol::Impl::grain_material(double E, double friction) const {
  Material m = cfg.material;
  m.name = "glass";
  if (E > 0) m.youngs_modulus_Pa = E;
  if (friction >= 0) m.friction = friction;
  m.work_of_adhesion_J_per_m2 = cfg.cohesion == "jkr" ? cfg.cohesion_value : 0.0;
  m.cohesion_energy_density_J_per_m3 = cfg.cohesion == "sjkr" ? cfg.cohesion_value : 0.0;
  return m;
}

std::unique_ptr<System> JetProtocol::Impl::make_system(double E, double friction) {
  const Material m = grain_material(E, friction);
  SystemParams prm;
  prm.dt_s = cfg.dt_rayleigh_fraction * rayleigh_time_s(m, r);
  prm.gravity_m_per_s2 = {0, 0, -cfg.gravity_m_per_s2};
  prm.model = model();
  // the leak detector's box: the tube open at the top, grains in free flight above its rim for
  // the whole impact stage at up to 20 U0 (in the lab frame the tube itself rises at U0)
  prm.domain_check = true;
  const double T = cfg.impact_time_s();
  const double lab_margin = cfg.frame == "lab" ? cfg.U0_m_per_s * T * 1.5 : 0.0;
  const double flight = 20 * cfg.U0_m_per_s * T + cfg.tube_diameter_m;
  const double side = R_T + 2 * r + flight;
  prm.domain_min_m = {-side, -side, -4 * r};
  prm.domain_max_m = {side, side,
                      std::max(cfg.tube_length_m, fill_top_m + r) + lab_margin + flight};
  auto s = std::make_unique<System>(prm);
  s->add_material(m);  // 0: grains
  s->add_material(m);  // 1: walls (the baseline gives the walls the grains' material)
  auto tube = std::make_unique<OpenTubeWall>(
      R_T, sleeve ? std::numeric_limits<double>::infinity() : cfg.tube_length_m, 1);
  tube_wall = tube.get();
  s->add_wall(std::make_unique<ScheduledWall>(std::move(tube), tube_sched));
  s->add_wall(std::make_unique<ScheduledWall>(
      std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{}, 1), tube_sched));
  s->add_wall(std::make_unique<ScheduledWall>(std::make_unique<HemisphereCap>(Vec3{0, 0, 0}, Rc, 1),
                                              cap_sched));
  s->timers = timers;
  return s;
}

void JetProtocol::Impl::sync_wall_time(System& s) const {
  for (auto& w : s.walls)
    if (auto* sw = dynamic_cast<ScheduledWall*>(w.get())) sw->set_time(s.t_s);
}

std::unique_ptr<System> JetProtocol::Impl::transfer(const System& old, double E,
                                                    const std::vector<bool>* keep,
                                                    double friction) {
  auto s = make_system(E, friction);
  for (std::size_t i = 0; i < old.p.size(); ++i) {
    if (old.p.lost[i] || (keep && !(*keep)[i])) continue;
    s->add_particle(old.p.id[i], old.p.x_m[i], old.p.v_m_per_s[i], old.p.w_rad_s[i], old.p.r_m[i],
                    0);
  }
  s->continue_counters_of(old);
  // a different step (soft settle -> real modulus): restart the clock of the new system at a
  // step count whose time is not earlier than the old one
  s->set_clock(std::abs(s->prm.dt_s - old.prm.dt_s) > 0
                   ? static_cast<std::int64_t>(std::ceil(old.t_s / s->prm.dt_s))
                   : old.steps());
  sync_wall_time(*s);
  s->init();
  return s;
}

JetProtocol::Impl::json JetProtocol::Impl::state_json() const {
  json j;
  j["stages_done"] = stages_done;
  j["z_top_m"] = z_top_m;
  j["carved"] = carved;
  j["press_jammed"] = press_jammed;
  j["cap_centre_z"] = cap_centre_z;
  j["cap_radius_m"] = Rc;
  j["tube_schedule"] = to_json(*tube_sched);
  j["cap_schedule"] = to_json(*cap_sched);
  j["model"] = model();
  j["diameter_m"] = cfg.diameter_m;
  j["youngs_modulus_Pa"] = cfg.material.youngs_modulus_Pa;
  j["meniscus"] = cfg.meniscus;
  json st = json::array();
  for (const auto& rec : records)
    st.push_back({rec.name, rec.ended_by, rec.steps, rec.time_s, rec.rms_speed_m_per_s});
  j["records"] = st;
  return j;
}

void JetProtocol::Impl::checkpoint(const System& s, StageRecord& rec) {
  if (!cfg.write_checkpoints) return;
  ScopedTimerOpt t(timers, "checkpoint");
  const auto dir = outdir / "checkpoints";
  std::filesystem::create_directories(dir);
  const auto f = dir / stage_checkpoint_name(rec.name);
  s.save(f);
  auto sidecar = f;
  sidecar.replace_extension(".json");
  atomic_write(sidecar, state_json().dump(1));
  rec.checkpoint = f;
}

StageRecord JetProtocol::Impl::run_steps(System& s, const std::string& name, double min_time,
                                         double max_time, double rms_thr,
                                         const std::function<bool(std::int64_t)>& hook) {
  StageRecord rec;
  rec.name = name;
  const auto w0 = std::chrono::steady_clock::now();
  const std::int64_t n_max = static_cast<std::int64_t>(std::ceil(max_time / s.prm.dt_s));
  const std::int64_t n_min = static_cast<std::int64_t>(std::ceil(min_time / s.prm.dt_s));
  std::unique_ptr<Progress> prog;
  if (log) prog = std::make_unique<Progress>(*log, name, max_time, n_max);
  std::int64_t k = 0;
  rec.ended_by = "time";
  ScopedTimerOpt timer(timers, ("stage " + name).c_str());
  for (; k < n_max; ++k) {
    if (hook && !hook(k)) {
      rec.ended_by = "hook";
      break;
    }
    if (rms_thr > 0 && k >= n_min && k % cfg.check_every_steps == 0 && rms_speed(s) < rms_thr) {
      rec.ended_by = "criterion";
      break;
    }
    s.step();
    after_step(s);
    if (prog) prog->update(k + 1, static_cast<double>(k + 1) * s.prm.dt_s);
  }
  if (prog) prog->finish(k, static_cast<double>(k) * s.prm.dt_s);
  rec.steps = k;
  rec.time_s = static_cast<double>(k) * s.prm.dt_s;
  rec.rms_speed_m_per_s = rms_speed(s);
  rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  info("stage " + name + ": " + std::to_string(k) + " steps, " + format_number(rec.time_s * 1e3) +
       " ms, ended by " + rec.ended_by + ", rms speed " + format_number(rec.rms_speed_m_per_s) +
       " m/s, " + format_number(rec.wall_s, 3) + " s wall");
  return rec;
}

double JetProtocol::Impl::bed_top(const System& s) const {
  return surface_height_median(s.p.x_m, s.p.r_m, s.p.lost, cfg.diameter_m, R_T) - r;
}

void JetProtocol::Impl::check_below_rim(const System& s, const std::string& what) const {
  double zmax = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (!s.p.lost[i]) zmax = std::max(zmax, s.p.x_m[i].z);
  if (zmax > cfg.tube_length_m)
    throw RunRefused(what + " reaches z = " + format_number(zmax) +
                     " m (a grain centre), above the tube's open rim at " +
                     format_number(cfg.tube_length_m) +
                     " m (granular_jet.tube_length_m): raise it");
}

double JetProtocol::Impl::cap_overlap(const System& s) const {
  const Wall& w = *s.walls[kWallCap];
  double mx = 0;
  std::vector<WallHit> hits;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (s.p.lost[i]) continue;
    hits.clear();
    w.contacts(s.p.x_m[i], s.p.r_m[i], 0.0, hits);
    for (const auto& h : hits) mx = std::max(mx, h.overlap_m);
  }
  return mx;
}

}  // namespace fj::granular::protocol
