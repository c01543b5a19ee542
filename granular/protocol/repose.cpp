// focusjet granular/protocol: the angle-of-repose (cylinder lifting) case, see repose.hpp.
#include "granular/protocol/repose.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "granular/module.hpp"
#include "granular/protocol/lattice_fill.hpp"
#include "granular/protocol/observables.hpp"
#include "granular/protocol/schedule_wall.hpp"
#include "granular/protocol/util.hpp"
#include "granular/system.hpp"

namespace fj::granular::protocol {

namespace {

/// Steps until rms < thr (after t_min, checked every `every` steps) or t_max; returns the steps.
std::int64_t run_until(System& s, double t_min, double t_max, double thr, int every,
                       const std::function<bool(std::int64_t)>& stop = {}) {
  const auto n_max = static_cast<std::int64_t>(std::ceil(t_max / s.prm.dt_s));
  const auto n_min = static_cast<std::int64_t>(std::ceil(t_min / s.prm.dt_s));
  std::int64_t k = 0;
  for (; k < n_max; ++k) {
    if (k % every == 0) {
      if (stop && stop(k)) break;
      if (thr > 0 && k >= n_min && rms_speed(s) < thr) break;
    }
    s.step();
  }
  return k;
}

}  // namespace

void RoughPlate::contacts(const Vec3& c, double r, double skin, std::vector<WallHit>& out) const {
  const double reach = r + rb_ + skin;
  if (c.z - z0_ >= reach) return;
  const auto i0 = static_cast<std::int64_t>(std::floor((c.x - reach) / a_ + 0.5));
  const auto i1 = static_cast<std::int64_t>(std::floor((c.x + reach) / a_ + 0.5));
  const auto j0 = static_cast<std::int64_t>(std::floor((c.y - reach) / a_ + 0.5));
  const auto j1 = static_cast<std::int64_t>(std::floor((c.y + reach) / a_ + 0.5));
  constexpr std::int64_t kOff = std::int64_t{1} << 24;
  for (std::int64_t i = i0; i <= i1; ++i)
    for (std::int64_t j = j0; j <= j1; ++j) {
      const Vec3 b{static_cast<double>(i) * a_, static_cast<double>(j) * a_, z0_};
      const Vec3 d = c - b;
      const double dist = norm(d);
      if (!(dist > 0)) continue;
      const double gap = dist - rb_;  // centre to the bump surface
      if (gap >= r + skin) continue;
      const Vec3 n = d / dist;
      const auto fid = static_cast<std::uint64_t>((i + kOff) * (2 * kOff) + (j + kOff));
      out.push_back({fid, n, r - gap, b + rb_ * n, {}});
    }
}

void OpenCylinder::contacts(const Vec3& c, double r, double skin, std::vector<WallHit>& out) const {
  const double rho = std::hypot(c.x, c.y);
  if (c.z >= zb_) {
    const double gap = R_ - rho;  // inside: distance to the surface
    if (gap < 0 || gap >= r + skin || !(rho > 0)) return;
    const Vec3 n{-c.x / rho, -c.y / rho, 0};
    out.push_back({0, n, r - gap, Vec3{c.x / rho * R_, c.y / rho * R_, c.z}, {}});
    return;
  }
  if (!(rho > 0)) return;
  const Vec3 q{c.x / rho * R_, c.y / rho * R_, zb_};  // nearest point of the rim circle
  const Vec3 e = c - q;
  const double dist = norm(e);
  if (!(dist > 0) || dist >= r + skin) return;
  out.push_back({1, e / dist, r - dist, q, {}});
}

double heap_flank_angle_deg(const std::vector<std::pair<double, double>>& cells, double base_m,
                            double fit_low, double fit_high, int* n_used, double* rms_m) {
  double hmax = -std::numeric_limits<double>::infinity();
  for (const auto& c : cells) hmax = std::max(hmax, c.second);
  const double H = hmax - base_m;
  double n = 0, sr = 0, sh = 0, srr = 0, srh = 0;
  std::vector<std::pair<double, double>> used;
  for (const auto& [r, h] : cells) {
    const double f = (h - base_m) / H;
    if (f < fit_low || f > fit_high) continue;
    used.emplace_back(r, h);
    n += 1, sr += r, sh += h, srr += r * r, srh += r * h;
  }
  if (n_used) *n_used = static_cast<int>(n);
  const double den = n * srr - sr * sr;
  if (n < 3 || !(den > 0) || !(H > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double slope = (n * srh - sr * sh) / den, h0 = (sh - slope * sr) / n;
  if (rms_m) {
    double e2 = 0;
    for (const auto& [r, h] : used) e2 += (h - h0 - slope * r) * (h - h0 - slope * r);
    *rms_m = std::sqrt(e2 / n);
  }
  return std::atan(-slope) * 180.0 / kPi;
}

ReposeResult run_repose(const ReposeConfig& C, std::uint64_t seed, Log* log, Timers* timers) {
  const auto w0 = std::chrono::steady_clock::now();
  auto info = [&](const std::string& s) {
    if (log) log->info(s);
  };
  const double r = 0.5 * C.diameter_m, Rc = 0.5 * C.cylinder_diameter_m;
  Material m = C.material;
  m.name = "glass";
  if (C.youngs_modulus_Pa > 0) m.youngs_modulus_Pa = C.youngs_modulus_Pa;
  m.work_of_adhesion_J_per_m2 = C.cohesion == "jkr" ? C.cohesion_value : 0.0;
  m.cohesion_energy_density_J_per_m3 = C.cohesion == "sjkr" ? C.cohesion_value : 0.0;
  SystemParams prm;
  prm.dt_s = C.dt_rayleigh_fraction * rayleigh_time_s(m, r);
  prm.gravity_m_per_s2 = {0, 0, -C.gravity_m_per_s2};
  prm.model = "hertz/mindlin/" + C.rolling + "/" + C.cohesion;
  // the lattice column is at most N / (grains per layer) layers tall
  const double a = C.lattice_spacing_d * C.diameter_m, jit = C.lattice_jitter_d * C.diameter_m;
  const double z_first = r + 0.75 * C.diameter_m;  // above the bumps (tops at z = r)
  const LatticeFill fill =
      lattice_fill(C.n_particles, Rc - r - jit - 1e-3 * r, a, jit, z_first, seed);
  if (fill.per_layer == 0)
    throw RunRefused("cylinder of diameter " + format_number(C.cylinder_diameter_m) +
                     " m is too narrow for grains of " + format_number(C.diameter_m) + " m");
  const double column =
      z_first + static_cast<double>(C.n_particles / static_cast<int>(fill.per_layer) + 1) * a;
  // the heap spreads to a radius ~ (3 V / (pi tan(theta)))^(1/3); a generous leak box
  const double reach = std::max(
      8 * Rc, 3 * std::cbrt(3.0 * C.n_particles * C.diameter_m * C.diameter_m * C.diameter_m));
  prm.domain_check = true;
  prm.domain_min_m = {-reach, -reach, -2 * C.diameter_m};
  prm.domain_max_m = {reach, reach, column + 4 * Rc};
  System s(prm);
  s.timers = timers;
  s.add_material(m);
  s.add_material(m);
  s.add_wall(std::make_unique<RoughPlate>(C.diameter_m, r, 0.0, 1));
  auto sched = std::make_shared<MotionSchedule>();
  sched->set(0, {}, {}, true);
  s.add_wall(std::make_unique<ScheduledWall>(std::make_unique<OpenCylinder>(Rc, 0.0, 1), sched));
  for (std::size_t n = 0; n < fill.x_m.size(); ++n)
    s.add_particle(static_cast<std::uint64_t>(n + 1), fill.x_m[n], {}, {}, r, 0);
  s.init();
  std::int64_t k_fill = run_until(s, C.settle_min_time_s, C.settle_max_time_s,
                                  C.settle_rms_speed_m_per_s, C.check_every_steps);
  double ztop = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) ztop = std::max(ztop, s.p.x_m[i].z + r);
  info("repose seed " + std::to_string(seed) + ": " + std::to_string(C.n_particles) +
       " grains settled in the cylinder (" + std::to_string(k_fill) +
       " steps, dt = " + format_number(s.prm.dt_s) + " s, column top " +
       format_number(ztop / C.diameter_m, 3) + " d, rms " + format_number(rms_speed(s)) + " m/s)");
  // lift: the rim rises from z = 0 to the column top + d
  sched->change(s.t_s, {0, 0, C.lift_speed_m_per_s}, true);
  const double t_lift = (ztop + C.diameter_m) / C.lift_speed_m_per_s;
  const std::int64_t k_lift = run_until(s, t_lift, t_lift, 0, C.check_every_steps);
  sched->change(s.t_s, {}, false);
  const std::int64_t k_rest = run_until(s, C.rest_min_time_s, C.rest_max_time_s,
                                        C.rest_rms_speed_m_per_s, C.check_every_steps);
  ReposeResult res;
  res.steps = k_fill + k_lift + k_rest;
  res.lost = s.lost_count();
  double rm = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (!s.p.lost[i]) {
      ++res.n_particles;
      rm = std::max(rm, std::hypot(s.p.x_m[i].x, s.p.x_m[i].y) + r);
    }
  res.heap_radius_m = rm;
  surface_profile_cells(s.p.x_m, s.p.r_m, s.p.lost, C.diameter_m, rm + C.diameter_m, &res.cells);
  const double base = r;  // bump tops
  double hmax = base;
  for (const auto& c : res.cells) hmax = std::max(hmax, c.second);
  res.heap_height_m = hmax - base;
  res.angle_deg =
      heap_flank_angle_deg(res.cells, base, C.fit_low, C.fit_high, &res.fit_cells, &res.fit_rms_m);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  info("repose seed " + std::to_string(seed) + ": lift " + std::to_string(k_lift) + " + rest " +
       std::to_string(k_rest) + " steps (rms " + format_number(rms_speed(s)) +
       " m/s); heap height " + format_number(res.heap_height_m / C.diameter_m, 3) + " d, radius " +
       format_number(res.heap_radius_m / C.diameter_m, 3) + " d; angle " +
       (std::isfinite(res.angle_deg) ? format_number(res.angle_deg, 4) + " deg"
                                     : std::string("undefined")) +
       " from " + std::to_string(res.fit_cells) + " cells (rms residual " +
       format_number(res.fit_rms_m / C.diameter_m, 3) + " d), " + format_number(res.wall_s, 3) +
       " s wall");
  return res;
}

namespace {

void validate(const Case& c) {
  if (!c.boolean("granular.energy_tracking"))
    throw c.error("granular.energy_tracking",
                  "false is for granular.particles runs: granular.angle_of_repose does not "
                  "take it (it runs with the energy bookkeeping)");
  if (c.real("granular_repose.fit_low") >= c.real("granular_repose.fit_high"))
    throw c.error("granular_repose.fit_low", "must be below granular_repose.fit_high");
  if (c.real("granular_repose.cylinder_diameter_m") < 4 * c.real("granular.particle_diameter_m"))
    throw c.error("granular_repose.cylinder_diameter_m", "narrower than 4 grain diameters");
}

std::vector<PhysicsItem> physics(const Case& c) {
  const std::string coh = c.str("granular_repose.cohesion");
  return {
      {"Hertz-Mindlin contacts, restitution damping, Coulomb sliding", true,
       "LIGGGHTS conventions"},
      {"rolling friction " + c.str("granular_repose.rolling"),
       c.str("granular_repose.rolling") != "none", ""},
      {"cohesion " + coh, coh != "none",
       coh == "sjkr"  ? "energy density [J/m^3] in overlap"
       : coh == "jkr" ? "JKR work of adhesion [J/m^2]"
                      : "no cohesion"},
      {"softened Young's modulus", c.real("granular_repose.youngs_modulus_Pa") > 0,
       "calibration at a lower modulus (larger step); the angle is set by friction and cohesion"},
      {"rough plate of fixed spheres, lifted open cylinder", true, "see repose.hpp"},
  };
}

void run(RunContext& ctx) {
  const Case& c = ctx.cfg;
  ReposeConfig C;
  const std::string g = "granular_repose.";
  C.n_particles = static_cast<int>(c.integer("granular.n_particles"));
  C.diameter_m = c.real("granular.particle_diameter_m");
  C.seed = static_cast<std::uint64_t>(c.integer("granular.seed"));
  C.material = material_from(c, "granular.", "glass");
  C.repeats = static_cast<int>(c.integer(g + "repeats"));
  C.youngs_modulus_Pa = c.real(g + "youngs_modulus_Pa");
  C.rolling = c.str(g + "rolling");
  C.cohesion = c.str(g + "cohesion");
  C.cohesion_value = c.real(g + "cohesion_value");
  C.dt_rayleigh_fraction = c.real(g + "dt_rayleigh_fraction");
  C.cylinder_diameter_m = c.real(g + "cylinder_diameter_m");
  C.settle_rms_speed_m_per_s = c.real(g + "settle_rms_speed_m_per_s");
  C.settle_min_time_s = c.real(g + "settle_min_time_s");
  C.settle_max_time_s = c.real(g + "settle_max_time_s");
  C.lift_speed_m_per_s = c.real(g + "lift_speed_m_per_s");
  C.rest_rms_speed_m_per_s = c.real(g + "rest_rms_speed_m_per_s");
  C.rest_min_time_s = c.real(g + "rest_min_time_s");
  C.rest_max_time_s = c.real(g + "rest_max_time_s");
  C.fit_low = c.real(g + "fit_low");
  C.fit_high = c.real(g + "fit_high");
  std::vector<double> ang;
  auto& S = ctx.summary;
  for (int k = 0; k < C.repeats; ++k) {
    const ReposeResult r =
        run_repose(C, C.seed + static_cast<std::uint64_t>(k), &ctx.log, &ctx.timers);
    const std::string p = "repeat" + std::to_string(k) + "_";
    if (std::isfinite(r.angle_deg)) {
      S.set(p + "angle_deg", r.angle_deg);
      ang.push_back(r.angle_deg);
    }
    S.set(p + "heap_height_m", r.heap_height_m);
    S.set(p + "heap_radius_m", r.heap_radius_m);
    S.set(p + "fit_cells", r.fit_cells);
    S.set(p + "fit_rms_residual_m", r.fit_rms_m);
    S.set(p + "lost_particles", r.lost);
    S.set(p + "time_steps", r.steps);
    S.set(p + "wall_s", r.wall_s);
    atomic_write(ctx.path("heap_profile_" + std::to_string(k) + ".csv"), [&](std::ostream& os) {
      os << "# heap surface: highest grain top per d x d cell (see repose.hpp)\nr_m,h_m\n"
         << std::setprecision(9);
      for (const auto& [rr, h] : r.cells) os << rr << ',' << h << '\n';
    });
  }
  if (ang.empty()) throw RunRefused("no repeat gave a heap flank to fit (too few grains?)");
  double mean = 0;
  for (double a : ang) mean += a / static_cast<double>(ang.size());
  double var = 0;
  for (double a : ang) var += (a - mean) * (a - mean);
  S.set("n_particles", C.n_particles);
  S.set("repeats", static_cast<std::int64_t>(ang.size()));
  S.set("angle_of_repose_deg", mean);
  if (ang.size() > 1)
    S.set("angle_of_repose_std_deg", std::sqrt(var / static_cast<double>(ang.size() - 1)));
  ctx.log.info("angle of repose " + format_number(mean, 4) + " deg over " +
               std::to_string(ang.size()) + " repeats (cohesion " + C.cohesion + " " +
               format_number(C.cohesion_value) + ")");
}

}  // namespace

void register_repose(Registry& r) {
  Schema& s = r.schema();
  const std::string g = "granular_repose.";
  s.integer(g + "repeats", 3, Range::closed(1, 100), "repeats with seeds seed, seed + 1, ...");
  s.real(g + "youngs_modulus_Pa", 5e6, Range::nonnegative(),
         "Young's modulus of the calibration runs (0 = granular.youngs_modulus_Pa; default the "
         "baseline's pouring modulus 5 MPa) [Pa]");
  s.string(g + "rolling", std::string("epsd2"), {"none", "epsd2", "epsd"}, "rolling friction");
  s.string(g + "cohesion", std::string("sjkr"), {"none", "sjkr", "jkr"},
           "cohesion: sjkr (value [J/m^3]) or jkr (value = work of adhesion [J/m^2])");
  s.real(g + "cohesion_value", 1e-3, Range::nonnegative(),
         "the paper's cohesion value 1e-3 [J/m^3 sjkr, J/m^2 jkr]");
  s.real(g + "dt_rayleigh_fraction", 0.2, Range::left_open(0.0, 1.0),
         "time step / Rayleigh time [-]");
  s.real(g + "cylinder_diameter_m", 12 * 45e-6, Range::positive(),
         "diameter of the lifted cylinder [m]");
  s.real(g + "settle_rms_speed_m_per_s", 5e-3, Range::nonnegative(),
         "fill: settled when the rms speed is below this [m/s]");
  s.real(g + "settle_min_time_s", 5e-3, Range::nonnegative(), "fill: minimum time [s]");
  s.real(g + "settle_max_time_s", 0.03, Range::positive(), "fill: time limit [s]");
  s.real(g + "lift_speed_m_per_s", 0.05, Range::positive(), "cylinder lifting speed [m/s]");
  s.real(g + "rest_rms_speed_m_per_s", 2e-3, Range::nonnegative(),
         "heap at rest when the rms speed is below this [m/s]");
  s.real(g + "rest_min_time_s", 5e-3, Range::nonnegative(), "rest: minimum time [s]");
  s.real(g + "rest_max_time_s", 0.05, Range::positive(), "rest: time limit [s]");
  s.real(g + "fit_low", 0.2, Range::closed(0.0, 1.0),
         "flank fit: lowest cell height / heap height [-]");
  s.real(g + "fit_high", 0.8, Range::closed(0.0, 1.0),
         "flank fit: highest cell height / heap height [-]");
  r.add(Runner{"granular.angle_of_repose",
               "angle of repose (cylinder lifting on a rough plate): heap flank angle and its "
               "spread over repeats, to calibrate friction, rolling friction and cohesion",
               validate,
               physics,
               run,
               {}});
}

}  // namespace fj::granular::protocol
