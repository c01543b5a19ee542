// The engine's near-wall list (granular/system.hpp): a grain queries only the walls it was within
// reach of at the last list build. The list is a superset of the walls a grain can touch, so the
// run must be bitwise the same as with every grain querying every wall on every step
// (SystemParams::near_wall_list = false), for static and for translating walls (mesh and analytic),
// while interior grains are really left out of the list. The wall-gap skip (a grain without wall
// history skips its queries while its candidates are provably out of reach) is bitwise neutral
// too, and really skips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"

namespace fj::granular::mesh {
namespace {

constexpr double kR = 22.5e-6;

struct BoxRun {
  std::vector<Vec3> x, v, w;
  std::int64_t rebuilds = 0, near_builds = 0, wall_skips = 0;
  std::size_t listed = 0, max_contacts = 0, n = 0, n_walls = 0;
};

// nside^3 grains on a jittered lattice in a box, random grain velocities up to vel, gravity
// along -z. lid_v_m_per_s < 0: the box is one radius taller and closes on the grains: the whole
// mesh box translates down at lid_v (its side faces slide past the grains), or, with planes, the
// top plane alone does.
BoxRun run_box(bool mesh_walls, bool near, double lid_v_m_per_s, int steps, double vel = 0.3,
               bool gap_skip = true) {
  Material m;
  m.restitution = 0.5;
  SystemParams prm;
  prm.model = "hertz/mindlin/epsd2/none";
  prm.gravity_m_per_s2 = {0, 0, -9.81};
  prm.dt_s = 0.05 * rayleigh_time_s(m, kR);
  prm.near_wall_list = near;
  prm.wall_gap_skip = gap_skip;
  System s(prm);
  s.add_material(m);
  const int nside = 8;
  const double a = 2.05 * kR, L = nside * a;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uint64_t id = 0;
  for (int i = 0; i < nside; ++i)
    for (int j = 0; j < nside; ++j)
      for (int k = 0; k < nside; ++k)
        s.add_particle(id++, {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a},
                       vel * Vec3{u(rng), u(rng), u(rng)},
                       (vel / kR) * Vec3{u(rng), u(rng), u(rng)}, kR * (1 + 0.01 * u(rng)), 0);
  const Vec3 lo{0, 0, 0}, hi{L, L, L + (lid_v_m_per_s < 0 ? kR : 0.0)};
  const Vec3 lid_v{0, 0, lid_v_m_per_s};
  if (mesh_walls) {
    MeshWallOptions o;
    o.velocity_m_per_s = lid_v;
    s.add_wall(std::make_unique<TriangleMeshWall>(box(lo, hi, 3), o));
  } else {
    s.add_wall(std::make_unique<PlaneWall>(lo, Vec3{1, 0, 0}));
    s.add_wall(std::make_unique<PlaneWall>(lo, Vec3{0, 1, 0}));
    s.add_wall(std::make_unique<PlaneWall>(lo, Vec3{0, 0, 1}));
    s.add_wall(std::make_unique<PlaneWall>(hi, Vec3{-1, 0, 0}));
    s.add_wall(std::make_unique<PlaneWall>(hi, Vec3{0, -1, 0}));
    s.add_wall(std::make_unique<PlaneWall>(hi, Vec3{0, 0, -1}, lid_v));
  }
  s.init();
  BoxRun r;
  r.listed = s.engine().near.w.size();
  for (int k = 0; k < steps; ++k) {
    s.step();
    std::size_t c = 0;
    for (const auto& h : s.engine().wall_hist) c += static_cast<std::size_t>(h.n);
    r.max_contacts = std::max(r.max_contacts, c);
  }
  r.x = s.p.x_m;
  r.v = s.p.v_m_per_s;
  r.w = s.p.w_rad_s;
  r.rebuilds = s.rebuilds();
  r.near_builds = s.engine().near.builds;
  r.wall_skips = s.engine().near.skips;
  r.n = s.p.size();
  r.n_walls = s.walls.size();
  return r;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_same(const BoxRun& on, const BoxRun& off, std::size_t listed_on) {
  EXPECT_TRUE(same_bits(on.x, off.x));
  EXPECT_TRUE(same_bits(on.v, off.v));
  EXPECT_TRUE(same_bits(on.w, off.w));
  EXPECT_EQ(on.rebuilds, off.rebuilds);
  EXPECT_GT(on.max_contacts, 20u) << "grains must hit the walls";
  // with near_wall_list off every grain lists every wall; on, at the start only the outer layer
  // (centres 0.025 r + 1 % radius jitter from the wall, the next layer 2.05 r farther)
  EXPECT_EQ(off.listed, off.n * off.n_walls);
  EXPECT_EQ(on.listed, listed_on);
}

TEST(NearWallList, StaticMeshBoxBitwiseEqualToQueryingEveryWall) {
  const BoxRun on = run_box(true, true, 0, 1500), off = run_box(true, false, 0, 1500);
  expect_same(on, off, 8 * 8 * 8 - 6 * 6 * 6);  // one mesh: the grains of the outer layer
  EXPECT_GT(on.rebuilds, 2) << "grains must move by more than the skin";
}

TEST(NearWallList, TranslatingMeshBoxClosingOnTheGrainsBitwiseEqual) {
  const BoxRun on = run_box(true, true, -2.0, 1500, 0.05),
               off = run_box(true, false, -2.0, 1500, 0.05);
  expect_same(on, off, 8 * 8 * 8 - 7 * 6 * 6);  // the top layer is a radius off the lid
  // the list was refreshed because the walls moved, not only at neighbour rebuilds
  EXPECT_GT(on.near_builds, on.rebuilds + 2);
}

TEST(NearWallList, LidPlaneClosingOnTheGrainsBitwiseEqual) {
  const BoxRun on = run_box(false, true, -2.0, 1500, 0.05),
               off = run_box(false, false, -2.0, 1500, 0.05);
  expect_same(on, off, 5 * 8 * 8);  // one face layer for each plane but the lid
  EXPECT_GT(on.near_builds, on.rebuilds + 2);
}

TEST(WallGapSkip, StaticAndTranslatingMeshBoxesBitwiseEqualWithoutTheSkip) {
  for (const double lid_v : {0.0, -2.0}) {
    const double vel = lid_v < 0 ? 0.05 : 0.3;
    const BoxRun on = run_box(true, true, lid_v, 1500, vel, true),
                 off = run_box(true, true, lid_v, 1500, vel, false);
    EXPECT_TRUE(same_bits(on.x, off.x)) << "lid " << lid_v;
    EXPECT_TRUE(same_bits(on.v, off.v)) << "lid " << lid_v;
    EXPECT_TRUE(same_bits(on.w, off.w)) << "lid " << lid_v;
    EXPECT_EQ(on.near_builds, off.near_builds);
    EXPECT_GT(on.max_contacts, 20u) << "grains must hit the walls";
    EXPECT_EQ(off.wall_skips, 0);
    // the outer layer (a few hundred grains) over 1500 steps: most queries of grains off the
    // walls are skipped
    EXPECT_GT(on.wall_skips, 50000) << "lid " << lid_v;
  }
}

// Wall::candidates_distance_bound of the mesh: no hit of contacts_cached() from a centre moved by
// d is closer than the bound less |d| (the wall moved by t: less |d - t|), and inside a convex
// tube the bound is the distance to the wall (a face hit's distance when there is one).
TEST(WallGapSkip, MeshBoundLowerBoundsEveryHitAndIsTightInsideATube) {
  const double R = 7.1e-3, r = kR;
  TriangleMeshWall tube_wall(join(tube(R, 0.0, 4e-3, 64, 8), disk(R, 0.0, 64, 4)));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  std::vector<std::uint32_t> cand;
  std::vector<WallHit> hits;
  int n_hits = 0, n_tight = 0;
  for (int k = 0; k < 4000; ++k) {
    // a centre within 1.5 r of the side or of the bottom
    const double phi = 2 * kPi * u(rng), z = k % 2 ? 2e-3 * (1 + s(rng)) : r * (0.5 + u(rng));
    const double rho = k % 2 ? R - r * (0.5 + u(rng)) : R * std::sqrt(u(rng)) * 0.98;
    const Vec3 c{rho * std::cos(phi), rho * std::sin(phi), z};
    cand.clear();
    ASSERT_TRUE(tube_wall.candidates(c, r, 0.3 * r, cand));
    const double b = tube_wall.candidates_distance_bound(c, cand.data(), cand.size());
    ASSERT_TRUE(std::isfinite(b) || cand.empty());
    // from the centre itself: tight when the nearest feature is a face
    hits.clear();
    tube_wall.contacts_cached(c, r, 0.0, cand.data(), cand.size(), hits);
    double dmin = std::numeric_limits<double>::infinity();
    for (const WallHit& h : hits) dmin = std::min(dmin, r - h.overlap_m);
    for (const WallHit& h : hits) {
      EXPECT_GE(r - h.overlap_m, b - 1e-15) << "centre " << k;
      if (feature_kind(h.feature_id) == HitKind::kFace && r - h.overlap_m == dmin) {
        EXPECT_NEAR(b, dmin, 1e-15) << "centre " << k;
        ++n_tight;
      }
    }
    // from a displaced centre (0.2 r), the same candidates
    const Vec3 d = 0.2 * r * Vec3{s(rng), s(rng), s(rng)};
    hits.clear();
    tube_wall.contacts_cached(c + d, r, 0.0, cand.data(), cand.size(), hits);
    for (const WallHit& h : hits) {
      EXPECT_GE(r - h.overlap_m, b - norm(d) - 1e-15) << "centre " << k;
      ++n_hits;
    }
  }
  EXPECT_GT(n_hits, 1000);
  EXPECT_GT(n_tight, 500);
  // a translated wall: the same bound relative to the wall
  MeshWallOptions o;
  o.velocity_m_per_s = {0, 0, -1.0};
  TriangleMeshWall moving(tube(R, 0.0, 4e-3, 64, 8), o);
  const Vec3 c{R - 1.2 * r, 0.0, 2e-3};
  cand.clear();
  ASSERT_TRUE(moving.candidates(c, r, 0.5 * r, cand));
  const double b0 = moving.candidates_distance_bound(c, cand.data(), cand.size());
  moving.advance(0.0, 1e-6);  // moves by 1 um along the axis
  hits.clear();
  moving.contacts_cached(c, r, 0.3 * r, cand.data(), cand.size(), hits);
  ASSERT_FALSE(hits.empty());
  for (const WallHit& h : hits) EXPECT_GE(r - h.overlap_m, b0 - 1e-6 - 1e-15);
}

}  // namespace
}  // namespace fj::granular::mesh
