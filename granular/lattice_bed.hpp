// focusjet granular: a bed of grains on a touching simple-cubic lattice (1 % jitter) filling a
// vertical tube from its flat bottom up, every grain moving axially at one speed: the impact scene
// of the gas benchmark and of the gas momentum test (Hertz-Mindlin contacts, epsd2 rolling, glass).
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "granular/system.hpp"
#include "granular/walls.hpp"

namespace fj::granular {

/// n grains of diameter d_m in a tube of radius R_m (axis z through the origin, bottom at z = 0),
/// on lattice columns |i|, |j| <= half_width, jittered by the generator seeded with `seed`, moving
/// at vz_m_per_s; step 0.1 of the Rayleigh time. The system is initialised.
inline std::unique_ptr<System> falling_lattice_bed(int n, double d_m, double R_m, double vz_m_per_s,
                                                   std::uint64_t seed, int half_width) {
  Material glass;
  SystemParams prm;
  prm.dt_s = 0.1 * rayleigh_time_s(glass, 0.5 * d_m);
  prm.model = "hertz/mindlin/epsd2/none";
  auto s = std::make_unique<System>(prm);
  s->add_material(glass);
  s->add_wall(std::make_unique<CylinderWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, R_m));
  s->add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> j(-0.005 * d_m, 0.005 * d_m);
  const double a = 0.999 * d_m;
  int placed = 0;
  for (int k = 0; placed < n; ++k)
    for (int iy = -half_width; iy <= half_width && placed < n; ++iy)
      for (int ix = -half_width; ix <= half_width && placed < n; ++ix) {
        const double x = ix * a, y = iy * a;
        if (std::hypot(x, y) > R_m - 0.51 * d_m) continue;
        s->add_particle(static_cast<std::uint64_t>(placed),
                        {x + j(rng), y + j(rng), 0.5 * d_m + k * a}, {0, 0, vz_m_per_s}, {},
                        0.5 * d_m, 0);
        ++placed;
      }
  s->init();
  return s;
}

}  // namespace fj::granular
