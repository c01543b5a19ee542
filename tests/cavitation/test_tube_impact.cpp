// Verification of the tube's own impact (liquid/cavitation/tube_impact.hpp): the series contact
// law against its two limits, the contact duration of the empty tube against Hertz (Johnson,
// Contact Mechanics, sec. 11.1: 2.9432 x_max / v) and against the linear spring (pi sqrt(m/k)),
// Reissner's stiffness against its closed form, and momentum with the coupled column.
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "liquid/cavitation/tube_impact.hpp"

using namespace fj::liquid::cavitation;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

TubeImpactParams empty_tube() {
  TubeImpactParams p;
  p.tube_mass_kg = 14e-3;
  p.impact_speed_m_per_s = std::sqrt(2 * 9.81 * 0.11);
  p.hertz_K = 4.0 / 3.0 * hertz_effective_modulus(63e9, 0.2, 200e9, 0.3) * std::sqrt(8.3e-3);
  p.shell_stiffness_N_per_m = 2.8e7;
  p.fill_height_m = 0;
  return p;
}
}  // namespace

TEST(TubeImpact, ReissnerStiffnessClosedForm) {
  // 4 E h^2 / (R sqrt(3 (1 - nu^2))): glass, h = 1.2 mm, R_m = 7.7 mm.
  const double k = reissner_point_stiffness(63e9, 0.2, 1.2e-3, 7.7e-3);
  EXPECT_NEAR(k, 4 * 63e9 * 1.44e-6 / (7.7e-3 * std::sqrt(2.88)), 1e-6 * k);
  std::printf("Reissner k_s = %.4g N/m\n", k);
}

TEST(TubeImpact, SeriesForceHasBothLimitsAndAddsCompliances) {
  const double K = 1e10, ks = 3e7, x = 20e-6;
  EXPECT_NEAR(series_contact_force(x, K, kInf), K * std::pow(x, 1.5), 1e-9 * K * std::pow(x, 1.5));
  EXPECT_NEAR(series_contact_force(x, 1e30, ks), ks * x, 1e-6 * ks * x);
  const double F = series_contact_force(x, K, ks);
  EXPECT_NEAR(std::pow(F / K, 2.0 / 3.0) + F / ks, x, 1e-12 * x);  // the deflections add
  EXPECT_LT(F, std::min(K * std::pow(x, 1.5), ks * x));
  EXPECT_EQ(series_contact_force(-1e-6, K, ks), 0.0);
}

TEST(TubeImpact, EmptyTubeContactDurationMatchesHertzAndTheLinearSpring) {
  TubeImpactParams p = empty_tube();
  // Hertz alone (a shell 1e6 times stiffer): 2.9432 x_max / v and an elastic rebound.
  p.shell_stiffness_N_per_m = 1e6 * 2.8e7;
  const double v = p.impact_speed_m_per_s, m = p.tube_mass_kg;
  const double xmax = std::pow(15.0 * m * v * v / (16.0 * 0.75 * p.hertz_K), 0.4);
  TubeImpactResult r = tube_impact(p);
  const double tau_h = 2.9432 * xmax / v;
  std::printf("Hertz: tau = %.5g s, expected %.5g s, rebound %.5g of %.5g m/s\n",
              r.contact_duration_s, tau_h, r.rebound_m_per_s, v);
  EXPECT_NEAR(r.contact_duration_s / tau_h, 1.0, 2e-3);
  EXPECT_NEAR(r.rebound_m_per_s / v, 1.0, 1e-3);
  // The shell alone (Hertz 1e8 times stiffer): half a period of the linear spring.
  p = empty_tube();
  p.hertz_K *= 1e8;
  r = tube_impact(p);
  const double tau_s = std::numbers::pi * std::sqrt(m / p.shell_stiffness_N_per_m);
  std::printf("shell: tau = %.5g s, expected %.5g s\n", r.contact_duration_s, tau_s);
  EXPECT_NEAR(r.contact_duration_s / tau_s, 1.0, 2e-3);
  // Both in series: longer than either.
  p = empty_tube();
  r = tube_impact(p);
  EXPECT_GT(r.contact_duration_s, 1.01 * tau_s);
}

TEST(TubeImpact, CoupledColumnConservesMomentumAndStretchesThePulse) {
  TubeImpactParams p = empty_tube();
  const TubeImpactResult r0 = tube_impact(p);
  p.fill_height_m = 0.02;  // 2 L / c = 45 us: the reflected tension returns during the contact
  p.rho_kg_per_m3 = 820;
  p.c_m_per_s = 894;
  p.area_m2 = std::numbers::pi * 7.1e-3 * 7.1e-3;
  p.p_cav_Pa = -kInf;  // no separation: a linear column
  const TubeImpactResult r = tube_impact(p);
  std::printf("L = 20 mm: tau = %.4g s (empty %.4g s), rebound %.4g m/s\n", r.contact_duration_s,
              r0.contact_duration_s, r.rebound_m_per_s);
  // The liquid loads the tube: a longer contact than the empty tube, and less rebound.
  EXPECT_GT(r.contact_duration_s, 1.05 * r0.contact_duration_s);
  EXPECT_LT(r.rebound_m_per_s, r0.rebound_m_per_s);
  // Momentum: the tube's velocity change is the floor's impulse less the liquid's push (scheme),
  // and the liquid's momentum is the push (the free surface is pressure-free): coupling signs.
  const double dv = r.rebound_m_per_s + p.impact_speed_m_per_s;
  EXPECT_NEAR(p.tube_mass_kg * dv, r.floor_impulse_N_s - r.bottom_pressure_impulse_N_s,
              1e-6 * r.floor_impulse_N_s);
  std::printf("liquid momentum %.5g N s, bottom pressure impulse %.5g N s\n", r.liquid_momentum_N_s,
              r.bottom_pressure_impulse_N_s);
  EXPECT_NEAR(r.liquid_momentum_N_s / r.bottom_pressure_impulse_N_s, 1.0, 1e-2);
}
