// DEM engine verification: restitution independent of speed (pairs and walls), JKR sticking,
// hysteresis, zero-load equilibrium and pull-off, energy conservation, restart bitwise, thread
// determinism, contact history across rebuilds, leak detector, stiff/extreme cases.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "common/error.hpp"
#include "granular/probe.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"
#include "tests/granular/reference.hpp"
#include "tests/support/run_binary.hpp"

using namespace fj::dem;

namespace {

Material glass(double E = 630e6, double e = 0.2, double mu = 0.5, double mur = 0.05) {
  Material m;
  m.youngs_modulus_Pa = E;
  m.restitution = e;
  m.friction = mu;
  m.rolling_friction = mur;
  return m;
}
double trayleigh(const Material& m, double r) {
  return rayleigh_time_s(m, r);
}

struct Impact {
  ImpactResult r;
  Energies e;
  bool in_contact_at_end;
};

// one sphere on a plane (wall = true) or two spheres head on, run until well after the contact
Impact impact(const Material& m, double r, double v, bool wall, const std::string& model,
              double frac = 0.02, double t_end_factor = 3.0, Vec3 g = {0, 0, 0}) {
  SystemParams prm;
  prm.gravity_m_per_s2 = g;
  prm.model = model;
  prm.dt_s = frac * trayleigh(m, r);
  System s(prm);
  s.add_material(m);
  if (wall) {
    s.add_particle(0, {0, 0, r * 1.0001}, {0, 0, -v}, {}, r, 0);
    s.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
  } else {
    s.add_particle(0, {0, 0, r * 1.0001}, {0, 0, -v}, {}, r, 0);
    s.add_particle(1, {0, 0, -r * 1.0001}, {0, 0, v}, {}, r, 0);
  }
  s.init();
  const double mass = m.density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
  const ContactProps p =
      wall ? mix(mix(m, m), Body{r, mass, 0.4 * mass * r * r}, Body::wall())
           : mix(mix(m, m), Body{r, mass, 0.4 * mass * r * r}, Body{r, mass, 0.4 * mass * r * r});
  const double tH = hertz_contact_time_s(p, wall ? v : 2 * v);
  const auto n = static_cast<std::int64_t>(t_end_factor * tH / prm.dt_s) + 20;
  ImpactProbe probe;
  for (std::int64_t k = 0; k < n; ++k) {
    probe.before_step(s);
    s.step();
    probe.after_step(s);
  }
  return {probe.result(), s.energies(), s.n_contacts() > 0};
}

// grains on a jittered lattice in a box of 6 planes, random velocities
std::unique_ptr<System> box(int nside, const Material& m, double r, const std::string& model,
                            Vec3 g, std::uint32_t seed, double vel = 0.05) {
  SystemParams prm;
  prm.gravity_m_per_s2 = g;
  prm.model = model;
  prm.dt_s = 0.05 * trayleigh(m, r);
  auto s = std::make_unique<System>(prm);
  s->add_material(m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = 2.05 * r, L = nside * a;
  std::uint64_t id = 0;
  for (int i = 0; i < nside; ++i)
    for (int j = 0; j < nside; ++j)
      for (int k = 0; k < nside; ++k) {
        const Vec3 x{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a};
        s->add_particle(id++, x, vel * Vec3{u(rng), u(rng), u(rng)},
                        (vel / r) * Vec3{u(rng), u(rng), u(rng)}, r * (1 + 0.01 * u(rng)), 0);
      }
  const Vec3 lo{0, 0, 0}, hi{L, L, L};
  s->add_wall(std::make_unique<PlaneWall>(lo, Vec3{1, 0, 0}));
  s->add_wall(std::make_unique<PlaneWall>(lo, Vec3{0, 1, 0}));
  s->add_wall(std::make_unique<PlaneWall>(lo, Vec3{0, 0, 1}));
  s->add_wall(std::make_unique<PlaneWall>(hi, Vec3{-1, 0, 0}));
  s->add_wall(std::make_unique<PlaneWall>(hi, Vec3{0, -1, 0}));
  s->add_wall(std::make_unique<PlaneWall>(hi, Vec3{0, 0, -1}));
  return s;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}
std::vector<Vec3> by_id(const System& s, const std::vector<Vec3>& v) {
  std::vector<Vec3> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[s.p.id[i]] = v[i];
  return out;
}

}  // namespace

TEST(GranularRestitution, IndependentOfImpactSpeedForPairsAndWalls) {
  for (double e : {0.2, 0.5, 0.9}) {
    for (bool wall : {true, false}) {
      double lo = 1e9, hi = -1e9;
      for (double v : {0.05, 0.5, 5.0}) {
        const Impact I = impact(glass(630e6, e, 0, 0), 22.5e-6, v, wall, "hertz/mindlin/none/none");
        ASSERT_TRUE(I.r.complete);
        lo = std::min(lo, I.r.restitution_normal);
        hi = std::max(hi, I.r.restitution_normal);
      }
      const Material m = glass(630e6, e, 0, 0);
      const double r = 22.5e-6, mass = 2500 * 4.0 / 3.0 * kPi * r * r * r;
      const double Y = mix(m, m).Y_Pa;
      const auto ref = test::damped_hertz_impact(Y, wall ? r : r / 2, wall ? mass : mass / 2, e, 1);
      std::printf("e %.2f %s: restitution %.5f..%.5f (damped-Hertz ODE %.5f)\n", e,
                  wall ? "wall" : "pair", lo, hi, ref.restitution);
      EXPECT_LT(hi - lo, 2e-3);
      EXPECT_NEAR(0.5 * (hi + lo), ref.restitution, 2e-3);
    }
  }
}

TEST(GranularEnergy, ConservedWithoutDampingAndFriction) {
  auto s = box(4, glass(630e6, 1.0, 0.0, 0.0), 22.5e-6, "hertz/mindlin/none/none", {0, 0, -9.81}, 7,
               0.5);
  s->init();
  const double e0 = s->energies().mechanical();
  s->run(4000);
  const Energies e = s->energies();
  std::printf(
      "energy: E0 %.6e J, E %.6e J, rel err %.2e, contacts %zu; dissipated n %.3e t %.3e "
      "s %.3e r %.3e c %.3e\n",
      e0, e.mechanical(), (e.mechanical() - e0) / e0, s->n_contacts(), e.dissipated.normal_damping,
      e.dissipated.tangential_damping, e.dissipated.sliding, e.dissipated.rolling,
      e.dissipated.cohesion);
  EXPECT_NEAR(e.mechanical(), e0, 1e-4 * std::abs(e0));
  // with mu = 0 the Coulomb truncation releases only the spring energy of one step's slip
  EXPECT_LT(e.dissipated.total(), 1e-4 * std::abs(e0));
}

TEST(GranularEnergy, NormalDampingBookkeepingClosesTheBalance) {
  auto s = box(4, glass(630e6, 0.2, 0.0, 0.0), 22.5e-6, "hertz/mindlin/none/none", {0, 0, -9.81}, 3,
               0.5);
  s->init();
  const double e0 = s->energies().mechanical();
  s->run(4000);
  const Energies e = s->energies();
  const double lost = e0 - e.mechanical();
  std::printf("normal damping only: dissipated %.4e J, lost %.4e J\n", e.dissipated.total(), lost);
  EXPECT_GT(lost, 0.1 * e0);
  // the damping power is evaluated at the half-step velocity: first order in dt, bounded by
  // dt / t_contact (~1/40 at dt = 0.05 T_R for these impacts); measured 1.3 %
  EXPECT_NEAR(e.dissipated.normal_damping, lost, 0.025 * lost);
}

// Every dissipation bucket together, with friction: the loss of mechanical energy of 125 grains
// (e = 0.5) against the sum of the buckets, incl. the stiffness-change work of k_t(a) and k_r(a).
// The gap is the integrator's error: it must shrink with dt (first order: the damping power is
// evaluated at the half-step velocity), for ordinary (mu = 0.5) and sticking (mu = 100) friction,
// with and without rolling friction. Without the stiffness-change bucket the gap stayed at 4 %
// (mu = 0.5) and 10-12 % (mu = 100) whatever dt (session 2).
TEST(GranularEnergy, AllBucketsSumToTheLossWithAGapThatShrinksWithDt) {
  struct Case {
    double mu, mur;
    const char* model;
  };
  for (const Case c :
       {Case{0.5, 0.0, "hertz/mindlin/none/none"}, Case{100.0, 0.0, "hertz/mindlin/none/none"},
        Case{0.5, 0.05, "hertz/mindlin/epsd2/none"},
        Case{100.0, 0.05, "hertz/mindlin/epsd2/none"}}) {
    std::vector<double> gaps;
    for (double frac : {0.05, 0.025, 0.0125}) {
      const Material m = glass(630e6, 0.5, c.mu, c.mur);
      auto s = box(5, m, 22.5e-6, c.model, {0, 0, -9.81}, 3, 0.5);
      s->prm.dt_s = frac * trayleigh(m, 22.5e-6);
      s->init();
      const double e0 = s->energies().mechanical();
      s->run(static_cast<std::int64_t>(std::llround(4000 * 0.05 / frac)));
      const Energies e = s->energies();
      const double lost = e0 - e.mechanical();
      const Dissipation& d = e.dissipated;
      const double gap = (d.total() - lost) / lost;
      const double gap_old = (d.total() - d.stiffness_change - lost) / lost;
      std::printf(
          "mu %g mu_r %g dt %.4f T_R: lost %.4e J, buckets %.4e J (n %.3e t %.3e s %.3e r %.3e "
          "k %.3e), gap %.3e (without stiffness change %.3e)\n",
          c.mu, c.mur, frac, lost, d.total(), d.normal_damping, d.tangential_damping, d.sliding,
          d.rolling, d.stiffness_change, gap, gap_old);
      EXPECT_GT(lost, 0.1 * e0);
      // first order in dt: |gap| <= 0.5 dt / T_R (measured 0.21 dt/T_R at mu = 0.5, 0.33 dt/T_R
      // at mu = 100, equal within 2 % at dt/2 and dt/4 down to 0.00625 T_R)
      EXPECT_LT(std::abs(gap), 0.5 * frac) << "mu " << c.mu << " mu_r " << c.mur << " dt " << frac;
      // the bucket is not negligible: without it the gap stays at 4-12 %
      EXPECT_GT(std::abs(gap_old), 3.0 * std::abs(gap));
      gaps.push_back(gap);
    }
    // and it shrinks: halving dt halves the gap (a lasting part would not)
    EXPECT_LT(std::abs(gaps[1]), 0.6 * std::abs(gaps[0]));
    EXPECT_LT(std::abs(gaps[2]), 0.6 * std::abs(gaps[1]));
  }
}

TEST(GranularRestart, TwoNStepsEqualNPlusRestartPlusNBitwise) {
  const Material m = glass(630e6, 0.2, 0.5, 0.05);
  auto a = box(4, m, 22.5e-6, "hertz/mindlin/epsd2/jkr", {0, 0, -9.81}, 11, 0.3);
  a->materials[0].work_of_adhesion_J_per_m2 = 1e-3;
  a->init();
  a->run(600);
  const auto file = fj::test::scratch_dir("restart") / "ck.bin";
  a->save(file);
  a->run(600);
  auto b = box(4, m, 22.5e-6, "hertz/mindlin/epsd2/jkr", {0, 0, -9.81}, 11, 0.3);
  b->materials[0].work_of_adhesion_J_per_m2 = 1e-3;
  b->p = Particles{};
  b->wall_hist.clear();
  b->load(file);
  b->init();
  b->run(600);
  EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));
  EXPECT_TRUE(same_bits(a->p.v_m_per_s, b->p.v_m_per_s));
  EXPECT_TRUE(same_bits(a->p.w_rad_s, b->p.w_rad_s));
  EXPECT_EQ(a->steps, b->steps);
  EXPECT_GT(a->n_contacts(), 0u);
  EXPECT_EQ(a->energies().dissipated.total(), b->energies().dissipated.total());
}

// Restart format 1 (session 1/2: no contact radius in the history, five dissipation buckets) still
// loads: a file written by that code at step 600 (data/restart_format1_box3.bin, see
// data/make_restart_format1.cpp), continued 600 steps, matches this code's own 1200-step run: the
// state to roundoff, the five old buckets, and the stiffness-change work of steps 600-1200 (it
// needs the contact radii of step 600, recomputed from the stored overlaps).
TEST(GranularRestart, FormatOneFilesStillLoadAndContinue) {
  omp_set_num_threads(1);
  const Material m = glass(630e6, 0.2, 0.5, 0.05);
  auto make = [&] {
    auto s = box(3, m, 22.5e-6, "hertz/mindlin/epsd2/jkr", {0, 0, -9.81}, 11, 0.3);
    s->materials[0].work_of_adhesion_J_per_m2 = 1e-3;
    return s;
  };
  auto a = make();
  a->init();
  a->run(600);
  EXPECT_EQ(a->p.x_m[0].x, 2.2399274942927078e-05);  // the old code's value at step 600
  const Dissipation d600 = a->dissipated;
  const std::size_t contacts600 = a->n_contacts();
  a->run(600);
  auto b = make();
  b->p = Particles{};
  b->wall_hist.clear();
  b->load(std::filesystem::path(FOCUSJET_SOURCE_DIR) /
          "tests/granular/data/restart_format1_box3.bin");
  EXPECT_EQ(b->n_contacts(), 13u);
  EXPECT_EQ(contacts600, 13u);
  EXPECT_EQ(b->dissipated.stiffness_change, 0.0);  // format 1 did not count it
  // (its sliding and rolling buckets used the Coulomb-work form of session 2: compare increments)
  const Dissipation b600 = b->dissipated;
  EXPECT_NEAR(b600.normal_damping, d600.normal_damping, 1e-12 * d600.normal_damping);
  b->init();
  b->run(600);
  ASSERT_EQ(b->steps, 1200);
  const auto xa = by_id(*a, a->p.x_m), xb = by_id(*b, b->p.x_m);
  double dx = 0;
  for (std::size_t i = 0; i < xa.size(); ++i) dx = std::max(dx, norm(xa[i] - xb[i]));
  std::printf(
      "format-1 restart: max position difference %.3e m; stiffness change %.6e J "
      "(continuous run %.6e J)\n",
      dx, b->dissipated.stiffness_change, (a->dissipated - d600).stiffness_change);
  EXPECT_LT(dx, 1e-15);
  const Dissipation da = a->dissipated - d600;
  const Dissipation db = b->dissipated - b600;
  for (auto [x, y] :
       {std::pair{da.normal_damping, db.normal_damping},
        std::pair{da.tangential_damping, db.tangential_damping}, std::pair{da.sliding, db.sliding},
        std::pair{da.rolling, db.rolling}, std::pair{da.cohesion, db.cohesion}})
    EXPECT_NEAR(y, x, 1e-9 * std::abs(x));
  const double k_ref = da.stiffness_change;
  EXPECT_NE(k_ref, 0.0);
  EXPECT_NEAR(db.stiffness_change, k_ref, 1e-9 * std::abs(k_ref));
  // written again it is format 2 and continues bitwise
  const auto file = fj::test::scratch_dir("restart_v1") / "ck2.bin";
  auto c = make();
  c->p = Particles{};
  c->wall_hist.clear();
  c->load(std::filesystem::path(FOCUSJET_SOURCE_DIR) /
          "tests/granular/data/restart_format1_box3.bin");
  c->init();
  c->save(file);
  auto d = make();
  d->p = Particles{};
  d->wall_hist.clear();
  d->load(file);
  d->init();
  c->run(600);
  d->run(600);
  EXPECT_TRUE(same_bits(c->p.x_m, d->p.x_m));
  EXPECT_EQ(c->dissipated.stiffness_change, d->dissipated.stiffness_change);
  std::ifstream f(file, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  EXPECT_EQ(std::string(magic, 8), "FJDEM002");
}

// With threads the pair loop's row blocks are cut by the work (active contacts) of the state: a
// restart must reproduce them, so N steps + restart + N steps equals 2N steps bitwise at 2 threads
// too (1331 grains, above System::kMinParallel).
TEST(GranularRestart, BitwiseAtTwoThreads) {
  const int nmax = omp_get_max_threads();
  omp_set_num_threads(2);
  auto make = [] {
    return box(11, glass(), 22.5e-6, "hertz/mindlin/epsd2/none", {0, 0, -9.81}, 5, 0.5);
  };
  auto a = make();
  a->init();
  ASSERT_GE(a->p.size(), System::kMinParallel);
  a->run(150);
  const auto file = fj::test::scratch_dir("restart_2t") / "ck.bin";
  a->save(file);
  a->run(150);
  auto b = make();
  b->p = Particles{};
  b->wall_hist.clear();
  b->load(file);
  b->init();
  b->run(150);
  omp_set_num_threads(nmax);
  EXPECT_EQ(a->threads, 2);
  EXPECT_GT(a->n_contacts(), 100u);
  EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));
  EXPECT_TRUE(same_bits(a->p.v_m_per_s, b->p.v_m_per_s));
  EXPECT_TRUE(same_bits(a->p.w_rad_s, b->p.w_rad_s));
  EXPECT_EQ(a->energies().dissipated.total(), b->energies().dissipated.total());
}

TEST(GranularThreads, BitwiseAtFixedThreadsRoundoffAcrossThreadCounts) {
  const int nmax = omp_get_max_threads();
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto s = box(11, glass(), 22.5e-6, "hertz/mindlin/epsd2/none", {0, 0, -9.81}, 5, 0.5);
    s->init();
    EXPECT_GE(s->p.size(), System::kMinParallel);
    s->run(150);
    return by_id(*s, s->p.x_m);
  };
  const auto a = run(2), b = run(2), c = run(1);
  omp_set_num_threads(nmax);
  EXPECT_TRUE(same_bits(a, b));
  double dmax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) dmax = std::max(dmax, norm(a[i] - c[i]));
  EXPECT_LT(dmax, 1e-12 * 22.5e-6 * 11);
  std::printf("1 vs 2 threads: max position difference %.3e m\n", dmax);
}

TEST(GranularHistory, SurvivesNeighbourRebuildsAndResorting) {
  // a grain sliding on a resting grain under gravity; a tiny skin forces many rebuilds and
  // re-sorts, a huge one none: the trajectories agree only if the history is carried by id
  auto run = [](double skin, std::int64_t* rebuilds) {
    SystemParams prm;
    prm.model = "hertz/mindlin/epsd2/none";
    prm.skin_m = skin;
    const Material m = glass();
    const double r = 22.5e-6;
    prm.dt_s = 0.05 * trayleigh(m, r);
    System s(prm);
    s.add_material(m);
    s.add_particle(1, {0.3 * r, 0, r + std::sqrt(1.999 * 1.999 - 0.09) * r}, {0.02, 0, 0}, {}, r,
                   0);
    s.add_particle(0, {0, 0, r}, {}, {}, r, 0);
    s.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
    s.init();
    double shear_max = 0;
    for (int k = 0; k < 800; ++k) {
      s.step();
      const ContactState* st = s.pair_state(0, 1);
      if (st && (st->flags & ContactState::kActive))
        shear_max = std::max(shear_max, norm(st->shear_m));
    }
    *rebuilds = s.rebuilds;
    EXPECT_GT(shear_max, 0.0) << "the pair must slide in contact";
    return by_id(s, s.p.x_m);
  };
  std::int64_t rb_small = 0, rb_large = 0;
  const auto a = run(1e-10, &rb_small), b = run(1e-4, &rb_large);
  EXPECT_GT(rb_small, 5);
  EXPECT_EQ(rb_large, 0);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT(norm(a[i] - b[i]), 1e-15) << i;
}

TEST(GranularLeaks, GrainsLeavingTheDomainAreCountedAndReported) {
  SystemParams prm;
  prm.model = "hertz/mindlin/none/none";
  prm.domain_check = true;
  prm.domain_min_m = {-1e-3, -1e-3, -1e-3};
  prm.domain_max_m = {1e-3, 1e-3, 1e-3};
  const Material m = glass();
  prm.dt_s = 0.1 * trayleigh(m, 22.5e-6);
  System s(prm);
  s.add_material(m);
  s.add_particle(0, {0, 0, 0}, {0, 0, 0}, {}, 22.5e-6, 0);
  s.add_particle(5, {0.9e-3, 0, 0}, {1.0, 0, 0}, {}, 22.5e-6, 0);
  s.init();
  s.run(static_cast<std::int64_t>(2e-4 / prm.dt_s));
  EXPECT_EQ(s.lost_count, 1);
  ASSERT_EQ(s.lost_ids.size(), 1u);
  EXPECT_EQ(s.lost_ids[0], 5u);
  EXPECT_EQ(s.p.size(), 2u);  // never dropped
}

// ------------------------------------------------------------------ JKR
namespace {
Material jkr_glass(double W, double e) {
  Material m = glass(630e6, e, 0.0, 0.0);
  m.work_of_adhesion_J_per_m2 = W;
  return m;
}
// U(d_c) = integral of F over the branch from d = 0 to d_c (energy lost when the neck breaks),
// by quadrature in the contact radius: dU = F(a) d'(a) da
double jkr_break_energy(const ContactProps& p) {
  const double a0 = jkr_contact_radius(0.0, p), ac = jkr_critical_radius(p);
  const int n = 200000;
  double u = 0;
  for (int k = 0; k < n; ++k) {
    const double a1 = a0 + (ac - a0) * k / n, a2 = a0 + (ac - a0) * (k + 1) / n;
    const double am = 0.5 * (a1 + a2);
    u += jkr_force(am, p) * (jkr_overlap(a2, p) - jkr_overlap(a1, p));
  }
  return u;
}
}  // namespace

TEST(GranularJkr, StickingBelowCriticalVelocityHysteresisAboveIt) {
  const double r = 5e-6, W = 1e-3;
  const Material m = jkr_glass(W, 1.0);
  const double mass = m.density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
  const ContactProps p = mix(mix(m, m), Body{r, mass, 0.4 * mass * r * r}, Body::wall());
  const double Uc = jkr_break_energy(p);
  ASSERT_GT(Uc, 0);
  const double vc = std::sqrt(2 * Uc / mass);
  std::printf(
      "JKR wall: R %.3g m, W %.3g J/m^2: pull-off %.4g N, d_c %.4g m, U_c %.4g J, "
      "critical sticking velocity %.4g m/s\n",
      r, W, jkr_pulloff_force(p), jkr_pulloff_overlap(p), Uc, vc);
  // below v_c: sticks (no damping at all: the energy cannot leave)
  const Impact slow = impact(m, r, 0.8 * vc, true, "hertz/mindlin/none/jkr", 0.02, 30.0);
  EXPECT_TRUE(slow.in_contact_at_end);
  EXPECT_FALSE(slow.r.complete);
  // above: bounces, losing exactly U_c (the hysteresis), to the trapezoid and dt accuracy
  const double v = 2.0 * vc;
  const Impact fast = impact(m, r, v, true, "hertz/mindlin/none/jkr", 0.02, 10.0);
  ASSERT_TRUE(fast.r.complete);
  const double e_expect = std::sqrt(1.0 - Uc / (0.5 * mass * v * v));
  EXPECT_NEAR(fast.r.restitution_normal, e_expect, 5e-3);
  EXPECT_NEAR(fast.e.dissipated.cohesion, Uc, 0.02 * Uc);
  std::printf("JKR at 2 v_c: e %.5f (expected %.5f), hysteresis %.4g J (U_c %.4g J)\n",
              fast.r.restitution_normal, e_expect, fast.e.dissipated.cohesion, Uc);
}

TEST(GranularJkr, ZeroLoadEquilibriumOverlapAndPullOffUnderBodyForce) {
  const double r = 5e-6, W = 1e-3;
  const Material m = jkr_glass(W, 0.2);
  const double mass = m.density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
  const ContactProps p = mix(mix(m, m), Body{r, mass, 0.4 * mass * r * r}, Body::wall());
  const double a0 = std::cbrt(9 * kPi * W * r * r / (2 * p.Y_Pa)), d0 = a0 * a0 / (3 * r);
  // released touching the wall at rest: settles at d0 (damped)
  auto settle = [&](double g_over_pulloff, bool* attached) {
    SystemParams prm;
    prm.model = "hertz/mindlin/none/jkr";
    prm.dt_s = 0.05 * trayleigh(m, r);
    // gravity pulls the grain away from a ceiling (plane normal -z)
    prm.gravity_m_per_s2 = {0, 0, -g_over_pulloff * jkr_pulloff_force(p) / mass};
    System s(prm);
    s.add_material(m);
    s.add_particle(0, {0, 0, -r + 1e-3 * d0}, {}, {}, r, 0);
    s.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, -1}));
    s.init();
    s.run(static_cast<std::int64_t>(400 * hertz_contact_time_s(p, 0.01) / prm.dt_s));
    *attached = s.n_contacts() > 0;
    const ContactState* st = s.wall_state(0);
    return st ? st->delta_m : -1.0;
  };
  bool att = false;
  const double d_eq = settle(0.0, &att);
  EXPECT_TRUE(att);
  EXPECT_NEAR(d_eq, d0, 1e-3 * d0);
  std::printf("JKR zero-load overlap %.6g m (analytic a0^2/(3R) %.6g m)\n", d_eq, d0);
  settle(0.95, &att);
  EXPECT_TRUE(att) << "a load below the pull-off force 1.5 pi W R must not detach";
  settle(1.05, &att);
  EXPECT_FALSE(att) << "a load above the pull-off force 1.5 pi W R must detach";
}

// ------------------------------------------------------------------ stiff and extreme cases
namespace {
struct CaseRun {
  int code;
  std::string err;
  nlohmann::json j;
};
CaseRun run_text(const std::string& text, const std::string& sets = "") {
  const auto dir = fj::test::scratch_dir("extreme");
  std::ofstream(dir / "case.toml") << text;
  const auto r = fj::test::run_focusjet("-q --threads 1 run " + (dir / "case.toml").string() +
                                        " -o " + (dir / "out").string() + " " + sets);
  CaseRun c{r.code, r.err, {}};
  std::ifstream in(dir / "out" / "summary.json");
  if (in) c.j = nlohmann::json::parse(in);
  return c;
}
std::string num(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
std::string sphere_on_wall(double E, double v, double r, double z_over_r,
                           const std::string& extra) {
  return "[run]\nkind = \"granular.particles\"\n[granular]\nyoungs_modulus_Pa = " + num(E) +
         "\nend_time_s = 2e-6\ngravity_m_per_s2 = [0.0, 0.0, -9.81]\n" + extra +
         "\n[[granular.particles]]\nposition_m = [0.0, 0.0, " + num(z_over_r * r) +
         "]\nvelocity_m_per_s = [0.0, 0.0, " + num(-v) + "]\nradius_m = " + num(r) +
         "\n[[granular.walls]]\ntype = \"plane\"\n";
}
void expect_no_nan(const nlohmann::json& j) {
  EXPECT_FALSE(j.contains("non_finite_keys")) << j.dump();
  for (const auto& [k, v] : j.items())
    if (v.is_number()) {
      EXPECT_TRUE(std::isfinite(v.get<double>())) << k;
    }
}
}  // namespace

TEST(GranularExtreme, RealGlassModulusAtFiveMetresPerSecond) {
  // 63 GPa, 45 um grain, 5 m/s: dt 0.02 T_R resolves the Hertz time in ~200 steps (at the
  // default 0.1 T_R the restitution is 0.194 instead of 0.199: reported by the dt sweep)
  const auto c = run_text(sphere_on_wall(63e9, 5.0, 22.5e-6, 1.001, ""),
                          "--set granular.dt_rayleigh_fraction=0.02");
  ASSERT_EQ(c.code, 0) << c.err;
  expect_no_nan(c.j);
  const double mass = 2500 * 4.0 / 3.0 * kPi * std::pow(22.5e-6, 3);
  Material m = glass(63e9);
  const double Y = mix(m, m).Y_Pa;
  const auto ref = test::damped_hertz_impact(Y, 22.5e-6, mass, 0.2, 5.0);
  EXPECT_NEAR(c.j["restitution_normal"].get<double>(), ref.restitution, 5e-3);
  EXPECT_NEAR(c.j["max_normal_force_N"].get<double>(), ref.max_force_N, 0.02 * ref.max_force_N);
}

TEST(GranularExtreme, DtAtTheStabilityLimitRunsAboveItIsRefused) {
  const std::string base = sphere_on_wall(63e9, 1.0, 22.5e-6, 1.001, "");
  const auto at = run_text(base,
                           "--set granular.dt_rayleigh_fraction=0.3 "
                           "--set granular.min_steps_per_contact=10");
  ASSERT_EQ(at.code, 0) << at.err;
  expect_no_nan(at.j);
  EXPECT_GT(at.j["restitution_normal"].get<double>(), 0.1);
  EXPECT_LT(at.j["restitution_normal"].get<double>(), 0.3);
  const auto above = run_text(base, "--set granular.dt_rayleigh_fraction=0.31");
  EXPECT_EQ(above.code, 3);
  EXPECT_NE(above.err.find("dt_max_rayleigh_fraction"), std::string::npos) << above.err;
  // Hertz-time check at the highest expected speed
  const auto fast = run_text(sphere_on_wall(63e9, 5.0, 22.5e-6, 1.001, ""),
                             "--set granular.dt_rayleigh_fraction=0.3");
  EXPECT_EQ(fast.code, 3);
  EXPECT_NE(fast.err.find("min_steps_per_contact"), std::string::npos) << fast.err;
}

TEST(GranularExtreme, InitialOverlapsRefusedAboveTheLimitStableBelow) {
  const auto deep = run_text(sphere_on_wall(630e6, 0.0, 22.5e-6, 0.9, ""));
  EXPECT_EQ(deep.code, 3);
  EXPECT_NE(deep.err.find("max_initial_overlap_fraction"), std::string::npos) << deep.err;
  const auto small = run_text(sphere_on_wall(630e6, 0.0, 22.5e-6, 0.99, ""));
  ASSERT_EQ(small.code, 0) << small.err;
  expect_no_nan(small.j);
  // the released overlap cannot create energy: kinetic energy at the end <= stored energy
  const double mass = 2500 * 4.0 / 3.0 * kPi * std::pow(22.5e-6, 3);
  Material m = glass();
  const ContactProps p = mix(mix(m, m), Body{22.5e-6, mass, 1}, Body::wall());
  EXPECT_LE(small.j["kinetic_energy_J"].get<double>(),
            hertz_energy_of_overlap(0.01 * 22.5e-6, p) + mass * 9.81 * 0.01 * 22.5e-6);
  // two grains overlapping each other by 10 % R*
  const std::string pair =
      "[run]\nkind = \"granular.particles\"\n[granular]\nend_time_s = 1e-6\n"
      "[[granular.particles]]\nposition_m = [0.0, 0.0, 0.0]\nradius_m = 1e-5\n"
      "[[granular.particles]]\nposition_m = [1.9e-5, 0.0, 0.0]\nradius_m = 1e-5\n";
  const auto pr = run_text(pair);
  EXPECT_EQ(pr.code, 3);
  EXPECT_NE(pr.err.find("overlap"), std::string::npos) << pr.err;
}

TEST(GranularExtreme, TenMicronGrainsStickWhereCohesionDominatesWeight) {
  // 10 um glass grain, JKR W = 1e-3 J/m^2: pull-off ~ 2e-8 N against a weight ~ 1.3e-11 N
  const std::string text =
      sphere_on_wall(630e6, 0.01, 5e-6, 1.001,
                     "cohesion_model = \"jkr\"\nwork_of_adhesion_J_per_m2 = 1e-3\n"
                     "end_time_s = 2e-5\n")
          .replace(0, 0, "");
  std::string t = text;
  t.replace(t.find("end_time_s = 2e-6\n"), 18, "");
  const auto c = run_text(t);
  ASSERT_EQ(c.code, 0) << c.err;
  expect_no_nan(c.j);
  EXPECT_GT(c.j["contacts_at_end"].get<int>(), 0);  // stuck
  EXPECT_FALSE(c.j.contains("restitution_normal"));
}

// The vectorised pair kernel (pair_batch.hpp) against the scalar kernel of contact.hpp: every
// model it covers, two materials, polydisperse grains, fresh, sliding, rolling-limited, cohesive
// and ending contacts, 1 and 2 threads, one and two materials: positions, velocities, spins,
// forces, torques, the pair history and every dissipation bucket bitwise equal.
TEST(GranularBatched, BitwiseTheScalarKernel) {
  const int nmax = omp_get_max_threads();
  for (const char* model : {"hertz/mindlin/none/none", "hertz/mindlin/none/sjkr",
                            "hertz/mindlin/epsd2/none", "hertz/mindlin/epsd2/sjkr"}) {
    for (int threads : {1, 2}) {
      auto run = [&](bool batched) {
        omp_set_num_threads(threads);
        Material m = glass(630e6, 0.3, 0.4, 0.08);
        m.cohesion_energy_density_J_per_m3 = 3e5;
        auto s = box(threads == 1 ? 5 : 11, m, 22.5e-6, model, {0, 0, -9.81}, 17, 0.8);
        Material m2 = glass(2e9, 0.6, 0.2, 0.02);
        m2.cohesion_energy_density_J_per_m3 = 1e5;
        s->add_material(m2);
        // two materials on 1 thread (per-lane material pairs), one on 2 (set once per batch)
        if (threads == 1)
          for (std::size_t i = 1; i < s->p.size(); i += 2) s->p.mat[i] = 1;
        s->prm.batched_pairs = batched;
        s->init();
        s->run(400);
        return s;
      };
      const auto a = run(true), b = run(false);
      SCOPED_TRACE(std::string(model) + " threads " + std::to_string(threads));
      EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));
      EXPECT_TRUE(same_bits(a->p.v_m_per_s, b->p.v_m_per_s));
      EXPECT_TRUE(same_bits(a->p.w_rad_s, b->p.w_rad_s));
      EXPECT_TRUE(same_bits(a->p.f_N, b->p.f_N));
      EXPECT_TRUE(same_bits(a->p.t_Nm, b->p.t_Nm));
      ASSERT_EQ(a->nb_hist.size(), b->nb_hist.size());
      std::size_t differ = 0;  // field by field (the padding after flags is not state)
      for (std::size_t k = 0; k < a->nb_hist.size(); ++k) {
        const ContactState &x = a->nb_hist[k], &y = b->nb_hist[k];
        const double fx[] = {
            x.shear_m.x,        x.shear_m.y,        x.shear_m.z, x.roll_torque_Nm.x,
            x.roll_torque_Nm.y, x.roll_torque_Nm.z, x.u_coh_J,   x.f_coh_prev_N,
            x.delta_m,          x.e_el_J,           x.fn_N,      x.a_m};
        const double fy[] = {
            y.shear_m.x,        y.shear_m.y,        y.shear_m.z, y.roll_torque_Nm.x,
            y.roll_torque_Nm.y, y.roll_torque_Nm.z, y.u_coh_J,   y.f_coh_prev_N,
            y.delta_m,          y.e_el_J,           y.fn_N,      y.a_m};
        if (std::memcmp(fx, fy, sizeof(fx)) != 0 || x.flags != y.flags) ++differ;
      }
      EXPECT_EQ(differ, 0u);
      EXPECT_EQ(std::memcmp(&a->dissipated, &b->dissipated, sizeof(Dissipation)), 0);
      // the run exercised what the kernel covers: sliding, damping, stiffness change, rolling
      // limit (epsd2), ended contacts (rebuilds with history), cohesion (sjkr, in e_el)
      EXPECT_GT(a->dissipated.sliding, 0.0);
      EXPECT_GT(a->dissipated.normal_damping, 0.0);
      EXPECT_GT(a->dissipated.tangential_damping, 0.0);
      EXPECT_NE(a->dissipated.stiffness_change, 0.0);
      if (std::string(model).find("epsd2") != std::string::npos) {
        EXPECT_GT(a->dissipated.rolling, 0.0);
      }
      EXPECT_GT(a->rebuilds, 0);
      EXPECT_GT(a->batched_lanes, 0);  // (the vectorised kernel did run)
      EXPECT_EQ(b->batched_lanes, 0);
    }
  }
  omp_set_num_threads(nmax);
}

// The candidate list (System::build_candidates) only drops list entries the distance filter
// rejects: a fast, colliding, rebuilding box gives the same bits with and without it, for the
// vectorised kernel and for the scalar one with a JKR neck range, on 1 and 2 threads; and the
// list did leave entries out, and was retaken between list builds as the grains moved.
TEST(GranularCandidates, BitwiseTheFullListFilter) {
  const int nmax = omp_get_max_threads();
  for (const char* model : {"hertz/mindlin/epsd2/sjkr", "hertz/mindlin/epsd/jkr"}) {
    for (int threads : {1, 2}) {
      double least_fraction = 1;  // fewest candidates / list entries seen (candidates on)
      auto run = [&](bool cand) {
        omp_set_num_threads(threads);
        Material m = glass(630e6, 0.3, 0.4, 0.08);
        m.cohesion_energy_density_J_per_m3 = 3e5;
        m.work_of_adhesion_J_per_m2 = 1e-3;
        auto s = box(threads == 1 ? 6 : 11, m, 22.5e-6, model, {0, 0, -9.81}, 5, 0.8);
        s->prm.candidate_list = cand;
        s->init();
        for (int k = 0; k < 1500; ++k) {
          s->step();
          if (cand && s->cand_tau_m >= 0 && !s->nb_j.empty())
            least_fraction = std::min(least_fraction, static_cast<double>(s->cand_k.size()) /
                                                          static_cast<double>(s->nb_j.size()));
        }
        return s;
      };
      const auto a = run(true), b = run(false);
      SCOPED_TRACE(std::string(model) + " threads " + std::to_string(threads));
      EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));
      EXPECT_TRUE(same_bits(a->p.v_m_per_s, b->p.v_m_per_s));
      EXPECT_TRUE(same_bits(a->p.w_rad_s, b->p.w_rad_s));
      EXPECT_TRUE(same_bits(a->p.f_N, b->p.f_N));
      EXPECT_TRUE(same_bits(a->p.t_Nm, b->p.t_Nm));
      EXPECT_EQ(std::memcmp(&a->dissipated, &b->dissipated, sizeof(Dissipation)), 0);
      EXPECT_GT(a->rebuilds, 2);
      EXPECT_GT(a->cand_builds, a->rebuilds);  // retaken between list builds
      EXPECT_EQ(b->cand_builds, 0);
      EXPECT_LT(least_fraction, 0.8);  // entries were skipped
      EXPECT_GT(a->n_contacts(), 0u);
    }
  }
  omp_set_num_threads(nmax);
}
