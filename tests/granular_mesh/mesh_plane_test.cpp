// Mesh plane == analytic plane: a flat surface split into triangles gives exactly the contact of
// fj::granular::PlaneWall (same overlap, same normal, one contact, one feature id) wherever the
// sphere sits: triangle interiors, shared edges, shared vertices, random points.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "granular/walls.hpp"

namespace fj::granular::mesh {
namespace {

constexpr double kR = 22.5e-6;  // grain radius [m]
constexpr double kSkin = 4.5e-6;

// In-plane sample points of a rectangle corner + a e1 + b e2 split n1 x n2: vertices, edge
// midpoints (horizontal, vertical, diagonal) and centroids, plus random points.
std::vector<std::pair<double, double>> samples(int n1, int n2, std::mt19937_64& rng, int n_rand) {
  std::vector<std::pair<double, double>> s;
  for (int j = 1; j < n2; ++j)
    for (int i = 1; i < n1; ++i) {
      const double a = static_cast<double>(i) / n1, b = static_cast<double>(j) / n2;
      const double da = 1.0 / n1, db = 1.0 / n2;
      s.push_back({a, b});                            // interior vertex
      s.push_back({a + 0.5 * da, b});                 // horizontal edge
      s.push_back({a, b + 0.5 * db});                 // vertical edge
      s.push_back({a + 0.5 * da, b + 0.5 * db});      // diagonal
      s.push_back({a + da * 2 / 3, b + db / 3});      // centroid
      s.push_back({a + da / 3, b + db * 2 / 3});      // centroid
      s.push_back({a + 1e-13 * da, b - 1e-13 * db});  // just off a vertex
    }
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int k = 0; k < n_rand; ++k) s.push_back({u(rng), u(rng)});
  return s;
}

struct Case {
  Vec3 corner, e1, e2;
  bool alternate;
};

void check_plane(const Case& c, double tol_rel) {
  const int n1 = 7, n2 = 5;
  TriangleMeshWall wall(rectangle(c.corner, c.e1, c.e2, n1, n2, c.alternate));
  ASSERT_EQ(wall.info().n_patches, 1u);
  // interior edges and vertices inactive; only the rim is active
  EXPECT_EQ(wall.info().n_active_edges, static_cast<std::size_t>(2 * (n1 + n2)));
  EXPECT_EQ(wall.info().n_active_vertices, static_cast<std::size_t>(2 * (n1 + n2)));
  Vec3 n = cross(c.e1, c.e2);
  n = n / norm(n);
  const PlaneWall plane(c.corner, n);
  const PlaneWall plane_back(c.corner, -n);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> hgt(-1.15 * kR, 1.15 * kR);
  std::size_t n_checked = 0;
  double max_dov = 0.0, max_dn = 0.0;
  for (auto [a, b] : samples(n1, n2, rng, 400)) {
    for (int rep = 0; rep < 3; ++rep) {
      double h = hgt(rng);
      if (std::abs(h) < 1e-3 * kR) h = 0.5 * kR;
      const Vec3 x = c.corner + c.e1 * a + c.e2 * b + n * h;
      std::vector<WallHit> hm, ha;
      wall.contacts(x, kR, kSkin, hm);
      (h > 0 ? plane : plane_back).contacts(x, kR, kSkin, ha);
      ASSERT_EQ(hm.size(), ha.size()) << "a=" << a << " b=" << b << " h=" << h;
      if (ha.empty()) continue;
      EXPECT_EQ(hm[0].feature_id, 0u);  // the single patch
      EXPECT_EQ(feature_kind(hm[0].feature_id), HitKind::kFace);
      const double dov = std::abs(hm[0].overlap_m - ha[0].overlap_m);
      const double dn = norm(hm[0].normal - ha[0].normal);
      max_dov = std::max(max_dov, dov);
      max_dn = std::max(max_dn, dn);
      EXPECT_LE(dov, tol_rel * kR);
      EXPECT_LE(dn, tol_rel);
      EXPECT_LE(norm(hm[0].point_m - ha[0].point_m), tol_rel * kR + 1e-15 * norm(x));
      ++n_checked;
    }
  }
  EXPECT_GT(n_checked, 500u);
  std::printf(
      "[plane] %zu contacts: max |overlap - plane| = %.3e m (%.2e r), max |n - n_plane| = "
      "%.3e\n",
      n_checked, max_dov, max_dov / kR, max_dn);
}

TEST(MeshPlane, AxisAlignedSplitPlaneEqualsAnalyticPlaneExactly) {
  // z = 0: the patch plane is exactly (0,0,1), offset 0: equality to the last bit
  check_plane({{-3e-4, -2e-4, 0.0}, {6e-4, 0, 0}, {0, 4e-4, 0}, false}, 0.0);
  check_plane({{-3e-4, -2e-4, 0.0}, {6e-4, 0, 0}, {0, 4e-4, 0}, true}, 0.0);
}

TEST(MeshPlane, TiltedSplitPlaneEqualsAnalyticPlaneToRoundoff) {
  const Vec3 e1{5e-4, 1e-4, 2e-4}, e2{-1e-4, 3e-4, 1.5e-4};
  check_plane({{1e-3, -2e-3, 5e-4}, e1, e2, false}, 2e-12);
  check_plane({{1e-3, -2e-3, 5e-4}, e1, e2, true}, 2e-12);
}

TEST(MeshPlane, RollingAcrossTrianglesKeepsOneFeatureAndContinuousOverlap) {
  // a sphere moved in small steps along a line crossing edges and vertices at constant height
  TriangleMeshWall wall(rectangle({0, 0, 0}, {1e-3, 0, 0}, {0, 1e-3, 0}, 10, 10, true));
  const double h = 0.9 * kR;
  for (int k = 0; k <= 2000; ++k) {
    const double s = 1e-4 + 8e-4 * k / 2000.0;
    std::vector<WallHit> hits;
    wall.contacts({s, 0.5 * s + 2e-4, h}, kR, kSkin, hits);
    ASSERT_EQ(hits.size(), 1u) << "s=" << s;
    EXPECT_EQ(hits[0].feature_id, 0u);
    EXPECT_EQ(hits[0].overlap_m, kR - h);
    EXPECT_EQ(hits[0].normal.z, 1.0);
  }
}

TEST(MeshPlane, BeyondTheRimEdgeAndCornerContactsAreTheDistanceToTheFiniteRectangle) {
  const double L = 1e-3;
  TriangleMeshWall wall(rectangle({0, 0, 0}, {L, 0, 0}, {0, L, 0}, 4, 4));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.05 * L, 1.05 * L), hz(-kR, kR);
  int n_edge = 0, n_vertex = 0, n_face = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 x{u(rng), u(rng), hz(rng)};
    const Vec3 q{std::clamp(x.x, 0.0, L), std::clamp(x.y, 0.0, L), 0.0};
    const double d = norm(x - q);
    std::vector<WallHit> hits;
    wall.contacts(x, kR, kSkin, hits);
    if (d > kR + kSkin) {
      EXPECT_TRUE(hits.empty());
      continue;
    }
    ASSERT_EQ(hits.size(), 1u) << x.x << " " << x.y << " " << x.z;
    EXPECT_NEAR(hits[0].overlap_m, kR - d, 1e-15);
    EXPECT_NEAR(norm(hits[0].normal - (x - q) / d), 0.0, 1e-9);
    const int clamped = (x.x != q.x) + (x.y != q.y);
    const HitKind want = clamped == 0   ? HitKind::kFace
                         : clamped == 1 ? HitKind::kEdge
                                        : HitKind::kVertex;
    EXPECT_EQ(feature_kind(hits[0].feature_id), want);
    n_face += want == HitKind::kFace;
    n_edge += want == HitKind::kEdge;
    n_vertex += want == HitKind::kVertex;
  }
  EXPECT_GT(n_edge, 20);
  EXPECT_GT(n_vertex, 1);
  EXPECT_GT(n_face, 1000);
}

}  // namespace
}  // namespace fj::granular::mesh
