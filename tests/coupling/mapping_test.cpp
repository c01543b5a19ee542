// Scene mapping (coupling/mapping.hpp): the scaled DEM tube reproduces the paper's grain counts.
#include "coupling/mapping.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

namespace {

using fj::coupling::map_to_dem;
using fj::coupling::ScenePoint;

// The paper's DEM (and anchors/dem-baseline): D_T = 20 d = 0.9 mm, L_T = 6.533 mm, N = 10k /
// 20k / 35k at L_G,dem = 0.2 / 0.4 / 0.7 L_T for phi = 0.574. The real-tube L_G with the same
// aspect ratio is L_G,dem x 14.2 / 0.9.
TEST(Mapping, PaperGrainCountsFromTheAspectRatio) {
  const double L_T = 6.533101045e-3, d = 45e-6;
  for (auto [frac, N] : {std::pair{0.2, 10000}, {0.4, 20000}, {0.7, 35000}}) {
    ScenePoint p;
    p.tube_inner_diameter_m = 14.2e-3;
    p.particle_diameter_m = d;
    p.fill_height_m = frac * L_T * 14.2e-3 / (20 * d);
    const auto m = map_to_dem(p, 20, 0.574);
    EXPECT_NEAR(m.tube_diameter_m, 0.9e-3, 1e-15);
    EXPECT_NEAR(m.fill_height_m, frac * L_T, 1e-15);
    // N = phi (pi D^2/4) L / (pi d^3/6) = 1.5 phi 20^2 L / d: 20000 at 0.4 L_T within one grain
    EXPECT_NEAR(static_cast<double>(m.n_particles), N, 0.001 * N) << frac;
    EXPECT_GT(m.tube_length_m, 2 * m.fill_height_m);
  }
}

TEST(Mapping, SetsCarryTheSameScene) {
  ScenePoint p;
  p.fill_height_m = 0.06;
  p.drop_height_m = 0.11;
  p.rebound_velocity_m_per_s = 0.05;
  const auto ls = fj::coupling::to_set_arguments(fj::coupling::liquid_sets(p));
  EXPECT_NE(std::find(ls.begin(), ls.end(), "scene.fill_height_m=0.06"), ls.end());
  EXPECT_NE(std::find(ls.begin(), ls.end(), "scene.drop_height_m=0.11"), ls.end());
  const auto m = map_to_dem(p, 10, 0.574);
  const auto gs = fj::coupling::to_set_arguments(fj::coupling::granular_sets(p, m, 7));
  EXPECT_NE(std::find(gs.begin(), gs.end(), "scene.drop_height_m=0.11"), gs.end());
  EXPECT_NE(std::find(gs.begin(), gs.end(), "scene.rebound_velocity_m_per_s=0.05"), gs.end());
  EXPECT_NE(std::find(gs.begin(), gs.end(), "granular.seed=7"), gs.end());
  EXPECT_NE(
      std::find(gs.begin(), gs.end(), "granular.n_particles=" + std::to_string(m.n_particles)),
      gs.end());
}

TEST(Mapping, BadInputThrows) {
  ScenePoint p;
  EXPECT_THROW(map_to_dem(p, 20, 1.0), std::invalid_argument);
  EXPECT_THROW(map_to_dem(p, 0, 0.5), std::invalid_argument);
  p.fill_height_m = -1;
  EXPECT_THROW(map_to_dem(p, 20, 0.5), std::invalid_argument);
}

}  // namespace
