// Golden trajectories of the DEM engine: a small version of the tube-scene benchmark
// (bench/granular/bench_dem_scene.cpp: the glass of Kobayashi, Pradipto & Tagawa, "Granular
// focused jet", Table I, Hertz + Mindlin + epsd2 + sjkr, dt = 0.2 Rayleigh time, skin 0.1 d,
// triangle-mesh tube and bottom) run for a few hundred steps, its state hashed as the benchmark
// hashes it (FNV-1a over the bytes of positions, velocities, spins, forces and torques in slot
// order, then the dissipation buckets). The hashes are constants recorded from the engine: any
// change of a force, of the order of a sum or of the integration changes them. Checked at 1 and 2
// threads, with and without the energy bookkeeping, through the vectorised pair kernel, the scalar
// one and a model only the scalar kernel covers (epsd/jkr).
//
// The constants hold for x86-64 code without fused multiply-add contraction (the build's default
// target); on another target the test is skipped.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "granular/system.hpp"

using namespace fj::granular;

namespace {

/// The glass of the benchmark (bench/granular/anchor_material.hpp), density 2500 kg/m^3.
Material bench_glass() {
  Material g;
  g.name = "glass";
  g.density_kg_per_m3 = 2500;
  g.youngs_modulus_Pa = 630e6;
  g.poisson_ratio = 0.24;
  g.restitution = 0.2;
  g.friction = 0.5;
  g.rolling_friction = 0.05;
  g.cohesion_energy_density_J_per_m3 = 1e-3;
  return g;
}

struct SceneOptions {
  std::string model = "hertz/mindlin/epsd2/sjkr";
  bool energy_tracking = true;
  bool batched_pairs = true;
};

/// Grains of diameter 45 um (+-0.5 %) on a lattice of 2.005 radii in a meshed tube of radius 5 d on
/// a meshed bottom, under gravity, with random velocities of 0.3 m/s (the lattice overlaps by up to
/// 0.5 % of a radius) (so contacts form and end, grains hit the walls and the list is rebuilt
/// within the run): about 1500 grains, enough for the force loop to run on every thread
/// (System::kMinParallel).
std::unique_ptr<System> bench_scene(const SceneOptions& o) {
  const Material glass = bench_glass();
  const double d = 45e-6, r = 0.5 * d, R = 5 * d;
  SystemParams prm;
  prm.dt_s = 0.2 * rayleigh_time_s(glass, r);
  prm.gravity_m_per_s2 = {0, 0, -9.81};
  prm.skin_m = 0.1 * d;
  prm.model = o.model;
  prm.energy_tracking = o.energy_tracking;
  prm.batched_pairs = o.batched_pairs;
  auto s = std::make_unique<System>(prm);
  s->add_material(glass);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = 2.005 * r, reach = R - r;
  const int nxy = static_cast<int>(reach / a);
  std::uint64_t id = 0;
  for (int k = 0; k < 24; ++k)
    for (int i = -nxy; i <= nxy; ++i)
      for (int j = -nxy; j <= nxy; ++j) {
        const Vec3 x{i * a, j * a, r + k * a};
        if (std::hypot(x.x, x.y) > reach) continue;
        const double v = 0.3;
        s->add_particle(id++, x, v * Vec3{u(rng), u(rng), u(rng)},
                        (v / r) * Vec3{u(rng), u(rng), u(rng)}, r * (1 + 0.005 * u(rng)), 0);
      }
  mesh::MeshWallOptions ot, ob;
  ot.name = "tube";
  ob.name = "bottom";
  s->add_wall(
      std::make_unique<mesh::TriangleMeshWall>(mesh::tube(R, -0.1 * d, 40 * d, 48, 40), ot));
  s->add_wall(std::make_unique<mesh::TriangleMeshWall>(
      mesh::disk(R / std::cos(kPi / 48) * 1.02, 0, 48, 4), ob));
  return s;
}

struct Hashes {
  std::uint64_t traj = 0;   ///< x, v, w, f, t
  std::uint64_t state = 0;  ///< and the dissipation buckets
};

/// The hashes of bench_dem_scene (traj_hash, state_hash).
Hashes hash_state(const System& s) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix_in = [&](const void* ptr, std::size_t len) {
    const auto* c = static_cast<const unsigned char*>(ptr);
    for (std::size_t q = 0; q < len; ++q) h = (h ^ c[q]) * 1099511628211ull;
  };
  for (const auto* v : {&s.p.x_m, &s.p.v_m_per_s, &s.p.w_rad_s, &s.p.f_N, &s.p.t_Nm})
    mix_in(v->data(), v->size() * sizeof(Vec3));
  Hashes out;
  out.traj = h;
  mix_in(&s.dissipated(), sizeof(s.dissipated()));
  out.state = h;
  return out;
}

constexpr std::int64_t kSteps = 300;

struct Golden {
  const char* label;
  SceneOptions opt;
  std::uint64_t traj, state;
};

}  // namespace

TEST(GranularGolden, BenchSceneHashesAtOneAndTwoThreads) {
#if !defined(__x86_64__) || defined(__FMA__)
  GTEST_SKIP() << "golden hashes recorded for x86-64 without FMA contraction";
#endif
  const Golden cases[] = {
      {"epsd2/sjkr batched, energy on",
       {"hertz/mindlin/epsd2/sjkr", true, true},
       0xc36406c8b7ce124eull,
       0x9515155cef9a74d4ull},
      {"epsd2/sjkr batched, energy off",
       {"hertz/mindlin/epsd2/sjkr", false, true},
       0xc36406c8b7ce124eull,
       0xca0bb38b1de87f23ull},
      {"epsd2/sjkr scalar, energy on",
       {"hertz/mindlin/epsd2/sjkr", true, false},
       0xc36406c8b7ce124eull,
       0x9515155cef9a74d4ull},
      {"epsd/jkr (scalar kernel), energy on",
       {"hertz/mindlin/epsd/jkr", true, true},
       0x5ba2138c409fd6caull,
       0x1e90d15454ab09e0ull},
      {"epsd/jkr (scalar kernel), energy off",
       {"hertz/mindlin/epsd/jkr", false, true},
       0x5ba2138c409fd6caull,
       0xc9e6b5b5ff67b307ull},
  };
  const int nmax = omp_get_max_threads();
  for (const Golden& g : cases) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::string(g.label) + ", threads " + std::to_string(threads));
      omp_set_num_threads(threads);
      auto s = bench_scene(g.opt);
      s->init();
      ASSERT_GE(s->p.size(), System::kMinParallel);
      s->run(kSteps);
      EXPECT_EQ(s->threads(), threads);
      EXPECT_EQ(s->engine().team.n_blocks, threads);
      // the run exercised what the hashes are to guard
      EXPECT_GT(s->rebuilds(), 0);
      EXPECT_GT(s->n_contacts(), s->p.size() / 4);
      std::size_t wall_grains = 0;
      for (std::uint8_t w : s->engine().wall_on) wall_grains += w;
      EXPECT_GT(wall_grains, 10u);
      if (g.opt.batched_pairs && g.opt.model.find("/jkr") == std::string::npos) {
        EXPECT_GT(s->engine().batched_lanes, 0);
      } else {
        EXPECT_EQ(s->engine().batched_lanes, 0);
      }
      const Hashes h = hash_state(*s);
      std::printf(
          "%s, %d threads: N=%zu rebuilds=%ld contacts=%zu traj=0x%016llxull "
          "state=0x%016llxull\n",
          g.label, threads, s->p.size(), static_cast<long>(s->rebuilds()), s->n_contacts(),
          static_cast<unsigned long long>(h.traj), static_cast<unsigned long long>(h.state));
      EXPECT_EQ(h.traj, g.traj);
      EXPECT_EQ(h.state, g.state);
    }
  }
  omp_set_num_threads(nmax);
}
