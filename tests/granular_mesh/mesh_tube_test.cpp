// The 64-gon tube mesh against (a) the exact polygon and (b) the analytic cylinder
// fj::granular::CylinderWall. The polygon is circumscribed about the circle of radius R (faces
// tangent), so for a sphere of radius a whose centre is at distance r from the axis and angle dphi
// from the nearest face centre, the face overlap is a - (R - r cos dphi) and the cylinder's is a -
// (R - r): the cylinder overlap exceeds the deepest mesh overlap by r (1 - cos dphi), between 0
// (face centre) and the sagitta r (1 - cos(pi/n)) (vertical edge). Near a vertical edge (concave
// seen from inside) the sphere touches both neighbouring facets: both face contacts are real and
// kept; the edge itself never adds a contact. Also: the builders' tube, bottom and cap survive an
// STL round trip with their patch and edge structure (the comparison with the LIGGGHTS baseline's
// own STL files is the optional `anchor` test, mesh_anchor_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <vector>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/stl.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "granular/walls.hpp"

namespace fj::granular::mesh {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = 45e-6, kA = 0.5 * kD, kSkin = 0.1 * kD;
constexpr double kRT = 10 * kD;         // tube radius [m]
constexpr double kLT = 6.533101045e-3;  // tube length [m]
constexpr int kNseg = 64, kNz = 36;

TEST(MeshTube, FaceContactsAreTheExactPolygonAndWithinTheSagittaOfTheCylinder) {
  TriangleMeshWall wall(tube(kRT, 0.0, kLT, kNseg, kNz));
  EXPECT_EQ(wall.info().n_triangles, 2u * kNseg * kNz);
  EXPECT_EQ(wall.info().n_patches, static_cast<std::size_t>(kNseg));  // one patch per facet strip
  const CylinderWall cyl({0, 0, 0}, {0, 0, 1}, kRT);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uphi(0, 2 * kPi), uz(0.5e-3, kLT - 0.5e-3),
      ugap(-0.8 * kSkin, 2.5e-6);
  double max_gap_excess = 0.0, max_poly_err = 0.0;
  int n_two = 0, n_checked = 0;
  for (int k = 0; k < 40000; ++k) {
    // a sphere near the wall; every 4th exactly at a vertical edge angle
    double phi = uphi(rng);
    if (k % 4 == 0) phi = (std::floor(phi / (2 * kPi / kNseg)) + 0.5) * 2 * kPi / kNseg;
    const double r = kRT - kA + ugap(rng);
    const Vec3 x{r * std::cos(phi), r * std::sin(phi), uz(rng)};
    // exact polygon: facets whose plane is within reach and whose strip contains the projection
    std::vector<std::pair<int, double>> want;  // facet, overlap
    for (int i = 0; i < kNseg; ++i) {
      const double th = 2 * kPi * i / kNseg;
      const double dist = kRT - r * std::cos(phi - th);
      const double tang = r * std::sin(phi - th);
      if (dist <= kA + kSkin && std::abs(tang) <= kRT * std::tan(kPi / kNseg) * (1 + 1e-12))
        want.push_back({i, kA - dist});
    }
    std::vector<WallHit> hm, hc;
    wall.contacts(x, kA, kSkin, hm);
    cyl.contacts(x, kA, kSkin, hc);
    ASSERT_EQ(hm.size(), want.size()) << "phi=" << phi << " r=" << r;
    double deepest = -1.0;
    for (const WallHit& h : hm) {
      EXPECT_EQ(feature_kind(h.feature_id), HitKind::kFace);
      const double th = std::atan2(-h.normal.y, -h.normal.x);
      const int i = static_cast<int>(std::lround(th / (2 * kPi / kNseg)) + kNseg) % kNseg;
      bool found = false;
      for (auto [fi, ov] : want)
        if (fi == i) {
          found = true;
          max_poly_err = std::max(max_poly_err, std::abs(h.overlap_m - ov));
          EXPECT_NEAR(h.overlap_m, ov, 1e-17);
        }
      EXPECT_TRUE(found) << "unexpected facet " << i;
      deepest = std::max(deepest, h.overlap_m);
    }
    n_two += hm.size() == 2;
    if (hc.empty() || hm.empty()) continue;
    // the cylinder is never less deep, and at most deeper by the sagitta r (1 - cos(pi/n))
    const double excess = hc[0].overlap_m - deepest;
    const double sagitta = r * (1 - std::cos(kPi / kNseg));
    EXPECT_GE(excess, -1e-17);
    EXPECT_LE(excess, sagitta + 1e-17);
    max_gap_excess = std::max(max_gap_excess, excess);
    ++n_checked;
  }
  EXPECT_GT(n_two, 100);
  EXPECT_GT(n_checked, 10000);
  std::printf(
      "[tube] %d spheres vs cylinder: max(cyl - mesh overlap) = %.4e m, sagitta bound "
      "r_max(1-cos(pi/64)) = %.4e m; max |mesh - exact polygon| = %.3e m; %d spheres on two "
      "facets\n",
      n_checked, max_gap_excess, (kRT - kA + 2.5e-6) * (1 - std::cos(kPi / kNseg)), max_poly_err,
      n_two);
}

TEST(MeshTube, EdgeNeverAddsAContactFromInsideButDoesFromOutside) {
  TriangleMeshWall wall(tube(kRT, 0.0, kLT, kNseg, kNz));
  const double phi_e = kPi / kNseg;  // a vertical edge
  const double rv = kRT / std::cos(kPi / kNseg);
  // outside, radially beyond the edge: exactly one contact, the edge, at distance s
  for (double s : {0.1 * kA, 0.5 * kA, 0.99 * kA}) {
    const Vec3 x{(rv + s) * std::cos(phi_e), (rv + s) * std::sin(phi_e), 1e-3};
    std::vector<WallHit> hm;
    wall.contacts(x, kA, 0.0, hm);
    ASSERT_EQ(hm.size(), 1u);
    EXPECT_EQ(feature_kind(hm[0].feature_id), HitKind::kEdge);
    EXPECT_NEAR(hm[0].overlap_m, kA - s, 1e-17);
  }
}

void expect_same_triangles(const TriangleList& a, const TriangleList& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t t = 0; t < a.size(); ++t)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, norm(a[t][c] - b[t][c]));
  EXPECT_LE(worst, tol);
}

TEST(MeshTube, BuiltMeshesSurviveAnStlRoundTripWithTheirPatchesAndEdges) {
  // the scene's meshes as the baseline generator makes them (tube.stl, bottom.stl, cap.stl),
  // written as ASCII STL (17 significant digits) and read back bitwise
  const auto dir = std::filesystem::path(FOCUSJET_BINARY_DIR) / "test-scratch" / "mesh_tube_stl";
  std::filesystem::create_directories(dir);
  const TriangleList tb = tube(kRT, 0.0, kLT, kNseg, kNz);
  const TriangleList bt = disk(kRT / std::cos(kPi / kNseg) * 1.02, 0.0, kNseg, 4);
  const TriangleList cp = hemispherical_cap({0, 0, 0}, 0.98 * kRT, kNseg, 16);
  for (const auto& [name, tris] : {std::pair{"tube", &tb}, {"bottom", &bt}, {"cap", &cp}}) {
    const std::string f = (dir / (std::string(name) + ".stl")).string();
    write_stl_ascii(f, *tris, name);
    expect_same_triangles(read_stl(f), *tris, 0.0);
  }
  TriangleMeshWall t(read_stl((dir / "tube.stl").string()));
  EXPECT_EQ(t.info().n_triangles, 2u * kNseg * kNz);               // 4608, as tube.stl
  EXPECT_EQ(t.info().n_patches, static_cast<std::size_t>(kNseg));  // one patch per facet strip
  TriangleMeshWall b(read_stl((dir / "bottom.stl").string()));
  EXPECT_EQ(b.info().n_patches, 1u);
  EXPECT_EQ(b.info().n_active_edges, static_cast<std::size_t>(kNseg));  // only the rim
}

TEST(MeshTube, RoundBottomIsWithinItsFacetSagittaOfTheSphere) {
  // Vertices on the sphere: every facet lies inside the ball, so a sphere inside the bowl is at
  // least as deep in the mesh as in the true hemisphere, and deeper by at most the largest facet
  // sagitta max_t (R - distance of facet t's plane from the centre), computed from the mesh.
  const int nseg = 64, nlat = 16;
  const TriangleList tris = round_bottom(kRT, 0.0, nseg, nlat);
  TriangleMeshWall bot(tris);
  double sag = 0;
  for (std::size_t t = 0; t + 2 * nseg < tris.size(); ++t) {  // all but the equator band
    Vec3 n = cross(tris[t][1] - tris[t][0], tris[t][2] - tris[t][0]);
    n = n / norm(n);
    sag = std::max(sag, kRT - std::abs(dot(n, tris[t][0])));
  }
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  double max_excess = 0;
  for (int k = 0; k < 5000; ++k) {
    const double th = 2 * kPi * u(rng), pol = 0.4 * kPi * u(rng);  // away from the equator
    const Vec3 dir{std::sin(pol) * std::cos(th), std::sin(pol) * std::sin(th), -std::cos(pol)};
    const double gap = kA - 1e-6 * u(rng);  // centre-to-sphere-surface distance
    const Vec3 x = dir * (kRT - gap);
    std::vector<WallHit> hm;
    bot.contacts(x, kA, kSkin, hm);
    ASSERT_FALSE(hm.empty());
    double deepest = -1;
    for (const auto& h : hm) deepest = std::max(deepest, h.overlap_m);
    const double exact = kA - gap;  // against the true sphere
    EXPECT_GE(deepest, exact - 1e-17);
    EXPECT_LE(deepest, exact + sag + 1e-17);
    max_excess = std::max(max_excess, deepest - exact);
  }
  std::printf("[round bottom] max(mesh - sphere overlap) = %.4e m <= facet sagitta %.4e m\n",
              max_excess, sag);
}

}  // namespace
}  // namespace fj::granular::mesh
