// Mesh box == analytic box. Inside: the contacts are those of the six analytic planes (count,
// overlaps, normals), also in the corners where three planes touch. Outside (convex side): exactly
// one contact, the distance to the solid box, classified face / edge / vertex by how many
// coordinates the closest point clamps; never a second contact from an edge next to a face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "granular/walls.hpp"

namespace fj::granular::mesh {
namespace {

constexpr double kR = 22.5e-6, kSkin = 4.5e-6;
const Vec3 kLo{-2e-4, -1e-4, 0.0}, kHi{3e-4, 2e-4, 4e-4};

bool less_hit(const WallHit& a, const WallHit& b) {
  if (a.normal.x != b.normal.x) return a.normal.x < b.normal.x;
  if (a.normal.y != b.normal.y) return a.normal.y < b.normal.y;
  return a.normal.z < b.normal.z;
}

TEST(MeshBox, InsideEqualsTheSixAnalyticPlanes) {
  TriangleMeshWall wall(box(kLo, kHi, 3));
  EXPECT_EQ(wall.info().n_patches, 6u);
  EXPECT_EQ(wall.info().n_boundary_edges, 0u);
  const std::vector<PlaneWall> planes{{kLo, {1, 0, 0}},  {kHi, {-1, 0, 0}}, {kLo, {0, 1, 0}},
                                      {kHi, {0, -1, 0}}, {kLo, {0, 0, 1}},  {kHi, {0, 0, -1}}};
  std::mt19937_64 rng(3);
  // sample near the walls, edges and corners: each coordinate within 1.3 r of a face or anywhere
  auto coord = [&](double lo, double hi) {
    std::uniform_real_distribution<double> u(0, 1);
    const double w = u(rng);
    const double off = 1e-3 * kR + 1.3 * kR * u(rng);
    if (w < 0.35) return lo + off;
    if (w < 0.7) return hi - off;
    return lo + (hi - lo) * u(rng);
  };
  std::size_t n_multi = 0, n_total = 0;
  double max_d = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 x{coord(kLo.x, kHi.x), coord(kLo.y, kHi.y), coord(kLo.z, kHi.z)};
    std::vector<WallHit> hm, ha;
    wall.contacts(x, kR, kSkin, hm);
    for (const auto& p : planes) p.contacts(x, kR, kSkin, ha);
    ASSERT_EQ(hm.size(), ha.size()) << x.x << " " << x.y << " " << x.z;
    std::sort(hm.begin(), hm.end(), less_hit);
    std::sort(ha.begin(), ha.end(), less_hit);
    for (std::size_t i = 0; i < hm.size(); ++i) {
      EXPECT_EQ(feature_kind(hm[i].feature_id), HitKind::kFace);
      const double d = std::abs(hm[i].overlap_m - ha[i].overlap_m);
      max_d = std::max(max_d, d);
      EXPECT_LE(d, 1e-20);  // axis-aligned planes: exact up to the offset's roundoff
      EXPECT_EQ(hm[i].normal.x, ha[i].normal.x);
      EXPECT_EQ(hm[i].normal.y, ha[i].normal.y);
      EXPECT_EQ(hm[i].normal.z, ha[i].normal.z);
    }
    n_multi += hm.size() >= 2;
    n_total += hm.size();
  }
  EXPECT_GT(n_multi, 1000u);  // edges and corners of the inside were sampled
  std::printf("[box inside] %zu contacts (%zu spheres with 2-3), max |overlap diff| = %.3e m\n",
              n_total, n_multi, max_d);
}

TEST(MeshBox, OutsideGivesOneContactAtTheDistanceToTheSolidBox) {
  TriangleMeshWall wall(box(kLo, kHi, 3));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int counts[3] = {0, 0, 0};
  double max_d = 0;
  for (int k = 0; k < 30000; ++k) {
    // a point within 1.2 r outside the box
    Vec3 x{kLo.x - 1.2 * kR + (kHi.x - kLo.x + 2.4 * kR) * u(rng),
           kLo.y - 1.2 * kR + (kHi.y - kLo.y + 2.4 * kR) * u(rng),
           kLo.z - 1.2 * kR + (kHi.z - kLo.z + 2.4 * kR) * u(rng)};
    const bool inside =
        x.x > kLo.x && x.x < kHi.x && x.y > kLo.y && x.y < kHi.y && x.z > kLo.z && x.z < kHi.z;
    if (inside) continue;
    const Vec3 q{std::clamp(x.x, kLo.x, kHi.x), std::clamp(x.y, kLo.y, kHi.y),
                 std::clamp(x.z, kLo.z, kHi.z)};
    const double d = norm(x - q);
    std::vector<WallHit> hm;
    wall.contacts(x, kR, kSkin, hm);
    if (d > kR + kSkin) {
      EXPECT_TRUE(hm.empty());
      continue;
    }
    ASSERT_EQ(hm.size(), 1u) << x.x << " " << x.y << " " << x.z;
    const double dd = std::abs(hm[0].overlap_m - (kR - d));
    max_d = std::max(max_d, dd);
    EXPECT_LE(dd, 1e-18);
    EXPECT_LE(norm(hm[0].normal - (x - q) / d), 1e-9);
    const int clamped = (x.x != q.x) + (x.y != q.y) + (x.z != q.z);
    const HitKind want = clamped == 1   ? HitKind::kFace
                         : clamped == 2 ? HitKind::kEdge
                                        : HitKind::kVertex;
    EXPECT_EQ(feature_kind(hm[0].feature_id), want);
    ++counts[clamped - 1];
  }
  EXPECT_GT(counts[0], 1000);
  EXPECT_GT(counts[1], 100);
  EXPECT_GT(counts[2], 5);
  std::printf("[box outside] face %d edge %d vertex %d, max |overlap diff| = %.3e m\n", counts[0],
              counts[1], counts[2], max_d);
}

}  // namespace
}  // namespace fj::granular::mesh
