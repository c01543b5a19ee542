// Prescribed translation: a moving mesh seen from a sphere equals the mesh at rest seen from the
// sphere shifted by -v t (tube frame == lab frame, geometrically), and reports its velocity.
#include <gtest/gtest.h>

#include <vector>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"

namespace fj::granular::mesh {
namespace {

TEST(MeshMotion, TranslatingMeshEqualsShiftedSphere) {
  const double R = 4.5e-4, a = 22.5e-6;
  const TriangleList tris = join(tube(R, 0.0, 2e-3, 64, 10), disk(R * 1.03, 0.0, 64, 4));
  MeshWallOptions opt;
  opt.velocity_m_per_s = {0.0, 0.0, -0.77};
  TriangleMeshWall moving(tris, opt);
  TriangleMeshWall fixed(tris);
  const double dt = 4.843e-8;
  double t = 0;
  for (int k = 0; k < 1000; ++k) {
    moving.advance(t, dt);
    t += dt;
  }
  EXPECT_EQ(moving.offset().z, -0.77 * t);  // v t, not a sum of v dt
  const Vec3 x{2e-4, -3.7e-4, 0.8 * a + moving.offset().z};
  std::vector<WallHit> hm, hf;
  moving.contacts(x, a, 0.0, hm);
  fixed.contacts(x - moving.offset(), a, 0.0, hf);
  ASSERT_EQ(hm.size(), hf.size());
  ASSERT_FALSE(hm.empty());
  for (std::size_t i = 0; i < hm.size(); ++i) {
    EXPECT_EQ(hm[i].feature_id, hf[i].feature_id);
    EXPECT_NEAR(hm[i].overlap_m, hf[i].overlap_m, 1e-18);
    EXPECT_NEAR(norm(hm[i].point_m - (hf[i].point_m + moving.offset())), 0.0, 1e-18);
    EXPECT_EQ(hm[i].wall_velocity_m_per_s.z, -0.77);
    EXPECT_EQ(hf[i].wall_velocity_m_per_s.z, 0.0);
  }
  // a velocity change keeps the offset continuous
  const Vec3 before = moving.offset();
  moving.set_velocity({0.1, 0, 0});
  EXPECT_EQ(moving.offset().z, before.z);
  moving.advance(t, dt);
  EXPECT_NEAR(moving.offset().x, 0.1 * dt, 1e-20);
  EXPECT_EQ(moving.offset().z, before.z);
}

}  // namespace
}  // namespace fj::granular::mesh
