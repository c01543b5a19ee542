// focusjet granular/protocol: the granular jet protocol (see jet.hpp).
#include "granular/protocol/jet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "granular/mesh/lammps_data.hpp"
#include "granular/protocol/util.hpp"
#include "granular/walls.hpp"

namespace fj::dem::protocol {

namespace {

using json = nlohmann::json;

constexpr int kWallCap = 2;  // (the walls: 0 tube, 1 bottom plane, 2 cap)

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

}  // namespace

const std::vector<std::string>& JetProtocol::stage_names() {
  static const std::vector<std::string> n = {"settle", "meniscus", "relax", "withdraw", "impact"};
  return n;
}

struct JetProtocol::Impl {
  JetConfig cfg;
  std::filesystem::path outdir;
  Log* log = nullptr;
  Timers* timers = nullptr;
  std::shared_ptr<MotionSchedule> tube_sched = std::make_shared<MotionSchedule>();
  std::shared_ptr<MotionSchedule> cap_sched = std::make_shared<MotionSchedule>();
  double R_T = 0, r = 0, Rc = 0, dt = 0;
  // protocol state (saved in the checkpoint sidecar)
  int stages_done = 0;
  double z_top_m = 0;  // bed top before the meniscus stage
  std::size_t carved = 0;
  bool press_jammed = false;
  double cap_centre_z = 0;
  std::vector<StageRecord> records;

  void info(const std::string& s) const {
    if (log) log->info(s);
  }
  std::string model() const { return "hertz/mindlin/" + cfg.rolling + "/" + cfg.cohesion; }

  Material grain_material(double E) const {
    Material m = cfg.material;
    m.name = "glass";
    if (E > 0) m.youngs_modulus_Pa = E;
    m.work_of_adhesion_J_per_m2 = cfg.cohesion == "jkr" ? cfg.cohesion_value : 0.0;
    m.cohesion_energy_density_J_per_m3 = cfg.cohesion == "sjkr" ? cfg.cohesion_value : 0.0;
    return m;
  }

  std::unique_ptr<System> make_system(double E) {
    const Material m = grain_material(E);
    SystemParams prm;
    prm.dt_s = cfg.dt_rayleigh_fraction * rayleigh_time_s(m, r);
    prm.gravity_m_per_s2 = {0, 0, -cfg.gravity_m_per_s2};
    prm.model = model();
    prm.domain_check = true;
    const double lab_margin =
        cfg.frame == "lab" ? cfg.U0_m_per_s * cfg.measurement_time_s * 1.5 : 0.0;
    prm.domain_min_m = {-R_T - 2 * r, -R_T - 2 * r, -4 * r};
    prm.domain_max_m = {R_T + 2 * r, R_T + 2 * r, cfg.tube_length_m + lab_margin};
    auto s = std::make_unique<System>(prm);
    s->add_material(m);  // 0: grains
    s->add_material(m);  // 1: walls (the baseline gives the walls the grains' material)
    s->add_wall(std::make_unique<ScheduledWall>(
        std::make_unique<CylinderWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, R_T, Vec3{}, 1), tube_sched));
    s->add_wall(std::make_unique<ScheduledWall>(
        std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{}, 1), tube_sched));
    s->add_wall(std::make_unique<ScheduledWall>(
        std::make_unique<HemisphereCap>(Vec3{0, 0, 0}, Rc, 1), cap_sched));
    s->timers = timers;
    return s;
  }

  void sync_wall_time(System& s) const {
    for (auto& w : s.walls)
      if (auto* sw = dynamic_cast<ScheduledWall*>(w.get())) sw->set_time(s.t_s);
  }

  /// A new system (material of Young's modulus E) with the grains of `old` whose keep[i] is set;
  /// time and step counters carried over, contact history dropped.
  std::unique_ptr<System> transfer(const System& old, double E, const std::vector<bool>* keep) {
    auto s = make_system(E);
    for (std::size_t i = 0; i < old.p.size(); ++i) {
      if (old.p.lost[i] || (keep && !(*keep)[i])) continue;
      s->add_particle(old.p.id[i], old.p.x_m[i], old.p.v_m_per_s[i], old.p.w_rad_s[i], old.p.r_m[i],
                      0);
    }
    s->steps = old.steps;
    s->lost_count = old.lost_count;
    s->lost_ids = old.lost_ids;
    s->dissipated = old.dissipated;
    if (std::abs(s->prm.dt_s - old.prm.dt_s) > 0) {
      // a different step (soft settle -> real modulus): restart the clock of the new system at a
      // step count whose time is not earlier than the old one
      s->steps = static_cast<std::int64_t>(std::ceil(old.t_s / s->prm.dt_s));
    }
    s->t_s = static_cast<double>(s->steps) * s->prm.dt_s;
    sync_wall_time(*s);
    s->init();
    return s;
  }

  json state_json() const {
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

  void checkpoint(const System& s, StageRecord& rec) {
    if (!cfg.write_checkpoints) return;
    ScopedTimerOpt t(timers, "checkpoint");
    const auto dir = outdir / "checkpoints";
    std::filesystem::create_directories(dir);
    const auto f = dir / (std::to_string(stages_done) + "_" + rec.name + ".restart");
    s.save(f);
    auto sidecar = f;
    sidecar.replace_extension(".json");
    atomic_write(sidecar, state_json().dump(1));
    rec.checkpoint = f;
  }

  /// Steps until the criterion or the time limit. hook(k) runs before every step k (k counted from
  /// the stage start) and may return false to end the stage ("hook").
  StageRecord run_stage(System& s, const std::string& name, double min_time, double max_time,
                        double rms_thr, const std::function<bool(std::int64_t)>& hook = {}) {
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
      if (prog) prog->update(k + 1, static_cast<double>(k + 1) * s.prm.dt_s);
    }
    if (prog) prog->finish(k, static_cast<double>(k) * s.prm.dt_s);
    rec.steps = k;
    rec.time_s = static_cast<double>(k) * s.prm.dt_s;
    rec.rms_speed_m_per_s = rms_speed(s);
    rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    info("stage " + name + ": " + std::to_string(k) + " steps, " + fmt(rec.time_s * 1e3) +
         " ms, ended by " + rec.ended_by + ", rms speed " + fmt(rec.rms_speed_m_per_s) + " m/s, " +
         fmt(rec.wall_s, 3) + " s wall");
    return rec;
  }

  /// Height of the top grain centres: the median over equal-area cells of side d of the highest
  /// grain top, minus r (robust against a few grains perched or bouncing above the bed; the
  /// maximum over all grains, used before, put the crater up to 3 d too high).
  double bed_top(const System& s) const {
    return surface_height_median(s.p.x_m, s.p.r_m, s.p.lost, cfg.diameter_m, R_T) - r;
  }

  /// Max overlap of any grain with the cap.
  double cap_overlap(const System& s) const {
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
};

JetProtocol::JetProtocol(JetConfig cfg, std::filesystem::path outdir, Log* log, Timers* timers)
    : m_(std::make_unique<Impl>()) {
  m_->cfg = std::move(cfg);
  m_->outdir = std::move(outdir);
  m_->log = log;
  m_->timers = timers;
  m_->R_T = 0.5 * m_->cfg.tube_diameter_m;
  m_->r = 0.5 * m_->cfg.diameter_m;
  m_->Rc = m_->cfg.cap_radius_over_RT * m_->R_T;
  m_->cap_sched->set(0, {0, 0, 0}, {}, false);
}
JetProtocol::~JetProtocol() = default;

JetResults JetProtocol::run() {
  Impl& M = *m_;
  const JetConfig& C = M.cfg;
  JetResults res;
  std::filesystem::create_directories(M.outdir);
  // ------------------------------------------------------------ start: fresh or from a checkpoint
  if (!C.from_checkpoint.empty()) {
    std::filesystem::path side = C.from_checkpoint;
    side.replace_extension(".json");
    std::ifstream is(side);
    if (!is) throw RunRefused("checkpoint sidecar " + side.string() + " not found");
    try {  // a corrupt or hand-edited sidecar is bad input naming the file, not a crash
      json j = json::parse(is);
      if (j["model"] != M.model() || j["diameter_m"].get<double>() != C.diameter_m ||
          j["youngs_modulus_Pa"].get<double>() != C.material.youngs_modulus_Pa)
        throw RunRefused("checkpoint " + C.from_checkpoint +
                         " was written with another contact model, grain diameter or modulus");
      if (j["meniscus"] != C.meniscus && j["stages_done"].get<int>() > 1)
        throw RunRefused("checkpoint " + C.from_checkpoint +
                         " was prepared with meniscus = " + j["meniscus"].get<std::string>());
      M.stages_done = j["stages_done"];
      M.z_top_m = j["z_top_m"];
      M.carved = j["carved"];
      M.press_jammed = j["press_jammed"];
      M.cap_centre_z = j["cap_centre_z"];
      if (j.contains("cap_radius_m")) M.Rc = j["cap_radius_m"];
      from_json_sched(j["tube_schedule"], *M.tube_sched);
      from_json_sched(j["cap_schedule"], *M.cap_sched);
      for (const auto& rj : j["records"]) {
        StageRecord rec;
        rec.name = rj[0];
        rec.ended_by = std::string("restored:") + rj[1].get<std::string>();
        rec.steps = rj[2];
        rec.time_s = rj[3];
        rec.rms_speed_m_per_s = rj[4];
        M.records.push_back(rec);
      }
    } catch (const json::exception& e) {
      throw CaseError("checkpoint sidecar " + side.string() + ": " + e.what());
    }
    // a checkpoint taken after settling is independent of the meniscus: a flat run may start from
    // a settle checkpoint of a hemisphere case and vice versa
    sys_ = M.make_system(0);
    sys_->load(C.from_checkpoint);
    if (sys_->prm.dt_s != sys_->loaded_dt_s()) {
      // another step than the checkpoint's (focusjet converge): the clock t = steps dt must not
      // run backwards, or the walls' schedules (the cap's removal at the stop, the tube's motion
      // in the lab frame) would replay; restart it at a step count whose time is not earlier
      // than the checkpoint's, as transfer() does
      sys_->steps = static_cast<std::int64_t>(std::ceil(sys_->t_s / sys_->prm.dt_s));
      sys_->t_s = static_cast<double>(sys_->steps) * sys_->prm.dt_s;
    }
    M.sync_wall_time(*sys_);
    sys_->init();
    M.info("restarted from " + C.from_checkpoint + " after stage " +
           stage_names()[static_cast<std::size_t>(M.stages_done - 1)] + " (t = " + fmt(sys_->t_s) +
           " s, " + std::to_string(sys_->p.size()) + " grains)");
  }
  auto finish_stage = [&](StageRecord rec) {
    ++M.stages_done;
    M.checkpoint(*sys_, rec);
    M.records.push_back(rec);
    if (on_stage) on_stage(rec.name, *sys_);
  };
  // ------------------------------------------------------------ settle
  if (M.stages_done < 1) {
    if (!C.packing_file.empty()) {
      ScopedTimerOpt t(M.timers, "read packing");
      const mesh::Packing pk = mesh::read_lammps_data(C.packing_file);
      sys_ = M.make_system(0);
      const double sc = C.packing_scale;
      std::size_t kept = 0;
      for (std::size_t i = 0; i < pk.size(); ++i) {
        if (std::abs(sc * pk.diameter_m[i] - C.diameter_m) > 1e-9 * C.diameter_m)
          throw RunRefused("packing " + C.packing_file + " has grains of diameter " +
                           fmt(sc * pk.diameter_m[i]) + " m (scale " + fmt(sc) +
                           "), the case says " + fmt(C.diameter_m) +
                           " m (granular.particle_diameter_m)");
        const Vec3 x = sc * pk.position_m[i];
        if (C.packing_max_height_m > 0 && x.z >= C.packing_max_height_m) continue;
        if (std::hypot(x.x, x.y) > M.R_T - 0.9 * M.r)  // an overlap with the wall above 0.1 r
          throw RunRefused("packing " + C.packing_file + ": grain " + std::to_string(pk.id[i]) +
                           " (scaled by " + fmt(sc) + ") lies outside the tube of diameter " +
                           fmt(C.tube_diameter_m) + " m (granular_jet.tube_diameter_m)");
        // velocities scale with sqrt(scale) under gravity (Froude); they are ~1e-3 U0 anyway
        sys_->add_particle(static_cast<std::uint64_t>(pk.id[i]), x,
                           std::sqrt(sc) * pk.velocity_m_per_s[i],
                           pk.omega_rad_per_s[i] / std::sqrt(sc), 0.5 * sc * pk.diameter_m[i], 0);
        ++kept;
      }
      if (kept == 0)
        throw RunRefused("no grain of " + C.packing_file + " lies below packing_max_height_m = " +
                         fmt(C.packing_max_height_m) + " m");
      sys_->init();
      StageRecord rec;
      rec.name = "settle";
      rec.ended_by = "loaded";
      rec.rms_speed_m_per_s = rms_speed(*sys_);
      M.info("settle: read " + std::to_string(pk.size()) + " grains from " + C.packing_file +
             ", kept " + std::to_string(kept) + " (cut at " + fmt(C.packing_max_height_m) +
             " m, scale " + fmt(sc) + ")" + " (rms speed " + fmt(rec.rms_speed_m_per_s) + " m/s)");
      finish_stage(rec);
    } else {
      sys_ = M.make_system(C.settle_youngs_modulus_Pa);
      // jittered square lattice, layer by layer, inside R_T - r - jitter
      std::mt19937_64 rng(C.seed);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      const double a = C.lattice_spacing_d * C.diameter_m, jit = C.lattice_jitter_d * C.diameter_m;
      const double rmax = M.R_T - M.r - jit - 1e-3 * M.r;
      std::vector<std::pair<double, double>> layer;
      const int nside = static_cast<int>(std::floor(rmax / a));
      for (int i = -nside; i <= nside; ++i)
        for (int j = -nside; j <= nside; ++j)
          if (std::hypot(i * a, j * a) <= rmax) layer.emplace_back(i * a, j * a);
      if (layer.empty())
        throw RunRefused("tube of diameter " + fmt(C.tube_diameter_m) +
                         " m is too narrow for grains of " + fmt(C.diameter_m) + " m");
      for (int n = 0; n < C.n_particles; ++n) {
        const auto lyr = static_cast<std::size_t>(n) / layer.size();
        const auto& q = layer[static_cast<std::size_t>(n) % layer.size()];
        const double z = M.r + jit + 1e-3 * M.r + static_cast<double>(lyr) * a;
        const double dx = jit * u(rng), dy = jit * u(rng);
        sys_->add_particle(static_cast<std::uint64_t>(n + 1), {q.first + dx, q.second + dy, z}, {},
                           {}, M.r, 0);
      }
      const double top =
          M.r + static_cast<double>(C.n_particles / static_cast<int>(layer.size())) * a;
      if (top > C.tube_length_m)
        throw RunRefused("the initial lattice of " + std::to_string(C.n_particles) + " grains is " +
                         fmt(top) + " m tall, above the tube length " + fmt(C.tube_length_m) +
                         " m");
      sys_->init();
      M.info("settle: " + std::to_string(C.n_particles) + " grains on a lattice of " +
             std::to_string(layer.size()) + " per layer, dt = " + fmt(sys_->prm.dt_s) + " s" +
             (C.settle_youngs_modulus_Pa > 0
                  ? " (soft E = " + fmt(C.settle_youngs_modulus_Pa) + " Pa)"
                  : std::string()));
      StageRecord rec = M.run_stage(*sys_, "settle", C.settle_min_time_s, C.settle_max_time_s,
                                    C.settle_rms_speed_m_per_s);
      if (C.settle_youngs_modulus_Pa > 0 &&
          C.settle_youngs_modulus_Pa != C.material.youngs_modulus_Pa)
        sys_ = M.transfer(*sys_, 0, nullptr);
      finish_stage(rec);
    }
  }
  // ------------------------------------------------------------ meniscus
  if (M.stages_done < 2) {
    StageRecord rec;
    rec.name = "meniscus";
    M.z_top_m = M.bed_top(*sys_);
    if (C.meniscus == "flat") {
      rec.ended_by = "skipped";
    } else {
      // as in.jet.liggghts: centre d/2 below the top centre (hemisphere of R_c); with a crater
      // contact angle theta > 0, a sphere of R_s = R_T / cos(theta) meeting the wall at the bed top
      double zc = M.z_top_m - M.r;
      if (C.crater_contact_angle_deg > 0) {
        M.Rc = M.R_T / std::cos(C.crater_contact_angle_deg * kPi / 180.0);
        zc = M.z_top_m + M.r + std::sqrt(M.Rc * M.Rc - M.R_T * M.R_T);
        sys_->walls[kWallCap] = std::make_unique<ScheduledWall>(
            std::make_unique<HemisphereCap>(Vec3{0, 0, 0}, M.Rc, 1), M.cap_sched);
      }
      bool carve = C.meniscus_method == "carve_hold";
      if (!carve) {
        // press: cap pole starts one grain above the top, moves down until its equator is at zc
        const double t0 = sys_->t_s;
        const double start = M.z_top_m + M.r + M.Rc + 0.5 * M.r;
        M.cap_sched->set(t0, {0, 0, start}, {0, 0, -C.press_speed_m_per_s}, true);
        const double travel = start - zc;
        const double t_press = travel / C.press_speed_m_per_s;
        double worst = 0;
        rec = M.run_stage(*sys_, "meniscus", t_press, t_press, 0, [&](std::int64_t k) {
          if (k % C.check_every_steps != 0) return true;
          worst = M.cap_overlap(*sys_);
          return worst <= C.jam_overlap_fraction * M.r;
        });
        if (rec.ended_by == "hook") {
          M.press_jammed = true;
          const double pole = M.cap_sched->offset(sys_->t_s).z - M.Rc;
          const double depth = (M.z_top_m + M.r) - pole;
          M.info("meniscus: the pressed cap JAMMED at a depth of " + fmt(depth / C.diameter_m, 3) +
                 " d below the bed top (a grain overlap of " + fmt(worst / M.r, 3) +
                 " r > the limit " + fmt(C.jam_overlap_fraction) + " r; the cap-wall gap is " +
                 fmt((M.R_T - M.Rc) / C.diameter_m, 3) + " d): carving the crater instead");
          carve = true;
        } else {
          M.cap_sched->change(sys_->t_s, {}, true);
          M.cap_centre_z = zc;
        }
      }
      if (carve) {
        const double rad = M.Rc + M.r;
        std::vector<bool> keep(sys_->p.size(), true);
        std::size_t n_cut = 0;
        for (std::size_t i = 0; i < sys_->p.size(); ++i)
          if (norm(sys_->p.x_m[i] - Vec3{0, 0, zc}) < rad) {
            keep[i] = false;
            ++n_cut;
          }
        M.carved = n_cut;
        M.cap_sched->set(sys_->t_s, {0, 0, zc}, {}, true);
        M.cap_centre_z = zc;
        sys_ = M.transfer(*sys_, 0, &keep);
        M.info("meniscus: carved " + std::to_string(n_cut) + " grains within " +
               fmt(rad / C.diameter_m, 3) + " d of z = " + fmt(zc) + " m; the cap (radius " +
               fmt(M.Rc / M.R_T, 3) + " R_T) holds the crater");
        if (rec.ended_by.empty())
          rec.ended_by = "carved";
        else
          rec.ended_by += "+carved";
      }
    }
    finish_stage(rec);
  }
  // ------------------------------------------------------------ relax
  if (M.stages_done < 3) {
    StageRecord rec = M.run_stage(*sys_, "relax", C.relax_min_time_s, C.relax_max_time_s,
                                  C.relax_rms_speed_m_per_s);
    finish_stage(rec);
  }
  // ------------------------------------------------------------ withdraw
  if (M.stages_done < 4) {
    StageRecord rec;
    rec.name = "withdraw";
    if (C.meniscus == "flat" || C.cap_release == "at_impact") {
      rec.ended_by = "skipped";
    } else {
      const double t0 = sys_->t_s;
      M.cap_sched->change(t0, {0, 0, C.withdraw_speed_m_per_s}, true);
      const double lift = M.Rc + 2 * M.r;
      const double tw = lift / C.withdraw_speed_m_per_s;
      rec = M.run_stage(*sys_, "withdraw", tw, tw, 0);
      M.cap_sched->change(sys_->t_s, {}, false);
      StageRecord st = M.run_stage(*sys_, "stabilise", C.stabilise_time_s, C.stabilise_time_s, 0);
      rec.steps += st.steps;
      rec.time_s += st.time_s;
      rec.wall_s += st.wall_s;
      rec.rms_speed_m_per_s = st.rms_speed_m_per_s;
    }
    finish_stage(rec);
  }
  // ------------------------------------------------------------ impact
  System& S = *sys_;
  const double t_imp = S.t_s;
  {
    // pre-impact geometry: surface profile, fill height, packing fraction
    auto prof = surface_profile_cells(S.p.x_m, S.p.r_m, S.p.lost, C.diameter_m, M.R_T);
    if (prof.size() < 3) {
      // a bed so small that fewer than three radial bins hold a grain under the crater: the
      // annulus maxima (biased, see observables.hpp) are the only profile left
      M.info(
          "surface profile: fewer than 3 radial bins of cells hold grains; using the annulus "
          "maxima for the contact angle");
      prof = surface_profile(S.p.x_m, S.p.r_m, S.p.lost, C.diameter_m, M.R_T);
    }
    res.profile_bins = static_cast<int>(prof.size());
    if (prof.size() >= 3) {
      res.meniscus = fit_meniscus(prof, M.R_T);
    } else {
      // the crater reaches the floor (tiny beds): no surface to fit; its flank meets the wall
      // vertically (0 deg), as a hemisphere narrower than the tube
      M.info("surface profile: " + std::to_string(prof.size()) +
             " radial bins hold grains: the crater reaches the floor; contact angle set to 0");
      res.meniscus.contact_angle_deg = 0;
      res.meniscus.sphere_radius_m = M.Rc;
      res.meniscus.axis_height_m = prof.empty() ? 0.0 : prof.front().second;
      res.meniscus.wall_height_m = prof.empty() ? M.z_top_m + M.r : prof.back().second;
    }
    res.surface_axis_m = res.meniscus.axis_height_m;
    res.surface_wall_m = res.meniscus.wall_height_m;
    res.fill_height_m = res.surface_wall_m;
    res.packing_fraction =
        packing_fraction_core(S.p.x_m, S.p.r_m, M.R_T, 2 * C.diameter_m, 0.25 * res.surface_axis_m,
                              0.75 * res.surface_axis_m);
    double vg = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i]) {
        vg += 4.0 / 3.0 * kPi * std::pow(S.p.r_m[i], 3);
        ++n;
      }
    res.n_particles = n;
    res.packing_fraction_global = vg / (kPi * M.R_T * M.R_T * res.fill_height_m);
  }
  // the stop
  if (C.cap_release == "at_impact" && C.meniscus != "flat") M.cap_sched->change(t_imp, {}, false);
  const Vec3 U{0, 0, C.U0_m_per_s};
  if (C.reset_velocities_at_stop) {
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i]) {
        S.p.v_m_per_s[i] = vw;
        S.p.w_rad_s[i] = Vec3{};
      }
  }
  if (C.frame == "tube") {
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i]) S.p.v_m_per_s[i] -= U;
  } else {
    M.tube_sched->change(t_imp, U, true);
  }
  res.impact_kinetic_J = 0;
  for (std::size_t i = 0; i < S.p.size(); ++i)
    if (!S.p.lost[i]) res.impact_kinetic_J += 0.5 * S.p.m_kg[i] * C.U0_m_per_s * C.U0_m_per_s;
  const Dissipation d0 = S.dissipated;
  // energy balance (tube frame only: there the walls are at rest and do no work)
  const bool check_energy = C.frame == "tube";
  const double e_mech0_J = check_energy ? S.energies().mechanical() : 0.0;
  const std::int64_t lost0 = S.lost_count;
  auto balance = [&](std::int64_t k) {
    ScopedTimerOpt t(M.timers, "observables");
    const double loss_J = e_mech0_J - S.energies().mechanical();
    const double r = ((S.dissipated - d0).total() - loss_J) / res.impact_kinetic_J;
    if (!(std::abs(r) <= std::abs(res.energy_balance_residual))) res.energy_balance_residual = r;
    res.energy_balance_until_s = static_cast<double>(k) * S.prm.dt_s;
  };
  res.slabs.z_lo_m = 0;
  res.slabs.dz_m = C.slab_thickness_d * C.diameter_m;
  res.slabs.n =
      std::max(1, static_cast<int>(std::ceil((res.fill_height_m + C.diameter_m) / res.slabs.dz_m)));
  res.meniscus_slab = std::max(0, res.slabs.index(res.surface_axis_m - C.diameter_m));
  const std::int64_t every =
      std::max<std::int64_t>(1, std::llround(C.sample_interval_s / S.prm.dt_s));
  const std::int64_t every_early =
      std::max<std::int64_t>(1, std::llround(C.early_sample_interval_s / S.prm.dt_s));
  const auto n_early = static_cast<std::int64_t>(std::floor(C.early_sampling_time_s / S.prm.dt_s));
  const std::int64_t snap_every =
      C.snapshot_interval_s > 0
          ? std::max<std::int64_t>(1, std::llround(C.snapshot_interval_s / S.prm.dt_s))
          : 0;
  std::vector<std::int64_t> slice_steps;
  for (double ts : C.slice_times_s) slice_steps.push_back(std::llround(ts / S.prm.dt_s));
  XdmfIndex xdmf;
  xdmf.temporal = true;
  int n_snap = 0;
  std::vector<Vec3> xrel;
  std::vector<double> fmag;
  auto relative = [&](double t_abs) {
    const Vec3 off = M.tube_sched->offset(t_abs);
    xrel.resize(S.p.size());
    for (std::size_t i = 0; i < S.p.size(); ++i) xrel[i] = S.p.x_m[i] - off;
    fmag.resize(S.p.size());
    for (std::size_t i = 0; i < S.p.size(); ++i)
      fmag[i] = S.p.lost[i] ? 0.0 : norm(S.p.f_N[i] - S.p.m_kg[i] * S.prm.gravity_m_per_s2);
  };
  auto sample = [&](std::int64_t k) {
    ScopedTimerOpt t(M.timers, "observables");
    relative(S.t_s);
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    const TipResult tip = jet_tip(xrel, S.p.lost, C.tip);
    res.t_s.push_back(static_cast<double>(k) * S.prm.dt_s);
    res.tip_z_m.push_back(tip.found ? tip.z_m : std::numeric_limits<double>::quiet_NaN());
    double vmax = -1e300;
    const double ra2 = C.tip.axis_radius_m * C.tip.axis_radius_m;
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i] && xrel[i].x * xrel[i].x + xrel[i].y * xrel[i].y < ra2)
        vmax = std::max(vmax, S.p.v_m_per_s[i].z - vw.z);
    res.tip_vz_max_m_per_s.push_back(vmax > -1e300 ? vmax : 0.0);
    res.slab_force_N.push_back(slab_mean(xrel, fmag, S.p.lost, res.slabs));
    res.dissipated.push_back(S.dissipated - d0);  // every bucket, relative to the impact
  };
  auto snapshot = [&](std::int64_t k) {
    ScopedTimerOpt t(M.timers, "snapshots");
    relative(S.t_s);
    const std::size_t n = S.p.size();
    std::vector<double> X(3 * n), V(3 * n), F(3 * n), FM(n);
    std::vector<std::int64_t> ID(n);
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 f = S.p.f_N[i] - S.p.m_kg[i] * S.prm.gravity_m_per_s2;
      const Vec3 v = S.p.v_m_per_s[i] - vw;
      X[3 * i] = xrel[i].x, X[3 * i + 1] = xrel[i].y, X[3 * i + 2] = xrel[i].z;
      V[3 * i] = v.x, V[3 * i + 1] = v.y, V[3 * i + 2] = v.z;
      F[3 * i] = f.x, F[3 * i + 1] = f.y, F[3 * i + 2] = f.z;
      FM[i] = fmag[i];
      ID[i] = static_cast<std::int64_t>(S.p.id[i]);
    }
    std::ostringstream nm;
    nm << "grains_" << std::setw(5) << std::setfill('0') << n_snap++ << ".h5";
    H5Writer h5(M.outdir / nm.str());
    h5.write("/position_m", X, 3);
    h5.write("/velocity_m_per_s", V, 3);
    h5.write("/contact_force_N", F, 3);
    h5.write("/contact_force_magnitude_N", FM, 1);
    h5.write("/id", ID, 1);
    h5.attribute("time_s", static_cast<double>(k) * S.prm.dt_s);
    h5.commit();
    XdmfIndex::Grid g;
    g.name = "grains";
    g.time = static_cast<double>(k) * S.prm.dt_s;
    g.topology = "Polyvertex";
    g.geometry_h5 = nm.str() + ":/position_m";
    g.n_points = n;
    g.attributes = {
        {"velocity_m_per_s", nm.str() + ":/velocity_m_per_s", n, 3, false},
        {"contact_force_N", nm.str() + ":/contact_force_N", n, 3, false},
        {"contact_force_magnitude_N", nm.str() + ":/contact_force_magnitude_N", n, 1, false},
        {"id", nm.str() + ":/id", n, 1, false, true}};
    xdmf.add(g);
    xdmf.write(M.outdir / "grains.xdmf");
  };
  auto slice = [&](std::int64_t k) {
    relative(S.t_s);
    std::vector<Vec3> vrel(S.p.size());
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    for (std::size_t i = 0; i < S.p.size(); ++i) vrel[i] = S.p.v_m_per_s[i] - vw;
    const auto rows = velocity_slice(S.p.id, xrel, vrel, S.p.lost, M.r);
    std::ostringstream nm;
    nm << "velocity_slice_t" << std::setw(8) << std::setfill('0')
       << std::llround(static_cast<double>(k) * S.prm.dt_s * 1e9) << "ns.csv";
    atomic_write(M.outdir / nm.str(), [&](std::ostream& os) {
      os << "# grains with |y| < d/2 at t = " << static_cast<double>(k) * S.prm.dt_s
         << " s after impact, tube frame\nid,x_m,z_m,vx_m_per_s,vz_m_per_s\n";
      os << std::setprecision(9);
      for (const auto& r : rows)
        os << r.id << ',' << r.x_m << ',' << r.z_m << ',' << r.vx_m_per_s << ',' << r.vz_m_per_s
           << '\n';
    });
  };
  const auto n_imp = static_cast<std::int64_t>(std::ceil(C.measurement_time_s / S.prm.dt_s - 1e-9));
  {
    StageRecord rec;
    rec.name = "impact";
    const auto w0 = std::chrono::steady_clock::now();
    std::unique_ptr<Progress> prog;
    if (M.log) prog = std::make_unique<Progress>(*M.log, "impact", C.measurement_time_s, n_imp);
    ScopedTimerOpt timer(M.timers, "stage impact");
    for (std::int64_t k = 0; k <= n_imp; ++k) {
      if (k % every == 0 || k == n_imp || (k <= n_early && k % every_early == 0)) sample(k);
      if (check_energy && (k % every == 0 || k == n_imp) && S.lost_count == lost0) balance(k);
      if (snap_every && k % snap_every == 0) snapshot(k);
      for (auto ks : slice_steps)
        if (ks == k) slice(k);
      if (k == n_imp) break;
      S.step();
      if (prog) prog->update(k + 1, static_cast<double>(k + 1) * S.prm.dt_s);
    }
    if (prog) prog->finish(n_imp, C.measurement_time_s);
    rec.ended_by = "time";
    rec.steps = n_imp;
    rec.time_s = static_cast<double>(n_imp) * S.prm.dt_s;
    rec.rms_speed_m_per_s = rms_speed(S);
    rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    M.info("stage impact: " + std::to_string(n_imp) + " steps, " + fmt(rec.time_s * 1e3) +
           " ms after the stop, " + fmt(rec.wall_s, 3) + " s wall");
    finish_stage(rec);
  }
  res.impact_steps = n_imp;
  // the tip trajectory is written before the derived observables, which may refuse the run (no
  // stress-wave arrival): a refused run keeps the trajectory it measured
  atomic_write(M.outdir / "tip_trajectory.csv", [&](std::ostream& os) {
    os << std::setprecision(10)
       << "# jet tip relative to the tube (see docs/granular_jet.md), t from the stop\n"
          "t_s,z_tip_m,axial_max_vz_m_per_s\n";
    for (std::size_t k = 0; k < res.t_s.size(); ++k)
      os << res.t_s[k] << ',' << res.tip_z_m[k] << ',' << res.tip_vz_max_m_per_s[k] << '\n';
  });
  // ------------------------------------------------------------ derived observables
  // tip: drop samples without a tip (NaN) -- there are none unless every axial grain was lost
  std::vector<double> tt, zz;
  for (std::size_t k = 0; k < res.t_s.size(); ++k)
    if (std::isfinite(res.tip_z_m[k])) {
      tt.push_back(res.t_s[k]);
      zz.push_back(res.tip_z_m[k]);
    }
  if (tt.size() < 2) throw RunRefused("the jet tip was not found (no grain near the axis)");
  res.vjet_m_per_s = vjet_displacement(tt, zz, C.vjet_window_start_s, C.vjet_window_s);
  res.vjet_slope_m_per_s = slope_fit(tt, zz, C.vjet_window_start_s + 0.5 * C.vjet_window_s,
                                     C.vjet_window_start_s + C.vjet_window_s);
  // stress-wave arrival at the meniscus slab and the impulses
  const std::size_t ns = res.t_s.size();
  // arrival: the meniscus slab's force rises above its pre-impact value by arrival_fraction of the
  // bottom slab's peak rise
  std::vector<double> bottom(ns), top(ns);
  double bmax = 0;
  for (std::size_t k = 0; k < ns; ++k) {
    bottom[k] = res.slab_force_N[k][0] - res.slab_force_N[0][0];
    top[k] = res.slab_force_N[k][static_cast<std::size_t>(res.meniscus_slab)] -
             res.slab_force_N[0][static_cast<std::size_t>(res.meniscus_slab)];
    bmax = std::max(bmax, bottom[k]);
  }
  res.t_arrival_s = first_crossing(res.t_s, top, C.arrival_fraction * bmax);
  if (!(res.t_arrival_s > 0))
    throw RunRefused("the stress wave did not reach the meniscus within the measurement time " +
                     fmt(C.measurement_time_s) + " s (or the bottom force never rose): run longer");
  res.slab_arrival_s.assign(static_cast<std::size_t>(res.slabs.n),
                            std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<double>> rises(static_cast<std::size_t>(res.slabs.n));
  for (int s = 0; s < res.slabs.n; ++s) {
    auto& rise = rises[static_cast<std::size_t>(s)];
    rise.resize(ns);
    for (std::size_t k = 0; k < ns; ++k)
      rise[k] = res.slab_force_N[k][static_cast<std::size_t>(s)] -
                res.slab_force_N[0][static_cast<std::size_t>(s)];
    res.slab_arrival_s[static_cast<std::size_t>(s)] =
        first_crossing(res.t_s, rise, C.arrival_fraction * bmax);
  }
  {
    // wave speed: arrival time of every slab from the bottom to the meniscus slab
    std::vector<double> ta, za;
    for (int s = 0; s <= res.meniscus_slab; ++s) {
      const double t = res.slab_arrival_s[static_cast<std::size_t>(s)];
      if (std::isfinite(t)) {
        ta.push_back(t);
        za.push_back(res.slabs.centre(s));
      }
    }
    res.wave_speed_m_per_s = ta.size() >= 3 ? slope_fit(ta, za, -1e300, 1e300)
                                            : std::numeric_limits<double>::quiet_NaN();
    const Material& m = C.material;
    res.wave_speed_estimate_m_per_s =
        0.6802 *
        std::pow(2 * m.youngs_modulus_Pa /
                     (kPi * m.density_kg_per_m3 * (1 - m.poisson_ratio * m.poisson_ratio)),
                 0.4) *
        std::pow(C.U0_m_per_s, 0.2);
    double mv = 0, mm = 0;
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i]) {
        mv += S.p.m_kg[i] * (S.p.v_m_per_s[i].z - vw.z);
        mm += S.p.m_kg[i];
      }
    res.bed_mean_vz_end_m_per_s = mm > 0 ? mv / mm : 0.0;
  }
  // impulses: over the passage of the front at each slab (the force excess over the static load,
  // from the slab's own arrival for impulse_window_s), and the older one (force from the stop to
  // the arrival at the meniscus)
  res.impulse_N_s.assign(static_cast<std::size_t>(res.slabs.n), 0.0);
  res.impulse_to_arrival_N_s.assign(static_cast<std::size_t>(res.slabs.n), 0.0);
  for (int s = 0; s < res.slabs.n; ++s) {
    const auto us = static_cast<std::size_t>(s);
    std::vector<double> y(ns);
    for (std::size_t k = 0; k < ns; ++k) y[k] = res.slab_force_N[k][us];
    res.impulse_to_arrival_N_s[us] = integrate_to(res.t_s, y, res.t_arrival_s);
    const double ta = res.slab_arrival_s[us];
    // a slab the front never reached has no force excess: I = 0
    res.impulse_N_s[us] = std::isfinite(ta)
                              ? integrate_between(res.t_s, rises[us], ta, ta + C.impulse_window_s)
                              : 0.0;
  }
  const auto um = static_cast<std::size_t>(res.meniscus_slab);
  if (res.t_arrival_s + C.impulse_window_s > C.early_sampling_time_s)
    M.info("warning: the meniscus slab's impulse window ends at " +
           fmt(res.t_arrival_s + C.impulse_window_s) +
           " s, after the early fine sampling (granular_jet.early_sampling_time_s = " +
           fmt(C.early_sampling_time_s) + " s): I_m is integrated on the coarse samples");
  const double Ib0 = res.impulse_to_arrival_N_s[0], Im0 = res.impulse_to_arrival_N_s[um];
  if (!(Ib0 > 0)) throw RunRefused("no impulse at the bottom before the stress-wave arrival");
  res.impulse_ratio_to_arrival = Im0 / Ib0;
  const double Ib = res.impulse_N_s[0], Im = res.impulse_N_s[um];
  res.impulse_ratio =
      std::isfinite(Im) && Ib > 0 ? Im / Ib : std::numeric_limits<double>::quiet_NaN();
  res.lost = S.lost_count;
  res.steps_total = S.steps;
  res.carved = M.carved;
  res.press_jammed = M.press_jammed;
  res.stages = M.records;
  return res;
}

}  // namespace fj::dem::protocol
