// Unit tests of the DEM contact kernels and mix(): each against a closed-form value.
#include <gtest/gtest.h>

#include <cmath>

#include "granular/contact.hpp"
#include "granular/material.hpp"

using namespace fj::granular;

namespace {
Material glass() {
  Material m;
  m.youngs_modulus_Pa = 63e9;
  m.poisson_ratio = 0.24;
  m.density_kg_per_m3 = 2500;
  return m;
}
ContactProps pair_props(const Material& m, double r, double W) {
  Material a = m;
  a.work_of_adhesion_J_per_m2 = W;
  const double mass = m.density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
  const Body b{r, mass, 0.4 * mass * r * r};
  return mix(mix(a, a), b, b);
}
}  // namespace

TEST(GranularMix, EffectiveModuliRadiusMassPairAndWall) {
  Material a = glass(), b = glass();
  b.youngs_modulus_Pa = 20e9;
  b.poisson_ratio = 0.25;
  const MaterialPair mp = mix(a, b);
  EXPECT_NEAR(mp.Y_Pa, 1.0 / ((1 - 0.24 * 0.24) / 63e9 + (1 - 0.25 * 0.25) / 20e9), 1e-3);
  EXPECT_NEAR(mp.G_Pa, 1.0 / (2 * (2 - 0.24) * 1.24 / 63e9 + 2 * (2 - 0.25) * 1.25 / 20e9), 1e-3);
  const ContactProps c = mix(mp, Body{1e-3, 2e-6, 1e-12}, Body{3e-3, 6e-6, 1e-11});
  EXPECT_DOUBLE_EQ(c.R_m, 1.0 / (1.0 / 1e-3 + 1.0 / 3e-3));
  EXPECT_DOUBLE_EQ(c.m_kg, 1.0 / (1.0 / 2e-6 + 1.0 / 6e-6));
  // wall: R, m -> infinity gives the particle's own R and m; a rigid wall adds no compliance
  Material rigid = glass();
  rigid.rigid = true;
  const ContactProps w = mix(mix(a, rigid), Body{1e-3, 2e-6, 1e-12}, Body::wall());
  EXPECT_DOUBLE_EQ(w.R_m, 1e-3);
  EXPECT_DOUBLE_EQ(w.m_kg, 2e-6);
  EXPECT_NEAR(w.Y_Pa, 63e9 / (1 - 0.24 * 0.24), 1e-3);
  EXPECT_DOUBLE_EQ(w.I_roll_kg_m2, 1e-12 + 2e-6 * 1e-6);
}

TEST(GranularMix, DampingBetaAndRayleighTime) {
  EXPECT_DOUBLE_EQ(damping_beta(1.0), 0.0);
  const double l = std::log(0.2);
  EXPECT_DOUBLE_EQ(damping_beta(0.2), l / std::sqrt(l * l + kPi * kPi));
  Material m = glass();
  const double G = 63e9 / (2 * 1.24);
  EXPECT_DOUBLE_EQ(rayleigh_time_s(m, 1e-3),
                   kPi * 1e-3 * std::sqrt(2500 / G) / (0.1631 * 0.24 + 0.8766));
}

TEST(GranularJkr, ZeroLoadEquilibriumPullOffAndCriticalSeparation) {
  const ContactProps p = pair_props(glass(), 5e-6, 0.1);
  const double a0 = std::cbrt(9 * kPi * p.W_J_per_m2 * p.R_m * p.R_m / (2 * p.Y_Pa));
  EXPECT_NEAR(jkr_force(a0, p), 0.0, 1e-12 * jkr_pulloff_force(p));
  EXPECT_NEAR(jkr_overlap(a0, p), a0 * a0 / (3 * p.R_m), 1e-12 * a0 * a0 / p.R_m);
  // the contact radius solver inverts d(a) on the stable branch
  for (double f : {-0.99, -0.5, 0.0, 0.3, 1.0, 10.0}) {
    const double d = f > -1 && f < 0 ? -f * jkr_pulloff_overlap(p) : f * a0 * a0 / p.R_m;
    const double a = jkr_contact_radius(d, p);
    EXPECT_NEAR(jkr_overlap(a, p), d, 1e-10 * a0 * a0 / p.R_m) << f;
    EXPECT_GE(a, jkr_critical_radius(p));
  }
  EXPECT_NEAR(jkr_contact_radius(0.0, p),
              std::cbrt(2 * kPi * p.W_J_per_m2 * p.R_m * p.R_m / p.Y_Pa), 1e-9 * a0);
  // pull-off force: the most tensile force along the branch is -1.5 pi W R*
  double fmin = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double a = jkr_critical_radius(p) * (1.0 + 3.0 * k / 20000.0);
    fmin = std::min(fmin, jkr_force(a, p));
  }
  EXPECT_NEAR(fmin, -1.5 * kPi * p.W_J_per_m2 * p.R_m, 1e-6 * jkr_pulloff_force(p));
  // the neck breaks at the minimum of d(a): d'(a_c) = 0
  const double ac = jkr_critical_radius(p), h = 1e-6 * ac;
  EXPECT_NEAR((jkr_overlap(ac + h, p) - jkr_overlap(ac - h, p)) / (2 * h), 0.0, 1e-4);
  EXPECT_NEAR(jkr_pulloff_overlap(p), jkr_overlap(ac, p), 1e-12 * ac * ac / p.R_m);
  // force at the break: -5/6 pi W R*
  EXPECT_NEAR(jkr_force(ac, p), -5.0 / 6.0 * kPi * p.W_J_per_m2 * p.R_m,
              1e-9 * jkr_pulloff_force(p));
}

TEST(GranularSjkr, AreaOfTwoSpheresAndWallLimit) {
  // identical spheres: circle radius^2 = r^2 - (r - d/2)^2
  const double r = 1e-3, d = 1e-5;
  EXPECT_NEAR(sjkr_area(d, r, r), kPi * (r * r - (r - d / 2) * (r - d / 2)), 1e-9 * r * d);
  EXPECT_NEAR(sjkr_area(d, r, 1e6 * r), sjkr_area(d, r, INFINITY),
              1e-6 * sjkr_area(d, r, INFINITY));
  EXPECT_EQ(sjkr_area(-d, r, r), 0.0);
}

TEST(GranularKernels, HertzForceStiffnessAndNoCohesionCode) {
  const ContactProps p = pair_props(glass(), 1e-3, 0.0);
  using M = ContactModel<HertzNormal, MindlinTangential, NoCohesion, NoRolling>;
  static_assert(!M::kCohesive, "a model without cohesion compiles without the cohesion branch");
  ContactInput in{{0, 0, 1}, 1e-6, {0, 0, 0}, {0, 0, 0}, 1e-3, 1e-3, 1e-9};
  ContactState s;
  ContactOutput out;
  Dissipation e;
  ASSERT_TRUE(M::compute(in, p, s, out, e));
  EXPECT_NEAR(out.fn_N, 4.0 / 3.0 * p.Y_Pa * std::sqrt(p.R_m * 1e-6) * 1e-6, 1e-9 * out.fn_N);
  EXPECT_NEAR(s.e_el_J, 8.0 / 15.0 * p.Y_Pa * std::sqrt(p.R_m) * std::pow(1e-6, 2.5), 1e-20);
  // Coulomb limit: a large tangential displacement is truncated to mu |F_n|
  in.vc_m_per_s = {1e3, 0, 0};
  ContactState s2;
  ContactOutput o2;
  ContactProps pf = p;
  pf.mu = 0.3;
  ASSERT_TRUE(M::compute(in, pf, s2, o2, e));
  const double ft = std::hypot(o2.force_N.x, o2.force_N.y);
  const double fn = o2.force_N.z;
  EXPECT_NEAR(ft, 0.3 * std::abs(fn), 1e-9 * ft);
  EXPECT_GT(e.sliding, 0.0);
}
