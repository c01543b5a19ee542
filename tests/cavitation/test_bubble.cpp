// Verification of the bubble models (liquid/cavitation/bubble.hpp) against closed forms:
// Rayleigh collapse time, energy integral of an undamped gas bubble, Minnaert frequency,
// Keller-Miksis -> Rayleigh-Plesset as c -> infinity, and the Blake threshold.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liquid/cavitation/bubble.hpp"

using namespace fj::liquid::cavitation;

namespace {

BubbleParams inviscid(double R0, double rho, double pg0) {
  BubbleParams b;
  b.R0_m = R0;
  b.rho_kg_per_m3 = rho;
  b.p_g0_Pa = pg0;
  return b;
}

Drive constant(double p) {
  return [p](double) { return p; };
}

}  // namespace

TEST(RayleighCollapse, ConstantFromBetaFunctionMatchesQuadrature) {
  // sqrt(3/2) * int_0^1 x^(3/2) / sqrt(1 - x^3) dx, by adaptive quadrature with the singularity.
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  gsl_function F;
  F.function = [](double x, void*) { return std::pow(x, 1.5) / std::sqrt(1.0 - x * x * x); };
  F.params = nullptr;
  double I = 0, err = 0;
  gsl_integration_qags(&F, 0.0, 1.0, 1e-14, 1e-13, 1000, w, &I, &err);
  gsl_integration_workspace_free(w);
  EXPECT_NEAR(rayleigh_constant(), std::sqrt(1.5) * I, 1e-10);
  EXPECT_NEAR(rayleigh_constant(), 0.9147, 1e-4);  // the textbook rounding
}

class RayleighCollapseStepper : public ::testing::TestWithParam<Stepper> {};

TEST_P(RayleighCollapseStepper, EmptyCavityCollapseTime) {
  const double R0 = 1e-3, rho = 1000.0, dp = 1e5;
  BubbleParams b = inviscid(R0, rho, 0.0);  // empty cavity: no gas, no vapour, no tension
  IntegrateOptions o;
  o.stepper = GetParam();
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.t_end_s = 1.0;
  o.stop_radius_m = 1e-3 * R0;
  const BubbleResult r = integrate_bubble(b, constant(dp), R0, 0.0, o);
  ASSERT_TRUE(r.completed) << r.message;
  // Remaining time from R_s to 0 with |R'| = sqrt(2 dp/(3 rho) (R0^3/R^3 - 1)) ~ its R << R0 form.
  const double Rs = o.stop_radius_m;
  const double tail = std::sqrt(1.5 * rho / dp) * 0.4 * std::pow(Rs, 2.5) / std::pow(R0, 1.5);
  const double tc = rayleigh_collapse_time(R0, rho, dp);
  EXPECT_NEAR((r.t_final_s + tail) / tc, 1.0, 1e-4);
  // The wall speed at R_s follows the energy integral.
  const double v = std::sqrt(2 * dp / (3 * rho) * (std::pow(R0 / Rs, 3) - 1));
  EXPECT_NEAR(std::abs(r.V_final_m_per_s) / v, 1.0, 1e-4);
  RecordProperty("steps", static_cast<int>(r.steps));
}

INSTANTIATE_TEST_SUITE_P(Steppers, RayleighCollapseStepper,
                         ::testing::Values(Stepper::msbdf, Stepper::rk8pd, Stepper::rkf45));

TEST(GasBubble, MinimumRadiusMatchesEnergyIntegral) {
  // Undamped gas bubble released at rest from R_i with gas pressure p_gi < p0: the first minimum
  // solves int_{Rm}^{Ri} (p_g(R) - p0) R^2 dR = 0 with p_g = p_gi (Ri/R)^(3 kappa).
  const double Ri = 1e-3, rho = 1000.0, p0 = 1e5, pgi = 2e3, kappa = 1.4;
  BubbleParams b = inviscid(Ri, rho, pgi);
  b.kappa = kappa;
  struct P {
    double Ri, p0, pgi, k;
  } par{Ri, p0, pgi, kappa};
  gsl_function F;
  F.params = &par;
  F.function = [](double Rm, void* v) {
    const P& q = *static_cast<P*>(v);
    const double e = 3 - 3 * q.k;
    const double gas = q.pgi * std::pow(q.Ri, 3 * q.k) * (std::pow(q.Ri, e) - std::pow(Rm, e)) / e;
    return gas - q.p0 * (std::pow(q.Ri, 3) - std::pow(Rm, 3)) / 3;
  };
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, 1e-4 * Ri, 0.999 * Ri);
  double Rm = 0;
  for (int i = 0; i < 200; ++i) {
    gsl_root_fsolver_iterate(s);
    Rm = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0,
                               1e-14) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(s);
  for (Stepper st : {Stepper::msbdf, Stepper::rk8pd}) {
    IntegrateOptions o;
    o.stepper = st;
    o.rtol = 1e-11;
    o.atol = 1e-13;
    o.t_end_s = 1e-3;
    const BubbleResult r = integrate_bubble(b, constant(p0), Ri, 0.0, o);
    ASSERT_TRUE(r.completed) << r.message;
    ASSERT_GE(r.minima_R_m.size(), 2u);
    EXPECT_NEAR(r.minima_R_m[0] / Rm, 1.0, 1e-6) << to_string(st);
    EXPECT_NEAR(r.minima_R_m[1] / Rm, 1.0, 1e-6) << to_string(st);  // undamped: repeats
    EXPECT_NEAR(r.R_max_m / Ri, 1.0, 1e-7) << to_string(st);        // returns to R_i
  }
}

TEST(GasBubble, SmallAmplitudePeriodIsMinnaert) {
  const double R0 = 100e-6, rho = 1000.0, p0 = 1e5, sigma = 0.072;
  BubbleParams b = inviscid(R0, rho, BubbleParams::equilibrium_gas_pressure(p0, 0, sigma, R0));
  b.kappa = 1.4;
  b.sigma_N_per_m = sigma;
  const double T0 = 2 * std::numbers::pi / minnaert_omega(b);
  IntegrateOptions o;
  o.stepper = Stepper::msbdf;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.t_end_s = 10.5 * T0;
  const BubbleResult r = integrate_bubble(b, constant(p0), R0 * (1 + 1e-4), 0.0, o);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_GE(r.minima_t_s.size(), 10u);
  const std::size_t n = r.minima_t_s.size();
  const double T = (r.minima_t_s[n - 1] - r.minima_t_s[0]) / static_cast<double>(n - 1);
  EXPECT_NEAR(T / T0, 1.0, 1e-4);
  // Without surface tension the textbook Minnaert value sqrt(3 kappa p0 / rho) / R0.
  BubbleParams b0 = inviscid(R0, rho, p0);
  b0.kappa = 1.4;
  EXPECT_NEAR(minnaert_omega(b0), std::sqrt(3 * 1.4 * p0 / rho) / R0, 1e-9 * minnaert_omega(b0));
}

TEST(KellerMiksis, TendsToRayleighPlessetAsSoundSpeedGrows) {
  const double R0 = 10e-6, rho = 1000.0, p0 = 1e5, sigma = 0.072;
  BubbleParams b = inviscid(R0, rho, BubbleParams::equilibrium_gas_pressure(p0, 2e3, sigma, R0));
  b.sigma_N_per_m = sigma;
  b.mu_Pa_s = 1e-3;
  b.p_v_Pa = 2e3;
  b.kappa = 1.4;
  const double w = 0.5 * minnaert_omega(b);
  const Drive drive = [=](double t) { return p0 * (1 - 0.3 * std::sin(w * t)); };
  IntegrateOptions o;
  o.stepper = Stepper::rk8pd;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.t_end_s = 5 * 2 * std::numbers::pi / w;
  o.model = BubbleModel::RayleighPlesset;
  const BubbleResult rp = integrate_bubble(b, drive, R0, 0, o);
  o.model = BubbleModel::KellerMiksis;
  b.c_m_per_s = 1e10;
  const BubbleResult km_inf = integrate_bubble(b, drive, R0, 0, o);
  b.c_m_per_s = 1500;
  const BubbleResult km_water = integrate_bubble(b, drive, R0, 0, o);
  ASSERT_TRUE(rp.completed && km_inf.completed && km_water.completed);
  EXPECT_NEAR(km_inf.R_max_m / rp.R_max_m, 1.0, 1e-6);
  EXPECT_NEAR(km_inf.R_final_m / rp.R_final_m, 1.0, 1e-6);
  // and at c = 1500 m/s the radiation damping is visible (the comparison can fail).
  EXPECT_GT(std::abs(km_water.R_max_m / rp.R_max_m - 1.0), 1e-3);
}

TEST(Blake, ThresholdIsTheMinimumOfTheEquilibriumCurve) {
  const double R0 = 1e-6, p0 = 1e5, pv = 2.3e3, sigma = 0.072;
  const double pg0 = BubbleParams::equilibrium_gas_pressure(p0, pv, sigma, R0);
  struct P {
    double R0, pv, pg0, s;
  } par{R0, pv, pg0, sigma};
  gsl_function F;
  F.params = &par;
  F.function = [](double R, void* v) {  // static equilibrium p_inf(R), isothermal gas
    const P& q = *static_cast<P*>(v);
    return q.pv + q.pg0 * std::pow(q.R0 / R, 3) - 2 * q.s / R;
  };
  gsl_min_fminimizer* m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  gsl_min_fminimizer_set(m, &F, 2 * R0, R0, 100 * R0);
  for (int i = 0; i < 200; ++i) {
    gsl_min_fminimizer_iterate(m);
    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m), 1e-16,
                              1e-12) == GSL_SUCCESS)
      break;
  }
  const Blake bl = blake_threshold(R0, p0, pv, sigma);
  EXPECT_NEAR(gsl_min_fminimizer_x_minimum(m) / bl.critical_radius_m, 1.0, 1e-6);
  EXPECT_NEAR(gsl_min_fminimizer_f_minimum(m) / bl.critical_pressure_Pa, 1.0, 1e-10);
  gsl_min_fminimizer_free(m);
}

TEST(Blake, QuasiStaticTensionBelowThresholdGrowsAboveStaysBounded) {
  const double R0 = 1e-6, rho = 1000.0, p0 = 1e5, sigma = 0.072;
  const Blake bl = blake_threshold(R0, p0, 0.0, sigma);
  BubbleParams b = inviscid(R0, rho, BubbleParams::equilibrium_gas_pressure(p0, 0, sigma, R0));
  b.sigma_N_per_m = sigma;
  b.mu_Pa_s = 5e-3;  // damps the ramp's oscillations
  const double ramp = 50e-6;
  for (double f : {0.97, 1.03}) {
    const double target = f * bl.critical_pressure_Pa;  // 0.97: less tension than p_c
    const Drive d = [=](double t) { return t < ramp ? p0 + (target - p0) * t / ramp : target; };
    IntegrateOptions o;
    o.t_end_s = 2 * ramp;
    o.stop_radius_m = 0;
    const BubbleResult r = integrate_bubble(b, d, R0, 0, o);
    ASSERT_TRUE(r.completed) << r.message;
    if (f < 1) {
      EXPECT_LT(r.R_max_m, bl.critical_radius_m);
    } else {
      EXPECT_GT(r.R_max_m, 10 * bl.critical_radius_m);
    }
  }
}
