// focusjet granular (DEM) module: case keys and run kinds.
//
// Material values default to the paper's Table I (Kobayashi, Pradipto & Tagawa, "Granular focused
// jet"): glass beads rho 2500 kg/m3, E 630 MPa, nu 0.24, e 0.2, mu 0.5, mu_r 0.05. The paper's
// "JKR 1e-3 N/m^2" has two readings, both supported (granular.cohesion_model picks): LIGGGHTS sjkr
// with cohesion energy density k = 1e-3 J/m^3, or full JKR with work of adhesion W = 1e-3 J/m^2.
#include "granular/module.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "granular/build.hpp"
#include "granular/probe.hpp"
#include "granular/walls.hpp"

namespace fj::granular {

namespace {

void material_keys(Schema& s, const std::string& pre) {
  s.real(pre + "density_kg_per_m3", 2500.0, Range::positive(), "grain density [kg/m^3]");
  s.real(pre + "youngs_modulus_Pa", 630e6, Range::positive(), "Young's modulus E [Pa]");
  s.real(pre + "poisson_ratio", 0.24, Range::open(-1.0, 0.5), "Poisson's ratio nu [-]");
  s.real(pre + "restitution", 0.2, Range::left_open(0.0, 1.0),
         "normal coefficient of restitution e [-], in (0, 1]");
  s.real(pre + "friction", 0.5, Range::nonnegative(), "sliding friction coefficient mu [-]");
  s.real(pre + "rolling_friction", 0.05, Range::nonnegative(),
         "rolling friction coefficient mu_r [-]");
  s.real(pre + "work_of_adhesion_J_per_m2", 0.0, Range::nonnegative(),
         "JKR work of adhesion W = 2 gamma [J/m^2] (used by cohesion_model = jkr)");
  s.real(pre + "cohesion_energy_density_J_per_m3", 0.0, Range::nonnegative(),
         "LIGGGHTS sjkr cohesion energy density k [J/m^3] (used by cohesion_model = sjkr)");
  s.real(pre + "rolling_viscous_damping", 0.0, Range::nonnegative(),
         "epsd rolling viscous damping ratio eta_r [-] (used by rolling_model = epsd)");
}

void validate_particles(const Case& c) {
  if (c.records("granular.particles").empty())
    throw c.error("granular.particles", "a granular.particles case lists at least one particle");
  const auto& mats = c.records("granular.materials");
  auto known = [&](const std::string& n) {
    if (n.empty()) return true;
    for (const auto& m : mats)
      if (m.str("name") == n) return true;
    return false;
  };
  for (const auto& p : c.records("granular.particles"))
    if (!known(p.str("material")))
      throw p.error("material", "unknown material '" + p.str("material") +
                                    "'; allowed: the names in [[granular.materials]]");
  for (const auto& w : c.records("granular.walls")) {
    if (!known(w.str("material")))
      throw w.error("material", "unknown material '" + w.str("material") + "'");
    if (w.str("type") == "cylinder" && !(w.real("radius_m") > 0))
      throw w.error("radius_m", "a cylinder wall needs radius_m > 0");
    const auto& nv = w.reals(w.str("type") == "plane" ? "normal" : "axis");
    if (nv[0] == 0 && nv[1] == 0 && nv[2] == 0)
      throw w.error(w.str("type") == "plane" ? "normal" : "axis", "must be a non-zero vector");
  }
  if (c.boolean("granular.leak_check")) {
    const Vec3 a = v3(c.reals("granular.domain_min_m")), b = v3(c.reals("granular.domain_max_m"));
    if (!(a.x < b.x && a.y < b.y && a.z < b.z))
      throw c.error("granular.domain_max_m", "must exceed granular.domain_min_m in x, y and z");
  }
}

/// Steps of dt to granular.end_time_s; refuses a count no run can reach (it would overflow).
std::int64_t steps_to_end(const Record& cfg, double dt_s) {
  const double n = std::ceil(cfg.real("granular.end_time_s") / dt_s - 1e-9);
  if (!(n < 1e15))
    throw RunRefused("granular.end_time_s = " + format_number(cfg.real("granular.end_time_s")) +
                     " s needs " + format_number(n) + " steps of dt = " + format_number(dt_s) +
                     " s, more than 1e15; lower granular.end_time_s");
  return static_cast<std::int64_t>(n);
}

/// Steps s to step n_total: the impact probe around each step, a checkpoint every ckpt steps
/// (0: none), the finite-state check and the progress every 1000 steps and at the end.
void step_to_end(RunContext& ctx, System& s, const StepReport& sr, std::int64_t n_total,
                 std::int64_t ckpt, bool probe_on, ImpactProbe& probe, Progress& prog) {
  while (s.steps() < n_total) {
    if (probe_on) probe.before_step(s);
    s.step();
    if (probe_on) probe.after_step(s);
    if (ckpt > 0 && s.steps() % ckpt == 0) {
      ScopedTimer t(ctx.timers, "output");
      s.save(ctx.path("checkpoint.bin"));
    }
    if (s.steps() % 1000 == 0 || s.steps() == n_total) {
      const Energies e = s.energies();
      if (!std::isfinite(e.mechanical()) || !std::isfinite(e.dissipated.total()))
        throw RunRefused("non-finite state at t = " + format_number(s.t_s) + " s (step " +
                         std::to_string(s.steps()) +
                         "): dt = " + format_number(sr.dt_s / sr.rayleigh_time_s) +
                         " T_R is above the stability limit of this contact; lower "
                         "granular.dt_rayleigh_fraction");
      prog.update(s.steps(), s.t_s);
    }
  }
}

/// The run's summary: the grains, the time step, the neighbour list, the energies (with the
/// balance against e0 when tracked) and the speed over the wall_s seconds since start_step.
void summarize_run(Summary& S, const System& s, const StepReport& sr, const Energies& e0,
                   double wall_s, std::int64_t start_step) {
  const Energies e = s.energies();
  S.set("n_particles", s.p.size());
  S.set("model", s.prm.model);
  S.set("steps", s.steps());                    // the clock (a restart counts on)
  S.set("time_steps", s.steps() - start_step);  // the steps this run took
  S.set("time_s", s.t_s);
  S.set("dt_s", sr.dt_s);
  S.set("rayleigh_time_s", sr.rayleigh_time_s);
  S.set("dt_over_rayleigh_time", sr.dt_s / sr.rayleigh_time_s);
  if (std::isfinite(sr.hertz_time_s)) S.set("hertz_time_s", sr.hertz_time_s);
  S.set("max_impact_speed_m_per_s", sr.max_impact_speed_m_per_s);
  S.set("neighbour_rebuilds", s.rebuilds());
  S.set("dangerous_builds", s.dangerous_builds());
  S.set("lost_particles", s.lost_count());
  S.set("energy_tracking", s.prm.energy_tracking);
  S.set("kinetic_energy_J", e.kinetic);
  S.set("rotational_energy_J", e.rotational);
  S.set("gravitational_energy_J", e.gravitational);
  if (e.exact && e0.exact) {  // (else not known: granular.energy_tracking = false)
    S.set("elastic_energy_J", e.elastic);
    S.set("dissipated_normal_damping_J", e.dissipated.normal_damping);
    S.set("dissipated_tangential_damping_J", e.dissipated.tangential_damping);
    S.set("dissipated_sliding_J", e.dissipated.sliding);
    S.set("dissipated_rolling_J", e.dissipated.rolling);
    S.set("dissipated_cohesion_J", e.dissipated.cohesion);
    S.set("dissipated_stiffness_change_J", e.dissipated.stiffness_change);
    S.set("energy_balance_error_J",
          e.mechanical() + e.dissipated.total() - e0.mechanical() - e0.dissipated.total());
  }
  S.set("contacts_at_end", s.n_contacts());
  const double ps = static_cast<double>(s.p.size()) * static_cast<double>(s.steps() - start_step);
  if (wall_s > 0) S.set("particle_steps_per_s", ps / wall_s);
}

/// The impact probe's observables (granular.impact_probe), or why there are none.
void summarize_impact(Summary& S, bool probe_on, const ImpactProbe& probe) {
  if (probe_on && probe.result().complete) {
    const ImpactResult& r = probe.result();
    S.set("max_normal_force_N", r.max_normal_force_N);
    S.set("max_overlap_m", r.max_overlap_m);
    S.set("contact_duration_s", r.contact_duration_s);
    S.set("restitution_normal", r.restitution_normal);
    S.set("incident_angle_deg", r.incident_angle_deg);
    S.set("rebound_angle_deg", r.rebound_angle_deg);
    S.set("rebound_angular_velocity_rad_s", r.rebound_angular_velocity_rad_s);
    S.set("rebound_spin_rad_s", r.rebound_spin_rad_s);
    S.set("normal_speed_in_m_per_s", r.normal_speed_in_m_per_s);
    S.set("tangential_velocity_in_m_per_s", r.tangential_velocity_in_m_per_s);
    S.set("tangential_velocity_out_m_per_s", r.tangential_velocity_out_m_per_s);
    S.set("restitution_normal_mean_frame", r.restitution_normal_mid);
    S.set("tangential_velocity_out_mean_frame_m_per_s", r.tangential_velocity_out_mid_m_per_s);
    S.set("normal_turn_deg", r.normal_turn_deg);
  } else if (probe_on) {
    S.set("impact_complete", probe.started() ? "in contact at the end" : "no contact");
  }
}

/// Warns of the grains that left the domain (the first 20 ids).
void warn_lost_grains(Log& log, const System& s) {
  if (s.lost_count() > 0) {
    std::string ids;
    for (std::size_t k = 0; k < s.lost_ids().size() && k < 20; ++k) {
      if (k) ids += ' ';
      ids += std::to_string(s.lost_ids()[k]);
    }
    log.warn(std::to_string(s.lost_count()) + " grains left the domain (ids " + ids +
             (s.lost_ids().size() > 20 ? " ..." : "") + "); frozen and excluded");
  }
}

void run_particles(RunContext& ctx) {
  const Case& cfg = ctx.cfg;
  auto sys = build_system(cfg);
  System& s = *sys;
  s.timers = &ctx.timers;
  const std::string restart = cfg.str("granular.restart_from");
  if (!restart.empty()) {
    s.load(restart);
    ctx.log.info("restarted from " + restart + " at step " + std::to_string(s.steps()));
  }
  s.init();
  check_initial_overlaps(cfg, s);
  const StepReport sr = choose_dt(cfg, s);
  ctx.log.info("model " + s.prm.model + ", " + std::to_string(s.p.size()) + " grains, " +
               std::to_string(s.walls.size()) + " walls, dt = " + format_number(sr.dt_s) +
               " s = " + format_number(sr.dt_s / sr.rayleigh_time_s) +
               " T_R (T_R = " + format_number(sr.rayleigh_time_s) + " s), Hertz time " +
               format_number(sr.hertz_time_s) + " s at " +
               format_number(sr.max_impact_speed_m_per_s) + " m/s, threads " +
               std::to_string(s.threads()));
  const double t_end = cfg.real("granular.end_time_s");
  const std::int64_t n_total = steps_to_end(cfg, sr.dt_s);
  const std::int64_t ckpt = cfg.integer("granular.checkpoint_every_steps");
  const bool probe_on = cfg.boolean("granular.impact_probe");
  if (probe_on) require_energy_tracking(cfg, "granular.impact_probe = true");
  ImpactProbe probe;
  const Energies e0 = s.energies();
  Progress prog(ctx.log, "granular", t_end, n_total);
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t start_step = s.steps();
  step_to_end(ctx, s, sr, n_total, ckpt, probe_on, probe, prog);
  prog.finish(s.steps(), s.t_s);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (!std::isfinite(norm2(s.p.x_m[i])) || !std::isfinite(norm2(s.p.v_m_per_s[i])))
      throw RunRefused("non-finite grain state at the end (grain id " + std::to_string(s.p.id[i]) +
                       "): dt above the stability limit; lower granular.dt_rayleigh_fraction");
  {
    ScopedTimer t(ctx.timers, "output");
    if (cfg.boolean("granular.write_checkpoint")) s.save(ctx.path("checkpoint.bin"));
    summarize_run(ctx.summary, s, sr, e0, wall_s, start_step);
    summarize_impact(ctx.summary, probe_on, probe);
    warn_lost_grains(ctx.log, s);
    if (cfg.boolean("granular.write_particles")) {
      std::vector<double> x, v, w, r;
      std::vector<std::int64_t> id;
      for (std::size_t i = 0; i < s.p.size(); ++i) {
        x.insert(x.end(), {s.p.x_m[i].x, s.p.x_m[i].y, s.p.x_m[i].z});
        v.insert(v.end(), {s.p.v_m_per_s[i].x, s.p.v_m_per_s[i].y, s.p.v_m_per_s[i].z});
        w.insert(w.end(), {s.p.w_rad_s[i].x, s.p.w_rad_s[i].y, s.p.w_rad_s[i].z});
        r.push_back(s.p.r_m[i]);
        id.push_back(static_cast<std::int64_t>(s.p.id[i]));
      }
      H5Writer h5(ctx.path("particles.h5"));
      h5.write("/particles/position_m", x, 3);
      h5.write("/particles/velocity_m_per_s", v, 3);
      h5.write("/particles/angular_velocity_rad_per_s", w, 3);
      h5.write("/particles/radius_m", r);
      h5.write("/particles/id", id);
      h5.attribute("time_s", s.t_s);
      h5.commit();
      XdmfIndex xi;
      XdmfIndex::Grid g;
      g.name = "particles";
      g.time = s.t_s;
      g.topology = "Polyvertex";
      g.geometry_h5 = "particles.h5:/particles/position_m";
      g.n_points = s.p.size();
      g.attributes.push_back({"radius_m", "particles.h5:/particles/radius_m", r.size(), 1, false});
      g.attributes.push_back(
          {"velocity_m_per_s", "particles.h5:/particles/velocity_m_per_s", r.size(), 3, false});
      xi.add(g);
      xi.write(ctx.path("particles.xdmf"));
    }
  }
  ctx.log.info("neighbour rebuilds " + std::to_string(s.rebuilds()) + ", dangerous builds " +
               std::to_string(s.dangerous_builds()) + ", lost grains " +
               std::to_string(s.lost_count()));
}

// ---------------------------------------------------------------- focusjet converge
// dt sweep of an impact case (two grains, or one grain and one wall): peak normal force, contact
// time and normal restitution of the first contact against the elastic Hertz solution
// (Johnson 1985, ch. 11: F_max = 4/3 Y* sqrt(R*) d_max^1.5, d_max = (15 m* v^2 / (16 Y*
// sqrt(R*)))^0.4, t_c = 2 (d_max / v) int_0^1 (1 - x^2.5)^-1/2 dx = (4/5) B(2/5, 1/2) d_max / v,
// e = 1) when the contact is elastic (e = 1), else against the finest dt of the sweep. The
// contact time is taken between the zero crossings of the overlap, interpolated linearly between
// steps (second order), not counted in whole steps (first order).
struct ConvergeRow {
  double frac = 0, dt_s = 0, steps_per_contact = 0;
  double f_N = 0, t_s = 0, e = 0;
  double err_f = 0, err_t = 0, err_e = 0;  // relative errors (restitution: absolute)
  double run_s = 0;
};

ConvergeRow converge_level(const Case& cfg, double frac) {
  require_energy_tracking(cfg, "focusjet converge (its impact probe)");
  auto sys = build_system(cfg);
  System& s = *sys;
  const bool pair = s.walls.empty();
  if (!((pair && s.p.size() == 2) || (!pair && s.p.size() == 1 && s.walls.size() == 1)))
    throw RunRefused(
        "focusjet converge for granular.particles needs an impact case: two particles and no "
        "wall, or one particle and one wall (this case has " +
        std::to_string(s.p.size()) + " particles and " + std::to_string(s.walls.size()) +
        " walls)");
  const std::uint64_t id0 = s.p.id[0], id1 = pair ? s.p.id[1] : 0;
  s.init();
  check_initial_overlaps(cfg, s);
  double t_r = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.p.size(); ++i)
    t_r = std::min(t_r, rayleigh_time_s(s.materials[s.p.mat[i]], s.p.r_m[i]));
  const double fmax = cfg.real("granular.dt_max_rayleigh_fraction");
  if (frac > fmax * (1 + 1e-12) && !cfg.boolean("granular.force_dt"))
    throw RunRefused("granular.converge_dt_fractions: " + format_number(frac) +
                     " T_R exceeds the stable limit granular.dt_max_rayleigh_fraction = " +
                     format_number(fmax) + "; lower it or set granular.force_dt = true");
  ConvergeRow row;
  row.frac = frac;
  row.dt_s = frac * t_r;
  s.set_dt(row.dt_s);
  auto overlap = [&]() {
    const std::size_t i = static_cast<std::size_t>(s.index_of(id0));
    if (pair) {
      const std::size_t j = static_cast<std::size_t>(s.index_of(id1));
      return s.p.r_m[i] + s.p.r_m[j] - norm(s.p.x_m[i] - s.p.x_m[j]);
    }
    std::vector<WallHit> hits;
    s.walls[0]->contacts(s.p.x_m[i], s.p.r_m[i], 1e300, hits);
    double d = -std::numeric_limits<double>::infinity();
    for (const auto& h : hits) d = std::max(d, h.overlap_m);
    return d;
  };
  ImpactProbe probe;
  const double t_end = cfg.real("granular.end_time_s");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double t_on = nan, t_off = nan, d_prev = overlap();
  const auto t0 = std::chrono::steady_clock::now();
  while (s.t_s < t_end && !(probe.result().complete && !std::isnan(t_off))) {
    probe.before_step(s);
    s.step();
    probe.after_step(s);
    const double d = overlap();
    // zero crossing between the previous step and this one, linear in time
    const double tc = s.t_s - row.dt_s * d / (d - d_prev);
    if (std::isnan(t_on) && d_prev <= 0 && d > 0) t_on = tc;
    if (!std::isnan(t_on) && std::isnan(t_off) && d_prev > 0 && d <= 0) t_off = tc;
    d_prev = d;
  }
  row.run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ImpactResult& r = probe.result();
  if (!r.complete || std::isnan(t_off))
    throw RunRefused("focusjet converge: the first contact did not end by granular.end_time_s = " +
                     format_number(t_end) + " s at dt = " + format_number(frac) +
                     " T_R; raise end_time_s");
  row.f_N = r.max_normal_force_N;
  row.t_s = t_off - t_on;
  row.e = r.restitution_normal;
  row.steps_per_contact = row.t_s / row.dt_s;
  return row;
}

/// The pair's restitution coefficient (1: elastic, the Hertz solution is the reference).
double first_contact_restitution(const Case& cfg) {
  auto sys = build_system(cfg);
  System& s = *sys;
  s.init();
  const int mb = s.walls.empty() ? s.p.mat[1] : s.walls[0]->material();
  return s.material_pair(s.p.mat[0], mb).restitution;
}

struct HertzRef {
  double f_N, t_s, e;
};
HertzRef hertz_reference(const Case& cfg) {
  auto sys = build_system(cfg);
  System& s = *sys;
  s.init();
  const bool pair = s.walls.empty();
  const ContactProps p = pair ? s.props(0, 1) : s.wall_props(0, s.walls[0]->material());
  // relative normal approach speed along the line of centres (or the wall normal)
  Vec3 n, v = s.p.v_m_per_s[0];
  if (pair) {
    n = s.p.x_m[1] - s.p.x_m[0];
    v -= s.p.v_m_per_s[1];
  } else {
    std::vector<WallHit> hits;
    s.walls[0]->contacts(s.p.x_m[0], s.p.r_m[0], 1e300, hits);
    if (hits.empty()) throw RunRefused("focusjet converge: the particle does not face the wall");
    n = -hits[0].normal;
    const auto* pw = dynamic_cast<const PlaneWall*>(s.walls[0].get());
    if (pw) v -= pw->velocity();
  }
  n = n / norm(n);
  const double vn = dot(v, n);
  if (!(vn > 0)) throw RunRefused("focusjet converge: the bodies do not approach each other");
  const double dmax = hertz_max_overlap_m(p, vn);
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return {hertz_max_force_N(p, vn), 2.0 * integral * dmax / vn, 1.0};
}

/// Least-squares slope of log(err) against log(dt) over the rows with err > 0.
double observed_order(const std::vector<ConvergeRow>& rows, double ConvergeRow::*err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& r : rows) {
    if (!(r.*err > 0)) continue;
    const double x = std::log(r.dt_s), y = std::log(r.*err);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void converge_particles(RunContext& ctx) {
  const Case& cfg = ctx.cfg;
  std::vector<double> fr = cfg.reals("granular.converge_dt_fractions");
  std::sort(fr.begin(), fr.end(), std::greater<>());
  if (fr.size() < 2)
    throw cfg.error("granular.converge_dt_fractions", "needs at least two dt fractions");
  const bool elastic = first_contact_restitution(cfg) >= 1.0;
  std::vector<ConvergeRow> rows;
  Progress prog(ctx.log, "converge", static_cast<double>(fr.size()),
                static_cast<std::int64_t>(fr.size()));
  for (std::size_t k = 0; k < fr.size(); ++k) {
    ScopedTimer t(ctx.timers, "levels");
    rows.push_back(converge_level(cfg, fr[k]));
    prog.update(static_cast<std::int64_t>(k + 1), static_cast<double>(k + 1));
  }
  prog.finish(static_cast<std::int64_t>(fr.size()), static_cast<double>(fr.size()));
  HertzRef ref{};
  std::string what;
  std::size_t n_err = rows.size();
  if (elastic) {
    ref = hertz_reference(cfg);
    what = "elastic Hertz solution";
  } else {
    ref = {rows.back().f_N, rows.back().t_s, rows.back().e};
    what = "the finest dt (" + format_number(rows.back().frac) + " T_R; e < 1, no closed form)";
    n_err = rows.size() - 1;
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ConvergeRow& r = rows[k];
    if (k >= n_err) continue;
    r.err_f = std::abs(r.f_N - ref.f_N) / ref.f_N;
    r.err_t = std::abs(r.t_s - ref.t_s) / ref.t_s;
    r.err_e = std::abs(r.e - ref.e);
  }
  const std::vector<ConvergeRow> fit(rows.begin(), rows.begin() + static_cast<long>(n_err));
  const double of = observed_order(fit, &ConvergeRow::err_f),
               ot = observed_order(fit, &ConvergeRow::err_t),
               oe = observed_order(fit, &ConvergeRow::err_e);
  std::ostringstream csv, tab;
  csv << "dt_over_rayleigh_time,dt_s,steps_per_contact,peak_force_N,contact_time_s,restitution,"
         "err_peak_force_rel,err_contact_time_rel,err_restitution_abs,run_s\n";
  tab << "dt/T_R     dt [s]       steps/contact  F_max [N]        t_c [s]          e            "
         "|dF|/F     |dt_c|/t_c  |de|       run [s]\n";
  for (const auto& r : rows) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "%.6g,%.9e,%.3f,%.12e,%.12e,%.12f,%.6e,%.6e,%.6e,%.6e\n", r.frac,
                  r.dt_s, r.steps_per_contact, r.f_N, r.t_s, r.e, r.err_f, r.err_t, r.err_e,
                  r.run_s);
    csv << buf;
    std::snprintf(
        buf, sizeof buf, "%-9.5g  %.4e   %-13.1f  %.9e  %.9e  %.9f  %.3e  %.3e   %.3e  %.4f\n",
        r.frac, r.dt_s, r.steps_per_contact, r.f_N, r.t_s, r.e, r.err_f, r.err_t, r.err_e, r.run_s);
    tab << buf;
  }
  std::ostringstream head;
  head << std::setprecision(10) << "dt sweep of the first contact against " << what
       << ": F_max = " << ref.f_N << " N, t_c = " << ref.t_s << " s, e = " << ref.e
       << "; observed orders (least squares in log dt): peak force " << of << ", contact time "
       << ot << ", restitution " << oe;
  ctx.log.info(head.str());
  ctx.log.info(tab.str());
  atomic_write(ctx.path("converge.csv"), csv.str());
  auto& S = ctx.summary;
  S.set("converge_table", "converge.csv");
  S.set("converge_reference", what);
  S.set("reference_peak_force_N", ref.f_N);
  S.set("reference_contact_time_s", ref.t_s);
  S.set("reference_restitution", ref.e);
  if (std::isfinite(of)) S.set("order_peak_force", of);
  if (std::isfinite(ot)) S.set("order_contact_time", ot);
  if (std::isfinite(oe)) S.set("order_restitution", oe);
}

}  // namespace

void register_module(Registry& r) {
  Schema& s = r.schema();
  s.integer("granular.n_particles", 20000, Range::closed(1, 1e8), "number of grains N");
  s.real("granular.particle_diameter_m", 45e-6, Range::positive(), "grain diameter d [m]");
  s.integer("granular.seed", 1, Range::closed(0, 9.0e18), "random seed of the packing");
  material_keys(s, "granular.");
  s.string("granular.rolling_model", "epsd2", {"none", "epsd2", "epsd"},
           "rolling resistance: LIGGGHTS epsd2 (k_r = k_t R*^2), epsd (viscous) or none");
  s.string("granular.cohesion_model", "none", {"none", "sjkr", "jkr"},
           "cohesion: none, LIGGGHTS sjkr (energy density J/m^3, only in overlap) or full JKR "
           "(work of adhesion J/m^2, hysteretic)");
  s.real("granular.end_time_s", 1e-3, Range::positive(), "simulated time [s]");
  s.real("granular.dt_s", 0.0, Range::nonnegative(),
         "time step [s]; 0 = granular.dt_rayleigh_fraction x the Rayleigh time");
  s.real("granular.dt_rayleigh_fraction", 0.1, Range::left_open(0.0, 1.0),
         "dt as a fraction of the Rayleigh time of the smallest, softest grain [-]");
  s.real("granular.dt_max_rayleigh_fraction", 0.3, Range::left_open(0.0, 1.0),
         "stable limit: dt above this fraction of the Rayleigh time is refused [-]");
  s.integer("granular.min_steps_per_contact", 20, Range::closed(1, 1e6),
            "dt must resolve the Hertz contact time at the highest impact speed in this many "
            "steps [-]");
  s.boolean("granular.force_dt", false, "run even when dt breaks the Rayleigh or Hertz limits");
  s.real("granular.max_impact_speed_m_per_s", 0.0, Range::nonnegative(),
         "highest expected impact speed for the Hertz-time check [m/s]; 0 = estimated");
  s.reals("granular.gravity_m_per_s2", std::vector<double>{0.0, 0.0, -9.81}, Range::any(), 3,
          "gravity [m/s^2]");
  s.real("granular.skin_m", 0.0, Range::nonnegative(),
         "Verlet skin of the neighbour list [m]; 0 = 0.2 x the smallest radius");
  s.boolean("granular.leak_check", false,
            "count grains leaving the box domain_min_m..domain_max_m (frozen, reported)");
  s.reals("granular.domain_min_m", std::vector<double>{-1.0, -1.0, -1.0}, Range::any(), 3,
          "leak detector box, lower corner [m]");
  s.reals("granular.domain_max_m", std::vector<double>{1.0, 1.0, 1.0}, Range::any(), 3,
          "leak detector box, upper corner [m]");
  s.real("granular.max_initial_overlap_fraction", 0.02, Range::nonnegative(),
         "largest initial overlap accepted, as a fraction of R* (walls: of R) [-]");
  s.boolean("granular.energy_tracking", true,
            "energy bookkeeping: elastic energy and the dissipation by normal damping, sliding, "
            "rolling, cohesion and stiffness change; false: the pair kernel keeps only the "
            "springs (faster, bitwise the same trajectories), and summary.json has no elastic, "
            "dissipated or balance entries; granular.particles only (granular.jet and "
            "granular.angle_of_repose refuse false)");
  s.boolean("granular.impact_probe", true,
            "measure the first contact (peak force, overlap, duration, restitution, rebound)");
  s.boolean("granular.write_particles", true, "write particles.h5/.xdmf at the end");
  s.boolean("granular.write_checkpoint", false, "write checkpoint.bin at the end");
  s.integer("granular.checkpoint_every_steps", 0, Range::closed(0, 9e18),
            "write checkpoint.bin every this many steps (0 = never)");
  s.string("granular.restart_from", "", {}, "continue from this checkpoint file");
  s.reals("granular.converge_dt_fractions",
          std::vector<double>{0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625}, Range::positive(), 0,
          "focusjet converge: dt as fractions of the Rayleigh time, one run each [-]");

  auto mat = std::make_shared<Schema>(true);
  mat->string("name", std::nullopt, {}, "material name");
  material_keys(*mat, "");
  mat->boolean("rigid", false, "infinitely stiff (a rigid wall)");
  s.table_array("granular.materials", mat,
                "materials; when absent, one material from the granular.* material keys");

  auto part = std::make_shared<Schema>(true);
  part->reals("position_m", std::nullopt, Range::any(), 3, "centre [m]");
  part->reals("velocity_m_per_s", std::vector<double>{0, 0, 0}, Range::any(), 3, "velocity [m/s]");
  part->reals("angular_velocity_rad_per_s", std::vector<double>{0, 0, 0}, Range::any(), 3,
              "angular velocity [rad/s]");
  part->real("radius_m", 0.0, Range::nonnegative(),
             "radius [m]; 0 = granular.particle_diameter_m / 2");
  part->string("material", "", {}, "material name (default: the first)");
  part->integer("id", -1, Range::closed(-1, 4.0e9), "stable id (-1 = its index)");
  s.table_array("granular.particles", part, "explicit particles");

  auto wall = std::make_shared<Schema>(true);
  wall->string("type", "plane", {"plane", "cylinder"}, "analytic wall type");
  wall->reals("point_m", std::vector<double>{0, 0, 0}, Range::any(), 3,
              "a point of the plane / of the cylinder axis [m]");
  wall->reals("normal", std::vector<double>{0, 0, 1}, Range::any(), 3,
              "plane normal toward the grains [-]");
  wall->reals("axis", std::vector<double>{0, 0, 1}, Range::any(), 3, "cylinder axis [-]");
  wall->real("radius_m", 0.0, Range::nonnegative(), "cylinder inner radius [m]");
  wall->reals("velocity_m_per_s", std::vector<double>{0, 0, 0}, Range::any(), 3,
              "prescribed wall velocity [m/s]");
  wall->string("material", "", {}, "material name (default: the first)");
  s.table_array("granular.walls", wall, "analytic walls (plane, inside of a cylinder)");

  Runner run;
  run.kind = "granular.particles";
  run.doc = "DEM of explicitly listed particles and analytic walls, with an impact probe";
  run.validate = validate_particles;
  run.physics = [](const Case& c) {
    std::vector<PhysicsItem> v;
    v.push_back({"Hertz normal contact with restitution damping (LIGGGHTS)", true, ""});
    v.push_back({"Mindlin tangential with history and Coulomb limit", true, ""});
    const std::string rm = c.str("granular.rolling_model"), cm = c.str("granular.cohesion_model");
    v.push_back({"rolling friction (" + rm + ")", rm != "none",
                 rm == "none" ? "granular.rolling_model = none" : ""});
    v.push_back(
        {"cohesion (" + cm + ")", cm != "none",
         cm == "none" ? "granular.cohesion_model = none: the cohesion code is not run" : ""});
    v.push_back({"walls", !c.records("granular.walls").empty(), "none listed"});
    v.push_back({"gravity", norm(v3(c.reals("granular.gravity_m_per_s2"))) > 0, "zero"});
    v.push_back({"leak detector", c.boolean("granular.leak_check"), "granular.leak_check false"});
    return v;
  };
  run.run = run_particles;
  run.converge = converge_particles;
  r.add(std::move(run));
  r.add_preflight("granular.particles", [](const Case& c) {  // run_particles' start, no step
    auto sys = build_system(c);
    if (!c.str("granular.restart_from").empty()) sys->load(c.str("granular.restart_from"));
    sys->init();
    check_initial_overlaps(c, *sys);
    steps_to_end(c, choose_dt(c, *sys).dt_s);
  });
}

}  // namespace fj::granular
