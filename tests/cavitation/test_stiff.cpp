// Stiff and extreme bubble problems: each finishes within a bounded step count or stops with a
// clear message (never a silent NaN). Steps, rejected steps and wall time are printed and recorded
// as test properties (timing is not asserted).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "liquid/cavitation/bubble.hpp"

using namespace fj::liquid::cavitation;

namespace {
void report(const char* what, const BubbleResult& r, Stepper s) {
  std::cout << "[stiff] " << what << " " << to_string(s) << ": completed " << r.completed
            << ", steps " << r.steps << ", rejected " << r.failed_steps << ", rhs "
            << r.rhs_evaluations << ", wall " << r.wall_time_s << " s"
            << (r.message.empty() ? "" : ", " + r.message) << "\n";
  ::testing::Test::RecordProperty(std::string(what) + "_" + to_string(s) + "_steps",
                                  static_cast<int>(r.steps));
}
}  // namespace

TEST(Stiff, ViolentCollapseBelowFivePercentAboveHundredMetresPerSecond) {
  // 1 mm air bubble in water at 1 bar with only 100 Pa of gas: Keller-Miksis, water properties.
  BubbleParams b;
  b.R0_m = 1e-3;
  b.rho_kg_per_m3 = 998;
  b.mu_Pa_s = 1e-3;
  b.sigma_N_per_m = 0.072;
  b.p_v_Pa = 2.3e3;
  b.c_m_per_s = 1480;
  b.kappa = 1.4;
  b.p_g0_Pa = 100;
  for (Stepper s : {Stepper::msbdf, Stepper::rk4imp, Stepper::rkf45, Stepper::rk8pd}) {
    IntegrateOptions o;
    o.model = BubbleModel::KellerMiksis;
    o.stepper = s;
    o.rtol = 1e-9;
    o.atol = 1e-12;
    o.t_end_s = 1e-3;
    o.max_steps = 200000;
    o.stop_at_first_minimum = true;
    const BubbleResult r = integrate_bubble(
        b, [](double) { return 1e5; }, b.R0_m, 0, o);
    report("collapse", r, s);
    ASSERT_TRUE(r.completed) << r.message;
    EXPECT_LT(r.R_min_m / b.R0_m, 0.05);
    EXPECT_GT(r.max_wall_speed_m_per_s, 100.0);
    EXPECT_LT(r.steps, o.max_steps);
    EXPECT_TRUE(std::isfinite(r.R_min_m));
  }
}

TEST(Stiff, VeryStrongTensionGrowsAtTheRayleighSpeed) {
  // 1 um nucleus under -10 MPa: inertial growth at R' -> sqrt(2 (p_v - p_inf) / (3 rho)).
  BubbleParams b;
  b.R0_m = 1e-6;
  b.rho_kg_per_m3 = 820;
  b.mu_Pa_s = 8.2e-3;
  b.sigma_N_per_m = 0.0201;
  b.p_v_Pa = 100;
  b.p_g0_Pa = BubbleParams::equilibrium_gas_pressure(101325, 100, 0.0201, 1e-6);
  const double p = -10e6;
  for (Stepper s : {Stepper::msbdf, Stepper::rkf45}) {
    IntegrateOptions o;
    o.stepper = s;
    o.t_end_s = 20e-6;
    o.max_steps = 200000;
    const BubbleResult r = integrate_bubble(
        b, [p](double) { return p; }, b.R0_m, 0, o);
    report("tension", r, s);
    ASSERT_TRUE(r.completed) << r.message;
    const double v_inf = std::sqrt(2 * (b.p_v_Pa - p) / (3 * b.rho_kg_per_m3));
    // Remaining terms at the end: 2 sigma/R, 4 mu R'/R and gas are < 1e-3 of |p|.
    EXPECT_NEAR(r.V_final_m_per_s / v_inf, 1.0, 2e-3);
  }
}

TEST(Stiff, TenthOfAMicronNucleusInTheOil) {
  // 0.1 um nucleus in 10 cSt oil: viscous relaxation rate 4 mu/(rho R0^2) ~ 4e9 1/s against a
  // 50 us tension pulse: stiff. The implicit stepper finishes in few steps; the explicit one either
  // finishes or stops at its step limit with that message.
  BubbleParams b;
  b.R0_m = 1e-7;
  b.rho_kg_per_m3 = 820;
  b.mu_Pa_s = 8.2e-3;
  b.sigma_N_per_m = 0.0201;
  b.p_v_Pa = 100;
  b.c_m_per_s = 968;
  b.p_g0_Pa = BubbleParams::equilibrium_gas_pressure(101325, 100, 0.0201, 1e-7);
  const Drive d = [](double t) {
    return t < 50e-6 ? 101325 - 3e5 * std::sin(3.14159265358979 * t / 50e-6) : 101325.0;
  };
  for (Stepper s : {Stepper::msbdf, Stepper::bsimp, Stepper::rkf45}) {
    IntegrateOptions o;
    o.model = BubbleModel::KellerMiksis;
    o.stepper = s;
    o.t_end_s = 100e-6;
    o.max_steps = 50000;
    const BubbleResult r = integrate_bubble(b, d, b.R0_m, 0, o);
    report("nucleus_0.1um", r, s);
    if (is_implicit(s)) {
      ASSERT_TRUE(r.completed) << r.message;
      EXPECT_LT(r.steps, 5000);
      // The pulse's minimum, 101325 - 3e5 Pa, is below the nucleus' Blake threshold: it grows.
      const Blake bl = blake_threshold(b.R0_m, 101325, b.p_v_Pa, b.sigma_N_per_m);
      ASSERT_LT(101325 - 3e5, bl.critical_pressure_Pa);
      EXPECT_GT(r.R_max_m, 10 * bl.critical_radius_m);
    } else if (!r.completed) {
      EXPECT_NE(r.message.find("step limit"), std::string::npos) << r.message;
    }
  }
}
