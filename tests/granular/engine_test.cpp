// DEM engine verification: restitution independent of speed (pairs and walls), JKR sticking,
// hysteresis, zero-load equilibrium and pull-off, energy conservation, restart bitwise, thread
// determinism, contact history across rebuilds, leak detector, stiff/extreme cases.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "common/error.hpp"
#include "granular/probe.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"
#include "tests/granular/reference.hpp"
#include "tests/support/run_binary.hpp"

using namespace fj::granular;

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
/// Positions, velocities, spins, forces and torques of two systems bitwise equal (slot order).
void expect_same_motion(const System& a, const System& b) {
  EXPECT_TRUE(same_bits(a.p.x_m, b.p.x_m));
  EXPECT_TRUE(same_bits(a.p.v_m_per_s, b.p.v_m_per_s));
  EXPECT_TRUE(same_bits(a.p.w_rad_s, b.p.w_rad_s));
  EXPECT_TRUE(same_bits(a.p.f_N, b.p.f_N));
  EXPECT_TRUE(same_bits(a.p.t_Nm, b.p.t_Nm));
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
  // the bucket is the dashpots' exact discrete work (contact.hpp, Dissipation); what is left is
  // the Hertz spring's integration error and the closing of the wall contacts with their own
  // velocity: measured 1.7e-4 (the session-4 count gamma_n v_n^2 dt was 1.3 % off here)
  EXPECT_NEAR(e.dissipated.normal_damping, lost, 1e-3 * lost);
}

// Every dissipation bucket together, with friction: the loss of mechanical energy of 125 grains
// (e = 0.5) against the sum of the buckets, incl. the stiffness-change work of k_t(a) and k_r(a).
// The gap is the integrator's error: it must shrink with dt (first order: the stiffness-change
// and Coulomb terms, the contact geometry changing between the evaluations; the dashpots' own
// work is exact, see GranularDashpot), for ordinary (mu = 0.5) and sticking (mu = 100) friction,
// with and without rolling friction. Without the stiffness-change bucket the gap stays at 4 %
// (mu = 0.5) and 10-12 % (mu = 100) whatever dt.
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
      // first order in dt: |gap| <= 0.15 dt / T_R (measured 0.089 dt/T_R at mu = 0.5, 0.078
      // dt/T_R at mu = 100; with the session-4 damping count 0.21 and 0.33 dt/T_R)
      EXPECT_LT(std::abs(gap), 0.15 * frac) << "mu " << c.mu << " mu_r " << c.mur << " dt " << frac;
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
  b->mutable_engine().wall_hist.clear();
  b->load(file);
  b->init();
  b->run(600);
  EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));
  EXPECT_TRUE(same_bits(a->p.v_m_per_s, b->p.v_m_per_s));
  EXPECT_TRUE(same_bits(a->p.w_rad_s, b->p.w_rad_s));
  EXPECT_EQ(a->steps(), b->steps());
  EXPECT_GT(a->n_contacts(), 0u);
  EXPECT_EQ(a->energies().dissipated.total(), b->energies().dissipated.total());
  // every bucket, and the pair and wall histories incl. the viscous forces of the last
  // evaluation (format 3), bitwise
  EXPECT_EQ(std::memcmp(&a->dissipated(), &b->dissipated(), sizeof(Dissipation)), 0);
  const auto same_state = [](const ContactState& x, const ContactState& y) {
    const Vec3 vx[] = {x.shear_m, x.roll_torque_Nm, x.fdt_prev_N};
    const Vec3 vy[] = {y.shear_m, y.roll_torque_Nm, y.fdt_prev_N};
    const double sx[] = {x.u_coh_J, x.f_coh_prev_N, x.delta_m, x.e_el_J, x.fn_N, x.a_m};
    const double sy[] = {y.u_coh_J, y.f_coh_prev_N, y.delta_m, y.e_el_J, y.fn_N, y.a_m};
    return std::memcmp(vx, vy, sizeof(vx)) == 0 && std::memcmp(sx, sy, sizeof(sx)) == 0 &&
           x.flags == y.flags;
  };
  ASSERT_EQ(a->engine().nb.hist.size(), b->engine().nb.hist.size());
  std::size_t differ = 0, viscous = 0;
  for (std::size_t k = 0; k < a->engine().nb.hist.size(); ++k) {
    differ += same_state(a->engine().nb.hist[k], b->engine().nb.hist[k]) ? 0 : 1;
    viscous += norm2(a->engine().nb.hist[k].fdt_prev_N) > 0 ? 1 : 0;
  }
  ASSERT_EQ(a->engine().wall_hist.size(), b->engine().wall_hist.size());
  for (std::size_t i = 0; i < a->engine().wall_hist.size(); ++i) {
    ASSERT_EQ(a->engine().wall_hist[i].n, b->engine().wall_hist[i].n);
    for (int k = 0; k < a->engine().wall_hist[i].n; ++k)
      differ +=
          same_state(a->engine().wall_hist[i].c[k].s, b->engine().wall_hist[i].c[k].s) ? 0 : 1;
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(viscous, 0u);  // (the new fields are live)
}

// Restart format 1 (FJDEM001: no contact radius in the history, five dissipation buckets) still
// loads: a file written by that code at step 600 (data/restart_format1_box3.bin, see
// data/make_restart_format1.cpp), continued 600 steps, matches this code's own 1200-step run: the
// state to roundoff, the increments of the five old buckets (against this code's state of step
// 600 restarted without the tangential damping forces of step 600, which format 1 does not
// hold), and the
// stiffness-change work of steps 600-1200 (it needs the contact radii of step 600, recomputed
// from the stored overlaps).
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
  // the old code's value at step 600, of grain id 0
  EXPECT_EQ(a->p.x_m[static_cast<std::size_t>(a->index_of(0))].x, 2.2399274942927078e-05);
  const Dissipation d600 = a->dissipated();
  const std::size_t contacts600 = a->n_contacts();
  // this state as a format-1 file restores it: the tangential damping forces of step 600 set to 0
  const auto file_a = fj::test::scratch_dir("restart_v1") / "a600.bin";
  a->save(file_a);
  a->run(600);
  auto a2 = make();
  a2->p = Particles{};
  a2->mutable_engine().wall_hist.clear();
  a2->load(file_a);
  for (auto& h : a2->mutable_engine().nb.hist) h.fdt_prev_N = Vec3{};
  for (auto& w : a2->mutable_engine().wall_hist)
    for (auto& c : w.c) c.s.fdt_prev_N = Vec3{};
  a2->init();
  a2->run(600);
  auto b = make();
  b->p = Particles{};
  b->mutable_engine().wall_hist.clear();
  b->load(std::filesystem::path(FOCUSJET_SOURCE_DIR) /
          "tests/granular/data/restart_format1_box3.bin");
  EXPECT_EQ(b->n_contacts(), 13u);
  EXPECT_EQ(contacts600, 13u);
  EXPECT_EQ(b->dissipated().stiffness_change, 0.0);  // format 1 did not count it
  // (its sliding and rolling buckets hold the Coulomb-work form of format 1: compare increments)
  const Dissipation b600 = b->dissipated();
  // the file holds the old count gamma_n v_n^2 dt, read back bitwise; this code's exact count of
  // the same 600 steps is 1.4 % lower (dt = 0.05 T_R)
  EXPECT_EQ(b600.normal_damping, 8.9012691821088189e-11);
  EXPECT_GT(b600.normal_damping, d600.normal_damping);
  b->init();
  b->run(600);
  ASSERT_EQ(b->steps(), 1200);
  const auto xa = by_id(*a, a->p.x_m), xb = by_id(*b, b->p.x_m);
  double dx = 0;
  for (std::size_t i = 0; i < xa.size(); ++i) dx = std::max(dx, norm(xa[i] - xb[i]));
  std::printf(
      "format-1 restart: max position difference %.3e m; stiffness change %.6e J "
      "(continuous run %.6e J)\n",
      dx, b->dissipated().stiffness_change, (a->dissipated() - d600).stiffness_change);
  EXPECT_LT(dx, 1e-15);
  // (the continuous run also counts the second half step of the tangential damping work of step
  // 600, which a format-1 state does not hold: compare with the continuous state restarted
  // without it)
  const Dissipation da = a2->dissipated() - d600;
  const Dissipation db = b->dissipated() - b600;
  const Dissipation dc = a->dissipated() - d600;
  std::printf(
      "format-1 restart misses half a step of damping per contact: normal %.3e J, tangential "
      "%.3e J of %.3e J, %.3e J\n",
      dc.normal_damping - db.normal_damping, dc.tangential_damping - db.tangential_damping,
      dc.normal_damping, dc.tangential_damping);
  for (auto [x, y] :
       {std::pair{da.normal_damping, db.normal_damping},
        std::pair{da.tangential_damping, db.tangential_damping}, std::pair{da.sliding, db.sliding},
        std::pair{da.rolling, db.rolling}, std::pair{da.cohesion, db.cohesion}})
    EXPECT_NEAR(y, x, 1e-9 * std::abs(x));
  const double k_ref = da.stiffness_change;
  EXPECT_NE(k_ref, 0.0);
  EXPECT_NEAR(db.stiffness_change, k_ref, 1e-9 * std::abs(k_ref));
  // written again it is format 3 and continues bitwise
  const auto file = fj::test::scratch_dir("restart_v1") / "ck2.bin";
  auto c = make();
  c->p = Particles{};
  c->mutable_engine().wall_hist.clear();
  c->load(std::filesystem::path(FOCUSJET_SOURCE_DIR) /
          "tests/granular/data/restart_format1_box3.bin");
  c->init();
  c->save(file);
  auto d = make();
  d->p = Particles{};
  d->mutable_engine().wall_hist.clear();
  d->load(file);
  d->init();
  c->run(600);
  d->run(600);
  EXPECT_TRUE(same_bits(c->p.x_m, d->p.x_m));
  EXPECT_EQ(c->dissipated().stiffness_change, d->dissipated().stiffness_change);
  std::ifstream f(file, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  EXPECT_EQ(std::string(magic, 8), "FJDEM004");
}

// Restart format 2 (FJDEM002: no tangential damping force in the history) still loads. The
// file is made here from this code's own format-3 file of step 600 (the format-2 layout
// written field by field) and continued 600 steps: bitwise the continuous run restarted with
// fdt_prev_N = 0 (what format 2 restores), and the same positions as the continuous run.
TEST(GranularRestart, FormatTwoFilesStillLoadAndContinue) {
  omp_set_num_threads(1);
  const Material m = glass(630e6, 0.2, 0.5, 0.05);
  auto make = [&] {
    return box(4, m, 22.5e-6, "hertz/mindlin/epsd2/sjkr", {0, 0, -9.81}, 13, 0.3);
  };
  auto a = make();
  a->init();
  a->run(600);
  const auto dir = fj::test::scratch_dir("restart_v2");
  a->save(dir / "v4.bin");
  // transcode: header (magic, dt, 2 counts, t, steps, rebuilds, dangerous builds, lost count,
  // dissipation, from format 4 the energy byte), then the arrays in System::save order; the
  // contact records lose fdt_prev_N
  std::ifstream in(dir / "v4.bin", std::ios::binary);
  const std::string b3((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(b3.substr(0, 8), "FJDEM004");
  ASSERT_EQ(b3[72 + sizeof(Dissipation)], '\1');  // (the bookkeeping ran at every step)
  std::string b2 = "FJDEM002" + b3.substr(8, 72 + sizeof(Dissipation) - 8);
  std::size_t off = 72 + sizeof(Dissipation) + 1;
  struct StateV2 {  // (the session-4 ContactState, 104 B)
    Vec3 shear_m, roll_torque_Nm;
    double u_coh_J, f_coh_prev_N, delta_m, e_el_J, fn_N;
    std::uint32_t flags;
    double a_m;
  };
  struct WallContactV2 {
    std::uint32_t wall;
    std::uint64_t feature;
    StateV2 s;
  };
  struct WallSlotsV2 {
    int n;
    std::array<WallContactV2, WallSlots::kCapacity> c;
  };
  static_assert(sizeof(StateV2) == 104 && sizeof(WallSlotsV2) == 728);
  const auto v2_of = [](const ContactState& c) {
    StateV2 o{};
    o.shear_m = c.shear_m;
    o.roll_torque_Nm = c.roll_torque_Nm;
    o.u_coh_J = c.u_coh_J;
    o.f_coh_prev_N = c.f_coh_prev_N;
    o.delta_m = c.delta_m;
    o.e_el_J = c.e_el_J;
    o.fn_N = c.fn_N;
    o.flags = c.flags;
    o.a_m = c.a_m;
    return o;
  };
  const auto raw = [&](std::size_t elem) {  // copy one array as is
    std::uint64_t n = 0;
    std::memcpy(&n, b3.data() + off, 8);
    b2 += b3.substr(off, 8 + n * elem);
    off += 8 + n * elem;
  };
  const auto count = [&] {
    std::uint64_t n = 0;
    std::memcpy(&n, b3.data() + off, 8);
    b2 += b3.substr(off, 8);
    off += 8;
    return n;
  };
  raw(8);                                           // id
  for (int q = 0; q < 5; ++q) raw(sizeof(Vec3));    // x, v, w, f, t
  for (int q = 0; q < 3; ++q) raw(sizeof(double));  // r, m, I
  raw(sizeof(int));                                 // mat
  raw(1);                                           // lost
  raw(sizeof(std::size_t));                         // nb_start
  raw(sizeof(std::uint32_t));                       // nb_j
  for (std::uint64_t k = 0, n = count(); k < n; ++k) {
    ContactState c;
    std::memcpy(static_cast<void*>(&c), b3.data() + off, sizeof(c));
    off += sizeof(c);
    const StateV2 o = v2_of(c);
    b2.append(reinterpret_cast<const char*>(&o), sizeof(o));
  }
  raw(sizeof(Vec3));  // x_ref
  for (std::uint64_t k = 0, n = count(); k < n; ++k) {
    WallSlots w;
    std::memcpy(static_cast<void*>(&w), b3.data() + off, sizeof(w));
    off += sizeof(w);
    WallSlotsV2 o{};
    o.n = w.n;
    for (int q = 0; q < WallSlots::kCapacity; ++q)
      o.c[static_cast<std::size_t>(q)] = {w.c[q].wall, w.c[q].feature, v2_of(w.c[q].s)};
    b2.append(reinterpret_cast<const char*>(&o), sizeof(o));
  }
  raw(8);  // lost ids
  ASSERT_EQ(off, b3.size());
  {
    std::ofstream out(dir / "v2.bin", std::ios::binary);
    out.write(b2.data(), static_cast<std::streamsize>(b2.size()));
  }
  const auto restore = [&](const std::filesystem::path& f, bool zero_fdt) {
    auto s = make();
    s->p = Particles{};
    s->mutable_engine().wall_hist.clear();
    s->load(f);
    if (zero_fdt) {
      for (auto& h : s->mutable_engine().nb.hist) h.fdt_prev_N = Vec3{};
      for (auto& w : s->mutable_engine().wall_hist)
        for (auto& c : w.c) c.s.fdt_prev_N = Vec3{};
    }
    s->init();
    s->run(600);
    return s;
  };
  const auto b = restore(dir / "v2.bin", false), c = restore(dir / "v4.bin", true);
  a->run(600);
  EXPECT_TRUE(same_bits(b->p.x_m, c->p.x_m));
  EXPECT_TRUE(same_bits(b->p.v_m_per_s, c->p.v_m_per_s));
  EXPECT_TRUE(same_bits(b->p.w_rad_s, c->p.w_rad_s));
  EXPECT_EQ(std::memcmp(&b->dissipated(), &c->dissipated(), sizeof(Dissipation)), 0);
  EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));  // (the history's new field is bookkeeping only)
  // the tangential damping work not counted: half a step of the contacts sticking at step 600
  const double missed = a->dissipated().tangential_damping - b->dissipated().tangential_damping;
  std::printf("format-2 restart: tangential damping %.6e J, continuous %.6e J\n",
              b->dissipated().tangential_damping, a->dissipated().tangential_damping);
  EXPECT_NE(missed, 0.0);
  EXPECT_LT(std::abs(missed), 0.01 * a->dissipated().tangential_damping);
  EXPECT_EQ(a->dissipated().normal_damping, b->dissipated().normal_damping);  // (from fn_N)
}

// With threads the pair loop's row blocks are cut by the work of the state and the threads'
// measured speeds, which a restart does not reproduce; no sum depends on the cut, so N steps +
// restart + N steps equals 2N steps bitwise at 2 threads too (1331 grains, above
// System::kMinParallel).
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
  b->mutable_engine().wall_hist.clear();
  b->load(file);
  b->init();
  b->run(150);
  omp_set_num_threads(nmax);
  EXPECT_EQ(a->threads(), 2);
  EXPECT_GT(a->n_contacts(), 100u);
  EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));
  EXPECT_TRUE(same_bits(a->p.v_m_per_s, b->p.v_m_per_s));
  EXPECT_TRUE(same_bits(a->p.w_rad_s, b->p.w_rad_s));
  EXPECT_EQ(a->energies().dissipated.total(), b->energies().dissipated.total());
}

// Every force and dissipation sum has an order fixed by the state (forces.cpp): 1, 2 and 3
// threads give the same bits.
TEST(GranularThreads, BitwiseAtFixedThreadsAndAcrossThreadCounts) {
  const int nmax = omp_get_max_threads();
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto s = box(11, glass(), 22.5e-6, "hertz/mindlin/epsd2/none", {0, 0, -9.81}, 5, 0.5);
    s->init();
    EXPECT_GE(s->p.size(), System::kMinParallel);
    s->run(150);
    EXPECT_EQ(s->threads(), threads);
    return by_id(*s, s->p.x_m);
  };
  const auto a = run(2), b = run(2), c = run(1), d = run(3);
  omp_set_num_threads(nmax);
  EXPECT_TRUE(same_bits(a, b));
  EXPECT_TRUE(same_bits(a, c));
  EXPECT_TRUE(same_bits(a, d));
  double dmax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) dmax = std::max(dmax, norm(a[i] - c[i]));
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
    *rebuilds = s.rebuilds();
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
  EXPECT_EQ(s.lost_count(), 1);
  ASSERT_EQ(s.lost_ids().size(), 1u);
  EXPECT_EQ(s.lost_ids()[0], 5u);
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
namespace {
// A fast, colliding box of polydisperse grains for the kernel comparisons: 125 grains on 1 thread
// with two materials (every other grain; per-lane material pairs), 1331 on 2 threads with one
// (set once per batch). The material carries sjkr, JKR and epsd parameters; each model reads its
// own.
std::unique_ptr<System> mixed_box(const char* model, int threads) {
  Material m = glass(630e6, 0.3, 0.4, 0.08);
  m.cohesion_energy_density_J_per_m3 = 3e5;
  m.work_of_adhesion_J_per_m2 = 1e-3;
  m.rolling_viscous_damping = 0.3;
  auto s = box(threads == 1 ? 5 : 11, m, 22.5e-6, model, {0, 0, -9.81}, 17, 0.8);
  Material m2 = glass(2e9, 0.6, 0.2, 0.02);
  m2.cohesion_energy_density_J_per_m3 = 1e5;
  s->add_material(m2);
  if (threads == 1)
    for (std::size_t i = 1; i < s->p.size(); i += 2) s->p.mat[i] = 1;
  return s;
}
// mixed_box(model, threads) on that many threads, set(system) applied, initialised
std::unique_ptr<System> init_mixed_box(const char* model, int threads,
                                       const std::function<void(System&)>& set) {
  omp_set_num_threads(threads);
  auto s = mixed_box(model, threads);
  set(*s);
  s->init();
  return s;
}
}  // namespace

// The wall slots follow their grains through a re-sort (rebuild() moves them in place, copying
// only the contacts): the colliding box with grains on all six walls, then a rebuild that sorts
// the cell layers the other way (gravity reversed: from the bottom instead of the top), which
// moves nearly every grain. Each grain's slots, by id, are those before, field by field, and
// zero past their count.
TEST(GranularHistory, WallSlotsFollowTheirGrainsThroughAReSort) {
  const int nmax = omp_get_max_threads();
  omp_set_num_threads(1);
  auto s = mixed_box("hertz/mindlin/epsd2/sjkr", 2);
  s->init();
  s->run(200);
  std::map<std::uint64_t, WallSlots> before;
  std::size_t with_walls = 0, two_or_more = 0;
  for (std::size_t i = 0; i < s->p.size(); ++i) {
    before[s->p.id[i]] = s->engine().wall_hist[i];
    with_walls += s->engine().wall_hist[i].n > 0;
    two_or_more += s->engine().wall_hist[i].n > 1;
  }
  ASSERT_GT(with_walls, 100u);
  ASSERT_GT(two_or_more, 0u);  // (grains at an edge of the box)
  const std::vector<std::uint64_t> ids_before = s->p.id;
  s->prm.gravity_m_per_s2 = {0, 0, 9.81};
  s->rebuild();
  std::size_t moved = 0;
  const auto same = [](const void* a, const void* b, std::size_t len) {
    return std::memcmp(a, b, len) == 0;
  };
  for (std::size_t i = 0; i < s->p.size(); ++i) {
    moved += s->p.id[i] != ids_before[i];
    const WallSlots &x = s->engine().wall_hist[i], &y = before.at(s->p.id[i]);
    ASSERT_EQ(x.n, y.n) << "grain " << s->p.id[i];
    for (std::size_t q = 0; q < static_cast<std::size_t>(WallSlots::kCapacity); ++q) {
      const WallContact &a = x.c[q], &b = y.c[q];
      const WallContact zero{};
      const WallContact& want = static_cast<int>(q) < y.n ? b : zero;
      const ContactState &u = a.s, &v = want.s;
      EXPECT_TRUE(a.wall == want.wall && a.feature == want.feature && u.flags == v.flags &&
                  same(&u.shear_m, &v.shear_m, sizeof(Vec3)) &&
                  same(&u.roll_torque_Nm, &v.roll_torque_Nm, sizeof(Vec3)) &&
                  same(&u.fdt_prev_N, &v.fdt_prev_N, sizeof(Vec3)) &&
                  same(&u.u_coh_J, &v.u_coh_J, sizeof(double)) &&
                  same(&u.f_coh_prev_N, &v.f_coh_prev_N, sizeof(double)) &&
                  same(&u.delta_m, &v.delta_m, sizeof(double)) &&
                  same(&u.e_el_J, &v.e_el_J, sizeof(double)) &&
                  same(&u.fn_N, &v.fn_N, sizeof(double)) && same(&u.a_m, &v.a_m, sizeof(double)))
          << "grain " << s->p.id[i] << " slot " << q;
    }
  }
  EXPECT_GT(moved, s->p.size() / 2);
  omp_set_num_threads(nmax);
}

// Where the row blocks are cut changes no bit: the fast, colliding, cohesive box (1331 grains,
// rebuilds, ending contacts, walls) on 1 thread, on 2 threads with equal, lopsided both ways and
// measured (Balance::time) shares, and on 3 threads (measured shares, and a middle block
// narrower than the rows a grain's reactions come from): positions, velocities, spins, forces,
// torques and every dissipation bucket bitwise equal, for the vectorised kernel (epsd2/sjkr) and
// the scalar one (epsd/jkr). The lopsided cuts do differ.
TEST(GranularThreads, BitwiseForAnyBlockCut) {
  const int nmax = omp_get_max_threads();
  for (const char* model : {"hertz/mindlin/epsd2/sjkr", "hertz/mindlin/epsd/jkr"}) {
    auto run = [&](int threads, Balance bal, std::vector<double> shares) {
      omp_set_num_threads(threads);
      auto s = mixed_box(model, 2);
      s->prm.balance = bal;
      s->mutable_engine().team.balance_share = std::move(shares);
      s->init();
      s->run(300);
      return s;
    };
    const auto ref = run(1, Balance::work, {});
    const auto lo = run(2, Balance::work, {0.2, 0.8}), hi = run(2, Balance::work, {0.8, 0.2});
    const auto eq = run(2, Balance::work, {}), tm = run(2, Balance::time, {});
    const auto t3 = run(3, Balance::time, {});
    // a narrow middle block (one or two 64-row groups): grains at the start of the last block get
    // reactions from both earlier blocks
    const auto n3 = run(3, Balance::work, {0.45, 0.05, 0.5});
    SCOPED_TRACE(model);
    ASSERT_EQ(lo->engine().team.blocks.size(), 3u);
    ASSERT_EQ(hi->engine().team.blocks.size(), 3u);
    ASSERT_EQ(n3->engine().team.blocks.size(), 4u);
    EXPECT_GT(n3->engine().team.blocks[2], n3->engine().team.blocks[1]);
    EXPECT_LE(n3->engine().team.blocks[2] - n3->engine().team.blocks[1], 128u);
    EXPECT_LT(lo->engine().team.blocks[1] + ref->p.size() / 4,
              hi->engine().team.blocks[1]);  // (the cuts differ)
    EXPECT_EQ(t3->threads(), 3);
    ASSERT_EQ(tm->engine().team.balance_share.size(), 2u);  // (the measured shares were taken)
    EXPECT_NEAR(tm->engine().team.balance_share[0] + tm->engine().team.balance_share[1], 1.0,
                1e-12);
    EXPECT_GT(ref->rebuilds(), 0);
    EXPECT_GT(ref->dissipated().sliding, 0.0);
    EXPECT_GT(ref->dissipated().cohesion + ref->dissipated().normal_damping, 0.0);
    for (const System* x : {lo.get(), hi.get(), eq.get(), tm.get(), t3.get(), n3.get()}) {
      expect_same_motion(*ref, *x);
      EXPECT_EQ(std::memcmp(&ref->dissipated(), &x->dissipated(), sizeof(Dissipation)), 0);
      EXPECT_EQ(ref->n_contacts(), x->n_contacts());
    }
  }
  omp_set_num_threads(nmax);
}

// The group weights a force evaluation leaves for the next one (each thread weighs its own
// groups after its loops, ThreadBlocks::group_weight) are those a fresh weighing of the same state
// gives: 2 and 3 threads, after steps with rebuilds and contacts that form and end; and a rebuild
// clears them.
TEST(GranularThreads, CarriedGroupWeightsEqualAFreshWeighing) {
  const int nmax = omp_get_max_threads();
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    auto s = mixed_box("hertz/mindlin/epsd2/sjkr", 2);
    s->init();
    s->run(150);
    SCOPED_TRACE(threads);
    ASSERT_GT(s->rebuilds(), 0);
    const std::vector<std::uint64_t> carried =
        s->engine().team.group_weight[s->engine().team.weight_buf];
    ASSERT_EQ(carried.size(), (s->p.size() + 63) / 64);
    // the same state weighed afresh: the next evaluation (no step between) finds no weights,
    // weighs every group before its loops into the buffer it cuts by, then swaps the buffers
    for (auto& gw : s->mutable_engine().team.group_weight) gw.clear();
    const int buf = s->engine().team.weight_buf;
    s->compute_forces();
    EXPECT_EQ(s->engine().team.weight_buf, buf ^ 1);
    EXPECT_EQ(s->engine().team.group_weight[buf], carried);
    EXPECT_EQ(s->engine().team.group_weight[buf ^ 1],
              carried);  // (what it left: its contacts are the same)
    std::uint64_t total = 0;
    for (std::uint64_t w : carried) total += w;
    EXPECT_GT(total, 6u * s->p.size());  // (more than the rows: list entries and contacts)
    s->rebuild();
    EXPECT_TRUE(s->engine().team.group_weight[0].empty() &&
                s->engine().team.group_weight[1].empty());
  }
  omp_set_num_threads(nmax);
}

// Balance::time: the shares move a tenth of the way per evaluation toward equal busy times, each
// thread's speed being its block's weight per busy second in the force region.
TEST(GranularThreads, TimeBalanceMovesTheSharesTowardEqualBusyTimes) {
  System s(SystemParams{});
  s.update_balance({1.0, 0.5}, {100, 100});  // thread 1 twice as fast: shares -> 1/3, 2/3
  ASSERT_EQ(s.engine().team.balance_share.size(), 2u);
  EXPECT_DOUBLE_EQ(s.engine().team.balance_share[0], 0.5 + 0.1 * (1.0 / 3.0 - 0.5));
  EXPECT_DOUBLE_EQ(s.engine().team.balance_share[1], 0.5 + 0.1 * (2.0 / 3.0 - 0.5));
  for (int k = 0; k < 200; ++k) s.update_balance({1.0, 0.5}, {100, 100});
  EXPECT_NEAR(s.engine().team.balance_share[0], 1.0 / 3.0, 1e-9);
  // with those shares the blocks hold 50 and 100 weight units in equal times: they stay
  for (int k = 0; k < 50; ++k) s.update_balance({1.0, 1.0}, {50, 100});
  EXPECT_NEAR(s.engine().team.balance_share[0], 1.0 / 3.0, 1e-9);
  const std::vector<double> before = s.engine().team.balance_share;
  s.update_balance({1.0, 0.0}, {100, 100});  // no time measured: nothing learnt
  s.update_balance({1.0, 1.0}, {100, 0});    // an empty block: nothing learnt
  EXPECT_EQ(s.engine().team.balance_share, before);
}

TEST(GranularBatched, BitwiseTheScalarKernel) {
  const int nmax = omp_get_max_threads();
  for (const char* model : {"hertz/mindlin/none/none", "hertz/mindlin/none/sjkr",
                            "hertz/mindlin/epsd2/none", "hertz/mindlin/epsd2/sjkr"}) {
    for (int threads : {1, 2}) {
      auto run = [&](bool batched) {
        auto s = init_mixed_box(model, threads, [&](System& x) { x.prm.batched_pairs = batched; });
        s->run(400);
        return s;
      };
      const auto a = run(true), b = run(false);
      SCOPED_TRACE(std::string(model) + " threads " + std::to_string(threads));
      expect_same_motion(*a, *b);
      ASSERT_EQ(a->engine().nb.hist.size(), b->engine().nb.hist.size());
      std::size_t differ = 0;  // field by field (the padding after flags is not state)
      for (std::size_t k = 0; k < a->engine().nb.hist.size(); ++k) {
        const ContactState &x = a->engine().nb.hist[k], &y = b->engine().nb.hist[k];
        const double fx[] = {
            x.shear_m.x,        x.shear_m.y,        x.shear_m.z,   x.roll_torque_Nm.x,
            x.roll_torque_Nm.y, x.roll_torque_Nm.z, x.u_coh_J,     x.f_coh_prev_N,
            x.delta_m,          x.e_el_J,           x.fn_N,        x.a_m,
            x.fdt_prev_N.x,     x.fdt_prev_N.y,     x.fdt_prev_N.z};
        const double fy[] = {
            y.shear_m.x,        y.shear_m.y,        y.shear_m.z,   y.roll_torque_Nm.x,
            y.roll_torque_Nm.y, y.roll_torque_Nm.z, y.u_coh_J,     y.f_coh_prev_N,
            y.delta_m,          y.e_el_J,           y.fn_N,        y.a_m,
            y.fdt_prev_N.x,     y.fdt_prev_N.y,     y.fdt_prev_N.z};
        if (std::memcmp(fx, fy, sizeof(fx)) != 0 || x.flags != y.flags) ++differ;
      }
      EXPECT_EQ(differ, 0u);
      EXPECT_EQ(std::memcmp(&a->dissipated(), &b->dissipated(), sizeof(Dissipation)), 0);
      // the run exercised what the kernel covers: sliding, damping, stiffness change, rolling
      // limit (epsd2), ended contacts (rebuilds with history), cohesion (sjkr, in e_el)
      EXPECT_GT(a->dissipated().sliding, 0.0);
      EXPECT_GT(a->dissipated().normal_damping, 0.0);
      EXPECT_GT(a->dissipated().tangential_damping, 0.0);
      EXPECT_NE(a->dissipated().stiffness_change, 0.0);
      if (std::string(model).find("epsd2") != std::string::npos) {
        EXPECT_GT(a->dissipated().rolling, 0.0);
      }
      EXPECT_GT(a->rebuilds(), 0);
      EXPECT_GT(a->engine().batched_lanes, 0);  // (the vectorised kernel did run)
      EXPECT_EQ(b->engine().batched_lanes, 0);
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
          if (cand && s->engine().nb.cand_tau_m >= 0 && !s->engine().nb.j.empty())
            least_fraction =
                std::min(least_fraction, static_cast<double>(s->engine().nb.cand_k.size()) /
                                             static_cast<double>(s->engine().nb.j.size()));
        }
        return s;
      };
      const auto a = run(true), b = run(false);
      SCOPED_TRACE(std::string(model) + " threads " + std::to_string(threads));
      expect_same_motion(*a, *b);
      EXPECT_EQ(std::memcmp(&a->dissipated(), &b->dissipated(), sizeof(Dissipation)), 0);
      EXPECT_GT(a->rebuilds(), 2);
      EXPECT_GT(a->engine().nb.cand_builds, a->rebuilds());  // retaken between list builds
      EXPECT_EQ(b->engine().nb.cand_builds, 0);
      EXPECT_LT(least_fraction, 0.8);  // entries were skipped
      EXPECT_GT(a->n_contacts(), 0u);
    }
  }
  omp_set_num_threads(nmax);
}

// ---------------------------------------------------------------- exact dashpot bookkeeping
namespace {

// The work identity of the scheme (System::step, Dissipation in contact.hpp): with the
// half-step kinetic energy K^{n+1/2} (v^{n+1/2} = v^n + dt F^n / 2m, spins alike),
// K^{n+1/2} - K^{n-1/2} = sum of F^n . v^n dt + T^n . w^n dt over the forces of evaluation n
// (v^n = (v^{n-1/2} + v^{n+1/2}) / 2). The test adds up, from the trajectory alone, the work of
// every non-viscous force (Hertz normal spring from the overlap, the Mindlin spring from its own
// integration of the contact-point velocity, gravity); what the dashpots took is then
// W_cons - (K_end - K_start), independently of the engine's buckets.
struct WorkLedger {
  double w_cons = 0;     ///< work of the conservative forces [J]
  double old_count = 0;  ///< the session-4 count gamma |v^{n-1/2}|^2 dt of all dashpots [J]
  double x_max = 0;      ///< max gamma dt / m_eff seen (normal, or tangential with spin)
};

double half_step_kinetic(const System& s, double sign) {
  double k = 0;
  const double h = 0.5 * s.prm.dt_s;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    const Vec3 v = s.p.v_m_per_s[i] + (sign * h / s.p.m_kg[i]) * s.p.f_N[i];
    const Vec3 w = s.p.w_rad_s[i] + (sign * h / s.p.I_kg_m2[i]) * s.p.t_Nm[i];
    k += 0.5 * s.p.m_kg[i] * norm2(v) + 0.5 * s.p.I_kg_m2[i] * norm2(w);
  }
  return k;
}

double beta_of(double e) {  // ln e / sqrt(ln^2 e + pi^2)
  return std::log(e) / std::sqrt(std::log(e) * std::log(e) + kPi * kPi);
}

}  // namespace

// Normal damping alone (mu = 0, head-on, no spin): two spheres, and a sphere on a plane, from a
// gap through one strongly damped impact (e = 0.05) at dt = 0.6 T_R, where gamma_n dt / m*
// reaches 0.94 (pair) at the deepest overlap, until well after separation. The normal-damping
// bucket must equal the discrete loss to roundoff; the old count gamma_n v_n^2 dt overshoots it
// (printed, asserted).
TEST(GranularDashpot, NormalBucketIsTheExactDiscreteLossPairAndWall) {
  for (bool wall : {false, true}) {
    const double r = 22.5e-6, v0 = 2.0, e = 0.05, frac = 0.6;
    const Material m = glass(630e6, e, 0.0, 0.0);
    SystemParams prm;
    prm.gravity_m_per_s2 = {0, 0, 0};
    prm.model = "hertz/mindlin/none/none";
    prm.dt_s = frac * trayleigh(m, r);
    System s(prm);
    s.add_material(m);
    s.add_particle(0, {0, 0, r * 1.002}, {0, 0, -v0}, {}, r, 0);
    if (wall)
      s.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
    else
      s.add_particle(1, {0, 0, -r * 1.002}, {0, 0, v0}, {}, r, 0);
    s.init();
    ASSERT_EQ(s.n_contacts(), 0u);
    const double Y = mix(m, m).Y_Pa, R = wall ? r : 0.5 * r;
    const double mstar = wall ? s.p.m_kg[0] : 0.5 * s.p.m_kg[0];
    const double dt = prm.dt_s, h = 0.5 * dt;
    const double k0 = half_step_kinetic(s, +1);
    WorkLedger L;
    bool touched = false;
    int after = 0;
    for (int step = 0; step < 100000 && after < 20; ++step) {
      s.step();
      const Vec3 xi = s.p.x_m[0], xj = wall ? Vec3{0, 0, 0} : s.p.x_m[1];
      const double dist = wall ? xi.z : norm(xi - xj);
      const double d = (wall ? r : 2 * r) - dist;
      const Vec3 n = wall ? Vec3{0, 0, 1} : (xi - xj) / dist;
      const Vec3 vrel = wall ? s.p.v_m_per_s[0] : s.p.v_m_per_s[0] - s.p.v_m_per_s[1];
      if (d > 0) {
        touched = true;
        const double a = std::sqrt(R * d);
        L.w_cons += 4.0 / 3.0 * Y * a * d / R * R * dot(n, vrel) * dt;  // 4/3 Y* sqrt(R) d^1.5
        // the old count, with the velocity this evaluation used (v^{n-1/2})
        const Vec3 fi = s.p.f_N[0];
        const Vec3 vh = wall ? s.p.v_m_per_s[0] - (h / s.p.m_kg[0]) * fi
                             : s.p.v_m_per_s[0] - (h / s.p.m_kg[0]) * fi -
                                   (s.p.v_m_per_s[1] - (h / s.p.m_kg[1]) * s.p.f_N[1]);
        const double gn = -2.0 * std::sqrt(5.0 / 6.0) * beta_of(e) * std::sqrt(2 * Y * a * mstar);
        L.old_count += gn * dot(n, vh) * dot(n, vh) * dt;
        L.x_max = std::max(L.x_max, gn * dt / mstar);
      } else if (touched) {
        ++after;
      }
    }
    ASSERT_TRUE(touched);
    ASSERT_EQ(s.n_contacts(), 0u);
    const double loss = L.w_cons - (half_step_kinetic(s, +1) - k0);
    const Dissipation& D = s.dissipated();
    std::printf(
        "%s, normal damping at gamma_n dt/m* up to %.3f: loss %.12e J, bucket %.12e J "
        "(rel diff %.2e), old count %.6e J (%.4f x the loss)\n",
        wall ? "wall" : "pair", L.x_max, loss, D.normal_damping, (D.normal_damping - loss) / loss,
        L.old_count, L.old_count / loss);
    EXPECT_GT(loss, 0.9 * k0);  // (e = 0.05: nearly all of it)
    EXPECT_GT(L.x_max, 0.6);    // (the old count overshoots by ~2 / (2 - x))
    if (wall) {
      // a contact with a plane ends without an evaluation of the separated grain (the hit list
      // of a non-cohesive model holds touching grains only): its last damping force is closed
      // with the velocity of its own evaluation (ContactModel::end), off by its last half-step
      // velocity change (measured 5.2e-5 of the loss)
      EXPECT_NEAR(D.normal_damping, loss, 2e-4 * loss);
    } else {
      // the pair ends at an evaluation (batched -> scalar kernel with this step's velocity):
      // exact (measured 1e-16)
      EXPECT_NEAR(D.normal_damping, loss, 1e-12 * loss);
    }
    EXPECT_EQ(D.tangential_damping, 0.0);
    EXPECT_EQ(D.sliding, 0.0);
    // the old count fails the same balance by far more than its roundoff
    EXPECT_GT(std::abs(L.old_count - loss), 1e-2 * loss);
  }
}

// A grain held on a plane by a strong body force (1e4 g, so the contact is stiff enough for
// gamma dt / m_eff to near its limit at dt = 0.6 T_R), started at rest at 1.5 times its
// equilibrium overlap (normal oscillation) or at the equilibrium overlap with a tangential
// velocity (mu = 1e3: it sticks; with the spin the tangential effective mass is 2/7 m), until it
// rests. The contact persists (no closing term) and its geometry is fixed (plane normal; the
// lever r - d changes only with the tiny normal motion), so the buckets are the discrete loss to
// roundoff; the old count misses it by the factor ~2 / (2 - x).
TEST(GranularDashpot, BucketsAreTheExactDiscreteLossOnAPlaneNormalAndTangential) {
  for (bool tangential : {false, true}) {
    const double r = 22.5e-6, e = 0.05, gacc = 1e5, vt0 = 2e-3;
    const Material m = glass(630e6, e, 1e3, 0.0);
    SystemParams prm;
    prm.gravity_m_per_s2 = {0, 0, -gacc};
    prm.model = "hertz/mindlin/none/none";
    prm.dt_s = 0.6 * trayleigh(m, r);
    const MaterialPair mp = mix(m, m);
    const double Y = mp.Y_Pa, G = mp.G_Pa, R = r;
    const double mass = m.density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
    // m g = 4/3 Y* sqrt(R) d^(3/2)
    const double d_eq = std::pow(3.0 * mass * gacc / (4.0 * Y * std::sqrt(R)), 2.0 / 3.0);
    const double d0 = tangential ? d_eq : 1.5 * d_eq;
    System s(prm);
    s.add_material(m);
    s.add_particle(0, {0, 0, r - d0}, {}, {}, r, 0);
    s.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
    s.init();  // (evaluation 0 at rest: no damping force yet)
    ASSERT_EQ(s.n_contacts(), 1u);
    ASSERT_EQ(s.dissipated().total(), 0.0);
    if (tangential) s.p.v_m_per_s[0] = {vt0, 0, 0};
    const double dt = prm.dt_s, h = 0.5 * dt, I = s.p.I_kg_m2[0];
    const double k0 = half_step_kinetic(s, +1);
    const Vec3 n{0, 0, 1}, gv{0, 0, -gacc};
    WorkLedger L;
    Vec3 shear{};  // the Mindlin spring displacement, integrated here from the trajectory
    for (int step = 0; step < 3000; ++step) {
      s.step();
      const Vec3 x = s.p.x_m[0], v = s.p.v_m_per_s[0], w = s.p.w_rad_s[0];
      const Vec3 f = s.p.f_N[0], tq = s.p.t_Nm[0];
      const double d = r - x.z, a = std::sqrt(R * d), l = r - d;
      ASSERT_GT(d, 0.0);
      // the velocities of this evaluation (v^{n-1/2}) and the full-step ones (v^n)
      const Vec3 vh = v - (h / mass) * f, wh = w - (h / I) * tq;
      const Vec3 vc_h = vh - l * cross(wh, n), vc = v - l * cross(w, n);
      const Vec3 vt_h = vc_h - dot(vc_h, n) * n;
      shear += vt_h * dt;
      const double kt = 8.0 * G * a;
      L.w_cons += (4.0 / 3.0 * Y * a * d) * dot(n, v) * dt;  // Hertz spring
      L.w_cons += dot(-kt * shear, vc) * dt;                 // Mindlin spring (lever -l n)
      L.w_cons += mass * dot(gv, v) * dt;                    // gravity
      const double gn = -2.0 * std::sqrt(5.0 / 6.0) * beta_of(e) * std::sqrt(2 * Y * a * mass);
      const double gt = -2.0 * std::sqrt(5.0 / 6.0) * beta_of(e) * std::sqrt(kt * mass);
      L.old_count += (gn * dot(n, vc_h) * dot(n, vc_h) + gt * norm2(vt_h)) * dt;
      L.x_max = std::max(L.x_max,
                         tangential ? gt * dt / (mass / (1.0 + mass * l * l / I)) : gn * dt / mass);
    }
    // at the end the contact point rests (the grain rests, or rolls without slip): the damping
    // work still owed by the last evaluation is ~0
    const double lend = r - (r - s.p.x_m[0].z);
    const Vec3 vc_end = s.p.v_m_per_s[0] + (h / mass) * s.p.f_N[0] -
                        lend * cross(s.p.w_rad_s[0] + (h / I) * s.p.t_Nm[0], n);
    ASSERT_LT(norm(vc_end), 1e-11);
    const double loss = L.w_cons - (half_step_kinetic(s, +1) - k0);
    const Dissipation& D = s.dissipated();
    const double buckets = D.normal_damping + D.tangential_damping;
    std::printf(
        "plane, %s: gamma dt/m_eff up to %.3f: loss %.12e J, buckets %.12e J (n %.6e t %.6e, rel "
        "diff %.2e), old count %.6e J (%.4f x the loss)\n",
        tangential ? "tangential" : "normal", L.x_max, loss, buckets, D.normal_damping,
        D.tangential_damping, (buckets - loss) / loss, L.old_count, L.old_count / loss);
    EXPECT_GT(loss, 0.0);
    EXPECT_NEAR(buckets, loss, 1e-12 * loss);  // (measured 3e-16 normal, 5e-15 tangential)
    EXPECT_EQ(D.sliding, 0.0);
    EXPECT_GT(std::abs(L.old_count - loss), 1e-2 * loss);
    if (tangential) {
      EXPECT_GT(L.x_max, 1.2);  // (measured 1.29; the old count is then 3.6 x the loss)
      EXPECT_GT(D.tangential_damping, 0.9 * loss);
    }
  }
}

// ------------------------------------------------------------------ energy bookkeeping off
// SystemParams::energy_tracking = false: the vectorised pair kernel keeps only the springs and
// skips the bookkeeping. No force depends on the bookkeeping, so every model (the four the
// vectorised kernel covers, and epsd/jkr, which runs the scalar kernel either way) gives bitwise
// the same positions, velocities, spins, forces, torques, springs and active flags, on 1 and 2
// threads, with two materials; Energies::exact says which runs know their energies.
TEST(GranularEnergyTracking, OffGivesBitwiseTheSameTrajectoriesAndSprings) {
  const int nmax = omp_get_max_threads();
  for (const char* model :
       {"hertz/mindlin/none/none", "hertz/mindlin/none/sjkr", "hertz/mindlin/epsd2/none",
        "hertz/mindlin/epsd2/sjkr", "hertz/mindlin/epsd/jkr"}) {
    for (int threads : {1, 2}) {
      auto run = [&](bool track) {
        auto s = init_mixed_box(model, threads, [&](System& x) { x.prm.energy_tracking = track; });
        EXPECT_TRUE(s->energies().exact);  // (the first evaluation always keeps it)
        s->run(400);
        return s;
      };
      const auto a = run(true), b = run(false);
      SCOPED_TRACE(std::string(model) + " threads " + std::to_string(threads));
      expect_same_motion(*a, *b);
      ASSERT_EQ(a->engine().nb.hist.size(), b->engine().nb.hist.size());
      std::size_t differ = 0, active = 0;
      for (std::size_t k = 0; k < a->engine().nb.hist.size(); ++k) {
        const ContactState &x = a->engine().nb.hist[k], &y = b->engine().nb.hist[k];
        const bool on_x = x.flags & ContactState::kActive, on_y = y.flags & ContactState::kActive;
        active += on_x ? 1 : 0;
        if (on_x != on_y || a->engine().nb.on[k] != b->engine().nb.on[k] ||
            std::memcmp(&x.shear_m, &y.shear_m, sizeof(Vec3)) != 0 ||
            std::memcmp(&x.roll_torque_Nm, &y.roll_torque_Nm, sizeof(Vec3)) != 0)
          ++differ;
      }
      EXPECT_EQ(differ, 0u);
      EXPECT_GT(active, 20u);  // (the scene has contacts: 46-48 of 125 grains at 1 thread)
      ASSERT_EQ(a->engine().wall_hist.size(), b->engine().wall_hist.size());
      for (std::size_t i = 0; i < a->engine().wall_hist.size(); ++i) {
        ASSERT_EQ(a->engine().wall_hist[i].n, b->engine().wall_hist[i].n);
        for (int q = 0; q < a->engine().wall_hist[i].n; ++q)
          EXPECT_EQ(std::memcmp(&a->engine().wall_hist[i].c[q].s.shear_m,
                                &b->engine().wall_hist[i].c[q].s.shear_m, sizeof(Vec3)),
                    0);
      }
      EXPECT_EQ(a->engine().batched_lanes, b->engine().batched_lanes);
      if (std::string(model).find("jkr") == std::string::npos) {
        EXPECT_GT(b->engine().batched_lanes, 0);  // (the untracked vectorised kernel did run)
      }
      const Energies ea = a->energies(), eb = b->energies();
      EXPECT_TRUE(ea.exact);
      EXPECT_FALSE(eb.exact);
      EXPECT_EQ(ea.kinetic, eb.kinetic);
      EXPECT_EQ(ea.rotational, eb.rotational);
      EXPECT_EQ(ea.gravitational, eb.gravitational);
      EXPECT_GT(ea.dissipated.sliding, 0.0);
      EXPECT_GT(ea.elastic, 0.0);
      EXPECT_EQ(eb.elastic, 0.0);  // (not known: left 0)
      EXPECT_EQ(eb.dissipated.total(), 0.0);
    }
  }
  omp_set_num_threads(nmax);
}

// Restarts keep the setting's consequence: an untracked run continues bitwise from its restart;
// its file cannot be continued with the bookkeeping (its histories carry none: refused with a
// message naming the key), and a format-3 file (FJDEM003: no energy byte) loads as tracked
// and continues bitwise as the same state written in format 4.
TEST(GranularEnergyTracking, RestartsUntrackedBitwiseRefuseTrackingAndReadFormatThree) {
  omp_set_num_threads(1);
  const Material m = glass(630e6, 0.2, 0.5, 0.05);
  auto make = [&](bool track) {
    auto s = box(4, m, 22.5e-6, "hertz/mindlin/epsd2/sjkr", {0, 0, -9.81}, 13, 0.3);
    s->prm.energy_tracking = track;
    return s;
  };
  const auto dir = fj::test::scratch_dir("restart_untracked");
  auto a = make(false);
  a->init();
  a->run(300);
  a->save(dir / "u.bin");
  a->run(300);
  auto b = make(false);
  b->p = Particles{};
  b->mutable_engine().wall_hist.clear();
  b->load(dir / "u.bin");
  EXPECT_FALSE(b->energy_exact());
  b->init();
  b->run(300);
  expect_same_motion(*a, *b);
  EXPECT_GT(a->n_contacts(), 10u);  // (18 of 64 grains)
  auto c = make(true);
  c->p = Particles{};
  c->mutable_engine().wall_hist.clear();
  try {
    c->load(dir / "u.bin");
    ADD_FAILURE() << "an untracked restart continued with the bookkeeping";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("energy_tracking"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("u.bin"), std::string::npos) << e.what();
  }
  // format 3: the format-4 file of a tracked run without its energy byte
  auto t = make(true);
  t->init();
  t->run(300);
  t->save(dir / "t4.bin");
  std::ifstream in(dir / "t4.bin", std::ios::binary);
  const std::string b4((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = 72 + sizeof(Dissipation);
  ASSERT_EQ(b4.substr(0, 8), "FJDEM004");
  ASSERT_EQ(b4[at], '\1');
  {
    std::ofstream out(dir / "t3.bin", std::ios::binary);
    const std::string b3 = "FJDEM003" + b4.substr(8, at - 8) + b4.substr(at + 1);
    out.write(b3.data(), static_cast<std::streamsize>(b3.size()));
  }
  auto restore = [&](const char* f) {
    auto s = make(true);
    s->p = Particles{};
    s->mutable_engine().wall_hist.clear();
    s->load(dir / f);
    EXPECT_TRUE(s->energy_exact());
    s->init();
    s->run(300);
    return s;
  };
  const auto r3 = restore("t3.bin"), r4 = restore("t4.bin");
  t->run(300);
  expect_same_motion(*r3, *r4);
  expect_same_motion(*t, *r4);
  EXPECT_EQ(std::memcmp(&r3->dissipated(), &t->dissipated(), sizeof(Dissipation)), 0);
}

// The case key: granular.energy_tracking = false runs without the energy entries in
// summary.json (and says so); with the impact probe, which reads the bookkeeping, it is refused
// with a message naming the key.
TEST(GranularEnergyTracking, CaseKeyRefusedWithTheProbeAndDropsTheEnergyEntries) {
  const std::string text = sphere_on_wall(630e6, 0.5, 22.5e-6, 1.001, "energy_tracking = false\n");
  const auto refused = run_text(text);
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_NE(refused.err.find("granular.energy_tracking"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("impact_probe"), std::string::npos) << refused.err;
  const auto off = run_text(text, "--set granular.impact_probe=false");
  ASSERT_EQ(off.code, 0) << off.err;
  expect_no_nan(off.j);
  EXPECT_FALSE(off.j["energy_tracking"].get<bool>());
  EXPECT_GT(off.j["kinetic_energy_J"].get<double>(), 0.0);
  EXPECT_FALSE(off.j.contains("elastic_energy_J"));
  EXPECT_FALSE(off.j.contains("dissipated_normal_damping_J"));
  EXPECT_FALSE(off.j.contains("energy_balance_error_J"));
  const auto on =
      run_text(text, "--set granular.impact_probe=false --set granular.energy_tracking=true");
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_TRUE(on.j["energy_tracking"].get<bool>());
  EXPECT_TRUE(on.j.contains("energy_balance_error_J"));
  // the same motion either way
  EXPECT_EQ(on.j["kinetic_energy_J"].get<double>(), off.j["kinetic_energy_J"].get<double>());
}

// The protocols that build their own systems (granular.jet, granular.angle_of_repose) keep the
// bookkeeping: energy_tracking = false there is refused, not ignored.
TEST(GranularEnergyTracking, ProtocolsRefuseTheKeyInsteadOfIgnoringIt) {
  for (const char* kind : {"granular.jet", "granular.angle_of_repose"}) {
    SCOPED_TRACE(kind);
    const auto c = run_text(std::string("[run]\nkind = \"") + kind +
                            "\"\n[granular]\nenergy_tracking = false\n");
    EXPECT_EQ(c.code, 2) << c.err;
    EXPECT_NE(c.err.find("granular.energy_tracking"), std::string::npos) << c.err;
    EXPECT_NE(c.err.find(kind), std::string::npos) << c.err;
  }
}

// A body-force module (System::BodyForce, the interface of a force beside the contacts, such as
// a gas phase) reads the grains by slot and adds one force per slot to gravity: gravity g plus a
// body force m g by slot gives bitwise the trajectories of gravity 2 g (m (2 g) = m g + m g
// exactly), through contacts, walls and the list builds that re-sort the slots (the masses
// differ by slot, so a stale slot order would show); a module that resizes its array is refused.
TEST(GranularBodyForce, GravityAsABodyForceIsBitwiseGravity) {
  const Material m = glass(630e6, 0.3, 0.5, 0.05);
  const Vec3 g{0.0, 0.0, -9.81};
  auto a = box(5, m, 22.5e-6, "hertz/mindlin/epsd2/none", 2.0 * g, 5, 0.3);
  auto b = box(5, m, 22.5e-6, "hertz/mindlin/epsd2/none", g, 5, 0.3);
  std::int64_t calls = 0;
  b->set_body_force([&](const System& s, std::vector<Vec3>& f) {
    ++calls;
    for (std::size_t i = 0; i < s.p.size(); ++i) f[i] = s.p.m_kg[i] * g;
  });
  a->init();
  b->init();
  a->run(1500);
  b->run(1500);
  EXPECT_GT(b->rebuilds(), 1);
  EXPECT_GE(calls, 1500);
  EXPECT_TRUE(same_bits(a->p.x_m, b->p.x_m));
  EXPECT_TRUE(same_bits(a->p.v_m_per_s, b->p.v_m_per_s));
  EXPECT_TRUE(same_bits(a->p.w_rad_s, b->p.w_rad_s));
  EXPECT_GT(a->n_contacts(), 0u);

  b->set_body_force([](const System&, std::vector<Vec3>& f) { f.pop_back(); });
  EXPECT_THROW(b->step(), std::logic_error);
}
