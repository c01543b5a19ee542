// Verification of the Gilmore model (liquid/cavitation/bubble.hpp; Gilmore 1952, in the form of
// Lauterborn & Kurz 2010, Rep. Prog. Phys. 73, 106501) and its Tait liquid (Cole 1948):
// * the Tait relations pointwise: rho(p0) = rho0, c(p0) = c0, c^2 = dp/drho by finite
//   differences, H = int dp/rho against GSL quadrature, C^2 = c_inf^2 + (n - 1) H;
// * Gilmore -> Keller-Miksis at small wall Mach number, with a difference of second order in
//   R'/c (it falls ~100x when c grows 10x) while Keller-Miksis - Rayleigh-Plesset is first order;
// * the empty-cavity collapse time -> the Rayleigh time 0.91468 R0 sqrt(rho/dp) as c grows, with a
//   first-order correction in sqrt(dp/rho)/c that agrees with Keller-Miksis' to first order.
// * the Tait keys are case errors outside bubble.model = gilmore (and B must be positive); the
//   model is used by the cavitation run and agrees with Keller-Miksis in the slow growth phase.
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "liquid/cavitation/bubble.hpp"
#include "liquid/cavitation/check.hpp"
#include "liquid/cavitation/simulate.hpp"

using namespace fj::liquid::cavitation;

namespace {

double quad_enthalpy(const Tait& T, double p1, double p2) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  gsl_function F;
  F.function = [](double p, void* v) { return 1.0 / static_cast<const Tait*>(v)->density(p); };
  F.params = const_cast<Tait*>(&T);
  double I = 0, err = 0;
  gsl_integration_qags(&F, p1, p2, 0.0, 1e-13, 1000, w, &I, &err);
  gsl_integration_workspace_free(w);
  return I;
}

/// Empty-cavity collapse (no gas, vapour, tension or viscosity) under a constant p_inf = dp, to
/// R = 1e-2 R0, plus the Rayleigh tail from there to 0 (a 1e-5 fraction of t_c).
double collapse_time(BubbleModel m, double c) {
  const double R0 = 1e-3, rho = 1000.0, dp = 1e5;
  BubbleParams b;
  b.R0_m = R0;
  b.rho_kg_per_m3 = rho;
  b.p_g0_Pa = 0.0;
  b.c_m_per_s = c;
  b.p_ref_Pa = dp;
  b.tait_n = 7.15;
  IntegrateOptions o;
  o.model = m;
  o.stepper = Stepper::rk8pd;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.t_end_s = 1.0;
  o.stop_radius_m = 1e-2 * R0;
  const BubbleResult r = integrate_bubble(
      b, [dp](double) { return dp; }, R0, 0.0, o);
  EXPECT_TRUE(r.completed) << r.message;
  const double Rs = o.stop_radius_m;
  const double tail = std::sqrt(1.5 * rho / dp) * 0.4 * std::pow(Rs, 2.5) / std::pow(R0, 1.5);
  return (r.t_final_s + tail) / rayleigh_collapse_time(R0, rho, dp);
}

}  // namespace

TEST(Tait, RelationsHoldPointwise) {
  // Paper oil: rho 820, c 968 m/s at 1 atm, n from the universal Tait constant.
  const Tait T = Tait::from_sound_speed(820.0, 968.0, 101325.0, 10.2);
  EXPECT_NEAR(T.B_Pa, 820.0 * 968.0 * 968.0 / 10.2 - 101325.0, 1e-6);
  EXPECT_NEAR(T.density(101325.0), 820.0, 1e-12);
  EXPECT_NEAR(T.sound_speed(101325.0), 968.0, 1e-9);
  for (double p : {-0.4e6, 1e5, 5e6, 1e8, 1e9}) {
    const double h = 1e-4 * (std::abs(p) + T.B_Pa);
    const double dpdrho = 2 * h / (T.density(p + h) - T.density(p - h));
    EXPECT_NEAR(dpdrho / std::pow(T.sound_speed(p), 2), 1.0, 1e-7) << p;
  }
  for (auto [p1, p2] : {std::pair{101325.0, 5e6}, std::pair{101325.0, 1e9}, std::pair{-0.4e6, 2e5},
                        std::pair{3e8, 1e5}, std::pair{101325.0, 101325.0 + 1e-3}}) {
    const double H = T.enthalpy(p1, p2), Hq = quad_enthalpy(T, p1, p2);
    EXPECT_NEAR(H / Hq, 1.0, 1e-10) << p1 << " -> " << p2;
    // The sound speed at the wall from the enthalpy: C^2 = c_inf^2 + (n - 1) H.
    const double C2 = std::pow(T.sound_speed(p1), 2) + (T.n - 1) * H;
    EXPECT_NEAR(C2 / std::pow(T.sound_speed(p2), 2), 1.0, 1e-12) << p1 << " -> " << p2;
  }
  // A bubble's Tait liquid: B from c when tait_B_Pa = 0, as given otherwise.
  BubbleParams b;
  b.rho_kg_per_m3 = 820;
  b.c_m_per_s = 968;
  b.tait_n = 10.2;
  EXPECT_NEAR(tait_of(b).B_Pa, T.B_Pa, 1e-6);
  b.tait_B_Pa = 300e6;
  EXPECT_EQ(tait_of(b).B_Pa, 300e6);
}

TEST(Gilmore, TendsToKellerMiksisAtSmallWallMach) {
  // A gas bubble (R0 = 10 um in equilibrium at p0, with gas, vapour, tension and viscosity;
  // water-like liquid, n = 7.15) released at rest from 1.5 R0 collapses to its first minimum; at c
  // and 10 c. (A periodically driven bubble near a resonance would amplify the differences by
  // 1/damping, and the damping is itself ~1/c, which hides the orders.)
  const double R0 = 10e-6, rho = 1000.0, p0 = 1e5, sigma = 0.072;
  BubbleParams b;
  b.R0_m = R0;
  b.rho_kg_per_m3 = rho;
  b.p_g0_Pa = BubbleParams::equilibrium_gas_pressure(p0, 2e3, sigma, R0);
  b.sigma_N_per_m = sigma;
  b.mu_Pa_s = 1e-3;
  b.p_v_Pa = 2e3;
  b.kappa = 1.4;
  b.p_ref_Pa = p0;
  b.tait_n = 7.15;
  const Drive drive = [=](double) { return p0; };
  IntegrateOptions o;
  o.stepper = Stepper::rk8pd;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.t_end_s = 1e-3;
  o.stop_at_first_minimum = true;
  o.model = BubbleModel::RayleighPlesset;
  const BubbleResult rp = integrate_bubble(b, drive, 1.5 * R0, 0, o);
  ASSERT_TRUE(rp.completed) << rp.message;
  double d_km[2] = {0, 0}, d_g[2] = {0, 0}, mach[2] = {0, 0};
  const double cs[2] = {1500.0, 15000.0};
  for (int k = 0; k < 2; ++k) {
    b.c_m_per_s = cs[k];
    o.model = BubbleModel::KellerMiksis;
    const BubbleResult km = integrate_bubble(b, drive, 1.5 * R0, 0, o);
    o.model = BubbleModel::Gilmore;
    const BubbleResult g = integrate_bubble(b, drive, 1.5 * R0, 0, o);
    ASSERT_TRUE(km.completed && g.completed) << km.message << g.message;
    d_km[k] = std::abs(km.R_min_m / rp.R_min_m - 1.0);
    d_g[k] = std::abs(g.R_min_m / km.R_min_m - 1.0);
    mach[k] = g.max_wall_speed_m_per_s / cs[k];
    std::printf(
        "c = %.0f m/s: max wall Mach %.2e, R_min/R0 %.4f, |KM/RP - 1| = %.3e, "
        "|G/KM - 1| = %.3e\n",
        cs[k], mach[k], g.R_min_m / R0, d_km[k], d_g[k]);
  }
  ASSERT_LT(mach[0], 0.05);  // the small-Mach regime
  // Keller-Miksis departs from Rayleigh-Plesset to first order (10x less at 10x c) ...
  EXPECT_GT(d_km[0], 1e-3);
  EXPECT_NEAR(d_km[0] / d_km[1], 10.0, 3.0);
  // ... Gilmore from Keller-Miksis only to second order: far below, and falling ~100x.
  EXPECT_LT(d_g[0], 0.1 * d_km[0]);
  EXPECT_GT(d_g[0] / d_g[1], 50.0);
}

TEST(Gilmore, CollapseTimeTendsToRayleighAsSoundSpeedGrows) {
  // sqrt(dp/rho) = 10 m/s: ambient Mach numbers 6.7e-3, 6.7e-4, 6.7e-5.
  const double cs[3] = {1.5e3, 1.5e4, 1.5e5};
  double eg[3], ek[3], dgk[3];
  for (int k = 0; k < 3; ++k) {
    eg[k] = collapse_time(BubbleModel::Gilmore, cs[k]) - 1.0;
    ek[k] = collapse_time(BubbleModel::KellerMiksis, cs[k]) - 1.0;
    dgk[k] = std::abs(eg[k] - ek[k]);
    std::printf(
        "c = %.1e m/s: t/t_Rayleigh - 1 = %.4e (Gilmore), %.4e (Keller-Miksis), "
        "difference %.2e\n",
        cs[k], eg[k], ek[k], dgk[k]);
  }
  EXPECT_LT(std::abs(eg[2]), 1e-4);  // within 1e-4 of the Rayleigh time
  // The correction is of first order in the Mach number (10x less per decade of c) ...
  EXPECT_GT(std::abs(eg[0]), 1e-3);
  EXPECT_NEAR(eg[0] / eg[1], 10.0, 2.0);
  EXPECT_NEAR(eg[1] / eg[2], 10.0, 2.0);
  // The Gilmore - Keller-Miksis difference is of second order (~100x less per decade of c).
  EXPECT_LT(dgk[0], 0.01 * std::abs(eg[0]));
  EXPECT_GT(dgk[0] / dgk[1], 50.0);
}

namespace {
fj::Case cav_case(const std::vector<std::string>& sets) {
  const std::string toml = "[run]\nkind = \"liquid.cavitation\"\n";
  return fj::load_case_string(toml, "test.toml", sets, fj::registry().schema());
}
}  // namespace

TEST(Gilmore, TaitKeysAreCaseErrorsOutsideGilmore) {
  EXPECT_THROW(validate_bubble_keys(cav_case({"bubble.tait_exponent=7.15"})), fj::CaseError);
  EXPECT_THROW(validate_bubble_keys(cav_case({"bubble.tait_B_Pa=3e8"})), fj::CaseError);
  EXPECT_NO_THROW(validate_bubble_keys(cav_case({"bubble.model=gilmore", "bubble.tait_B_Pa=3e8"})));
  // rho c^2 / n = 820 * 968^2 / 99 = 7.8 MPa > p_r: fine; with p_r = 1e7 Pa it is not.
  EXPECT_NO_THROW(
      validate_bubble_keys(cav_case({"bubble.model=gilmore", "bubble.tait_exponent=99"})));
  EXPECT_THROW(validate_bubble_keys(cav_case({"bubble.model=gilmore", "bubble.tait_exponent=99",
                                              "cavitation.reference_pressure_Pa=1e7"})),
               fj::CaseError);
}

TEST(Gilmore, SelectedInTheCavitationRun) {
  // The paper case's nuclei to 0.3 ms (growth after the first separation at 0.18 ms, wall speeds
  // ~1 m/s): Gilmore is used (differs from Keller-Miksis) and agrees with it to second order.
  const std::vector<std::string> base = {"cavitation.end_time_s=3e-4", "bubble.nuclei_count=2",
                                         "scene.fill_height_m=0.06", "scene.drop_height_m=0.11",
                                         "bubble.include=on"};
  auto with = [&](const char* m) {
    std::vector<std::string> s = base;
    s.push_back(std::string("bubble.model=") + m);
    return simulate_cavitation(cav_case(s));
  };
  const CavitationRun km = with("keller_miksis"), g = with("gilmore");
  ASSERT_EQ(km.nuclei.size(), 2u);
  ASSERT_EQ(g.nuclei.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(g.nuclei[i].r.completed) << g.nuclei[i].r.message;
    const double d = std::abs(g.nuclei[i].r.R_max_m / km.nuclei[i].r.R_max_m - 1);
    EXPECT_GT(d, 0.0);
    EXPECT_LT(d, 1e-3);
  }
}
