// Optional comparison with the LIGGGHTS baseline of the granular scene (label `anchor`, outside
// the default suite; FOCUSJET_DEM_BASELINE names the baseline folder, tests/support/
// dem_baseline.hpp): the builders reproduce its STL files (tube, bottom, cap of the granular
// focused jet scene of Kobayashi, Pradipto & Tagawa), and its settled N = 10000 packing reads
// whole and obeys its own physics (diameter, density, inside the tube, above the floor).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/lammps_data.hpp"
#include "granular/mesh/stl.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "tests/support/dem_baseline.hpp"

namespace fj::granular::mesh {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = 45e-6;
constexpr double kRT = 10 * kD;         // tube radius [m]
constexpr double kLT = 6.533101045e-3;  // tube length [m]
constexpr int kNseg = 64, kNz = 36;

void expect_same_triangles(const TriangleList& a, const TriangleList& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t t = 0; t < a.size(); ++t)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, norm(a[t][c] - b[t][c]));
  EXPECT_LE(worst, tol);
}

TEST(MeshAnchor, BuildersReproduceTheBaselineStlFiles) {
  const auto base =
      fj::test::dem_baseline({"meshes/tube.stl", "meshes/bottom.stl", "meshes/cap.stl"});
  if (base.empty()) return;
  const auto m = base / "meshes";
  // 9 significant digits in the files: ~5e-13 m at these sizes
  expect_same_triangles(read_stl(m / "tube.stl"), tube(kRT, 0.0, kLT, kNseg, kNz), 2e-12);
  expect_same_triangles(read_stl(m / "bottom.stl"),
                        disk(kRT / std::cos(kPi / kNseg) * 1.02, 0.0, kNseg, 4), 2e-12);
  expect_same_triangles(read_stl(m / "cap.stl"),
                        hemispherical_cap({0, 0, 0}, 0.98 * kRT, kNseg, 16), 2e-12);
  TriangleMeshWall t(read_stl(m / "tube.stl"));
  EXPECT_EQ(t.info().n_triangles, 4608u);
  EXPECT_EQ(t.info().n_patches, 64u);
  TriangleMeshWall b(read_stl(m / "bottom.stl"));
  EXPECT_EQ(b.info().n_patches, 1u);
  EXPECT_EQ(b.info().n_active_edges, 64u);  // only the rim
}

TEST(MeshAnchor, BaselineSettledPacking) {
  const auto base = fj::test::dem_baseline({"data/settled_N10000.data.gz"});
  if (base.empty()) return;
  const Packing p = read_lammps_data((base / "data/settled_N10000.data.gz").string());
  ASSERT_EQ(p.size(), 10000u);
  ASSERT_TRUE(p.has_velocities);
  const double R_T = 450e-6;
  double zmax = 0, vmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.diameter_m[i], 45e-6, 1e-12);
    EXPECT_EQ(p.density_kg_per_m3[i], 2500.0);
    // settled grains: inside the tube (a 64-gon whose faces are tangent to R_T, tube.stl) and
    // above the floor, overlaps far below a micron
    double wall_gap = 1.0;
    for (int k = 0; k < 64; ++k) {
      const double th = 2 * kPi * k / 64;
      wall_gap = std::min(
          wall_gap, R_T - (p.position_m[i].x * std::cos(th) + p.position_m[i].y * std::sin(th)));
    }
    EXPECT_GT(wall_gap, 0.5 * p.diameter_m[i] - 1e-7);
    EXPECT_GT(p.position_m[i].z, 0.5 * p.diameter_m[i] - 1e-7);
    zmax = std::max(zmax, p.position_m[i].z);
    vmax = std::max(vmax, norm(p.velocity_m_per_s[i]));
  }
  // bed height about 0.22 L_T (README of the baseline); its top grain a bit above
  EXPECT_GT(zmax, 0.2 * 6.533e-3);
  EXPECT_LT(zmax, 0.3 * 6.533e-3);
  std::printf("[data] N=%zu top z=%.4e m, max |v|=%.3e m/s\n", p.size(), zmax, vmax);
}

}  // namespace
}  // namespace fj::granular::mesh
