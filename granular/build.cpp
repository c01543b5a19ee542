// focusjet granular: building a DEM system from a case (materials, particles, walls) and the
// checks of its start (initial overlaps, the time step against the Rayleigh and Hertz limits).
#include "granular/build.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "granular/module.hpp"
#include "granular/walls.hpp"

namespace fj::granular {

Vec3 v3(const std::vector<double>& v) {
  return {v.at(0), v.at(1), v.at(2)};
}

namespace {

int material_index(const Record& cfg, const System& s, const std::string& name,
                   const std::string& key) {
  if (name.empty()) return 0;
  for (std::size_t k = 0; k < s.materials.size(); ++k)
    if (s.materials[k].name == name) return static_cast<int>(k);
  throw cfg.error(key, "unknown material '" + name + "'; define it in [[granular.materials]]");
}

}  // namespace

Material material_from(const Record& r, const std::string& pre, const std::string& name) {
  Material m;
  m.name = name;
  m.density_kg_per_m3 = r.real(pre + "density_kg_per_m3");
  m.youngs_modulus_Pa = r.real(pre + "youngs_modulus_Pa");
  m.poisson_ratio = r.real(pre + "poisson_ratio");
  m.restitution = r.real(pre + "restitution");
  m.friction = r.real(pre + "friction");
  m.rolling_friction = r.real(pre + "rolling_friction");
  m.work_of_adhesion_J_per_m2 = r.real(pre + "work_of_adhesion_J_per_m2");
  m.cohesion_energy_density_J_per_m3 = r.real(pre + "cohesion_energy_density_J_per_m3");
  m.rolling_viscous_damping = r.real(pre + "rolling_viscous_damping");
  return m;
}

std::string model_name(const Record& cfg) {
  return "hertz/mindlin/" + cfg.str("granular.rolling_model") + "/" +
         cfg.str("granular.cohesion_model");
}

void require_energy_tracking(const Record& cfg, const std::string& what) {
  if (!cfg.boolean("granular.energy_tracking"))
    throw cfg.error(
        "granular.energy_tracking",
        "false is not allowed with " + what +
            ": the impact probe reads the contact's stored normal force and overlap, "
            "which only the energy bookkeeping keeps (set granular.impact_probe = false, "
            "or energy_tracking = true)");
}

std::unique_ptr<System> build_system(const Record& cfg) {
  SystemParams prm;
  prm.gravity_m_per_s2 = v3(cfg.reals("granular.gravity_m_per_s2"));
  prm.skin_m = cfg.real("granular.skin_m");
  prm.domain_check = cfg.boolean("granular.leak_check");
  prm.domain_min_m = v3(cfg.reals("granular.domain_min_m"));
  prm.domain_max_m = v3(cfg.reals("granular.domain_max_m"));
  prm.model = model_name(cfg);
  prm.energy_tracking = cfg.boolean("granular.energy_tracking");
  auto sys = std::make_unique<System>(prm);
  System& s = *sys;
  const auto& mats = cfg.records("granular.materials");
  if (mats.empty()) {
    s.add_material(material_from(cfg, "granular.", "default"));
  } else {
    for (const auto& m : mats) {
      Material mm = material_from(m, "", m.str("name"));
      mm.rigid = m.boolean("rigid");
      s.add_material(mm);
    }
  }
  const double r_default = 0.5 * cfg.real("granular.particle_diameter_m");
  std::uint64_t k = 0;
  for (const auto& pr : cfg.records("granular.particles")) {
    const std::int64_t id = pr.integer("id");
    const double r = pr.real("radius_m") > 0 ? pr.real("radius_m") : r_default;
    s.add_particle(id >= 0 ? static_cast<std::uint64_t>(id) : k, v3(pr.reals("position_m")),
                   v3(pr.reals("velocity_m_per_s")), v3(pr.reals("angular_velocity_rad_per_s")), r,
                   material_index(cfg, s, pr.str("material"), "granular.particles"));
    ++k;
  }
  std::uint64_t wk = 0;
  for (const auto& w : cfg.records("granular.walls")) {
    const int m = material_index(cfg, s, w.str("material"), "granular.walls");
    if (w.str("type") == "plane") {
      s.add_wall(std::make_unique<PlaneWall>(v3(w.reals("point_m")), v3(w.reals("normal")),
                                             v3(w.reals("velocity_m_per_s")), m, wk));
    } else {
      s.add_wall(std::make_unique<CylinderWall>(v3(w.reals("point_m")), v3(w.reals("axis")),
                                                w.real("radius_m"), v3(w.reals("velocity_m_per_s")),
                                                m, wk));
    }
    ++wk;
  }
  return sys;
}

void check_initial_overlaps(const Record& cfg, const System& s) {
  const double lim = cfg.real("granular.max_initial_overlap_fraction");
  if (s.steps() > 0) return;  // a restart continues from a valid state
  s.find_pair_entry([&](std::size_t i, std::size_t j, const ContactState&) {
    const double d = s.p.r_m[i] + s.p.r_m[j] - norm(s.p.x_m[i] - s.p.x_m[j]);
    const double R = s.p.r_m[i] * s.p.r_m[j] / (s.p.r_m[i] + s.p.r_m[j]);
    if (d > lim * R)
      throw RunRefused("grains " + std::to_string(s.p.id[i]) + " and " + std::to_string(s.p.id[j]) +
                       " overlap by " + format_number(d) + " m = " + format_number(d / R) +
                       " R* at the start, above the limit "
                       "granular.max_initial_overlap_fraction = " +
                       format_number(lim));
    return false;
  });
  s.find_wall_contact([&](std::size_t i, const WallContact& c) {
    const double d = c.s.delta_m;
    if (d > lim * s.p.r_m[i])
      throw RunRefused("grain " + std::to_string(s.p.id[i]) + " overlaps wall " +
                       std::to_string(c.wall) + " (" + s.walls[c.wall]->name() + ") by " +
                       format_number(d) + " m = " + format_number(d / s.p.r_m[i]) +
                       " R at the start, above the limit "
                       "granular.max_initial_overlap_fraction = " +
                       format_number(lim));
    return false;
  });
}

StepReport choose_dt(const Record& cfg, System& s) {
  StepReport r;
  r.rayleigh_time_s = std::numeric_limits<double>::infinity();
  double vmax = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    r.rayleigh_time_s =
        std::min(r.rayleigh_time_s, rayleigh_time_s(s.materials[s.p.mat[i]], s.p.r_m[i]));
    vmax = std::max(vmax, norm(s.p.v_m_per_s[i]));
  }
  double vwall = 0;
  for (const auto& wr : cfg.records("granular.walls"))
    vwall = std::max(vwall, norm(v3(wr.reals("velocity_m_per_s"))));
  // speed bound: head-on pairs, moving walls, a fall across the packing, released overlaps
  double extent = 0;
  if (!s.p.x_m.empty()) {
    Vec3 lo = s.p.x_m[0], hi = s.p.x_m[0];
    for (const auto& x : s.p.x_m) {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    extent = norm(hi - lo);
  }
  double v_overlap = 0;
  const Energies e = s.energies();
  double mmin = 1e300;
  for (double m : s.p.m_kg) mmin = std::min(mmin, m);
  if (e.elastic > 0 && mmin < 1e300) v_overlap = std::sqrt(2.0 * e.elastic / (0.5 * mmin));
  const double g = norm(s.prm.gravity_m_per_s2);
  r.max_impact_speed_m_per_s = cfg.real("granular.max_impact_speed_m_per_s");
  if (r.max_impact_speed_m_per_s <= 0)
    r.max_impact_speed_m_per_s = 2.0 * vmax + vwall + std::sqrt(2.0 * g * extent) + v_overlap;
  // Hertz time: the shortest over the grain materials/sizes against grains and walls
  r.hertz_time_s = std::numeric_limits<double>::infinity();
  if (r.max_impact_speed_m_per_s > 0) {
    for (std::size_t i = 0; i < s.p.size(); ++i) {
      const Body b{s.p.r_m[i], s.p.m_kg[i], s.p.I_kg_m2[i]};
      for (std::size_t m = 0; m < s.materials.size(); ++m) {
        const ContactProps pp = mix(s.material_pair(s.p.mat[i], static_cast<int>(m)), b, b);
        const ContactProps pw =
            mix(s.material_pair(s.p.mat[i], static_cast<int>(m)), b, Body::wall());
        r.hertz_time_s =
            std::min({r.hertz_time_s, hertz_contact_time_s(pp, r.max_impact_speed_m_per_s),
                      hertz_contact_time_s(pw, r.max_impact_speed_m_per_s)});
      }
    }
  }
  const bool force = cfg.boolean("granular.force_dt");
  const double frac = cfg.real("granular.dt_rayleigh_fraction");
  const double fmax = cfg.real("granular.dt_max_rayleigh_fraction");
  r.dt_s = cfg.real("granular.dt_s") > 0 ? cfg.real("granular.dt_s") : frac * r.rayleigh_time_s;
  if (r.dt_s > fmax * r.rayleigh_time_s * (1 + 1e-12) && !force)
    throw RunRefused(
        "dt = " + format_number(r.dt_s) + " s = " + format_number(r.dt_s / r.rayleigh_time_s) +
        " T_R exceeds the stable limit granular.dt_max_rayleigh_fraction = " + format_number(fmax) +
        " of the Rayleigh time T_R = " + format_number(r.rayleigh_time_s) +
        " s (smallest, softest grain); lower it or set granular.force_dt = true");
  const double nmin = static_cast<double>(cfg.integer("granular.min_steps_per_contact"));
  if (std::isfinite(r.hertz_time_s) && r.dt_s > r.hertz_time_s / nmin * (1 + 1e-12) && !force)
    throw RunRefused("dt = " + format_number(r.dt_s) + " s resolves the Hertz contact time " +
                     format_number(r.hertz_time_s) + " s at the highest expected impact speed " +
                     format_number(r.max_impact_speed_m_per_s) +
                     " m/s in fewer than "
                     "granular.min_steps_per_contact = " +
                     format_number(nmin) + " steps; lower dt or set granular.force_dt = true");
  s.set_dt(r.dt_s);
  return r;
}

}  // namespace fj::granular
