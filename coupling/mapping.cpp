// focusjet coupling: scene mapping (see mapping.hpp).
#include "coupling/mapping.hpp"
#include "common/format.hpp"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace fj::coupling {

Override set_real(const std::string& key, double v) {
  return {key, format_number(v, 15)};
}

Override set_integer(const std::string& key, std::int64_t v) {
  return {key, std::to_string(v)};
}

std::vector<std::string> to_set_arguments(const Overrides& o) {
  std::vector<std::string> out;
  out.reserve(o.size());
  for (const auto& x : o) out.push_back(x.key + "=" + x.value);
  return out;
}

DemMapping map_to_dem(const ScenePoint& p, double tube_diameter_grains, double packing_fraction) {
  if (!(p.tube_inner_diameter_m > 0) || !(p.fill_height_m > 0) || !(p.particle_diameter_m > 0) ||
      !(tube_diameter_grains > 0) || !(packing_fraction > 0 && packing_fraction < 1))
    throw std::invalid_argument(
        "map_to_dem: diameters, fill height and packing fraction must be "
        "positive (packing fraction below 1)");
  DemMapping m;
  const double d = p.particle_diameter_m;
  m.tube_diameter_m = tube_diameter_grains * d;
  m.scale = m.tube_diameter_m / p.tube_inner_diameter_m;
  m.fill_height_m = p.fill_height_m * m.scale;
  const double pi = std::numbers::pi;
  const double column_volume_m3 =
      0.25 * pi * m.tube_diameter_m * m.tube_diameter_m * m.fill_height_m;
  const double grain_volume_m3 = pi * d * d * d / 6.0;
  m.n_particles = std::llround(packing_fraction * column_volume_m3 / grain_volume_m3);
  // Room for the jet: the fill again plus one tube diameter (grains above L_T count as lost).
  m.tube_length_m = 2.0 * m.fill_height_m + m.tube_diameter_m;
  return m;
}

Overrides liquid_sets(const ScenePoint& p) {
  return {set_real("scene.tube_inner_diameter_m", p.tube_inner_diameter_m),
          set_real("scene.fill_height_m", p.fill_height_m),
          set_real("scene.drop_height_m", p.drop_height_m),
          set_real("scene.rebound_velocity_m_per_s", p.rebound_velocity_m_per_s)};
}

Overrides granular_sets(const ScenePoint& p, const DemMapping& m, std::int64_t seed) {
  return {set_real("scene.drop_height_m", p.drop_height_m),
          set_real("scene.rebound_velocity_m_per_s", p.rebound_velocity_m_per_s),
          set_real("granular.particle_diameter_m", p.particle_diameter_m),
          set_integer("granular.n_particles", m.n_particles),
          set_integer("granular.seed", seed),
          set_real("granular_jet.tube_diameter_m", m.tube_diameter_m),
          set_real("granular_jet.tube_length_m", m.tube_length_m)};
}

}  // namespace fj::coupling
