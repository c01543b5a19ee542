// Verification of the free-surface time stepping (liquid/jet/jet.hpp): small-amplitude standing
// waves in the tube, eta = a J0(k r) cos(omega t) with k R = j'_{0,1} = 3.8317 (J1(kR) = 0),
// omega^2 = (g k + sigma k^3 / rho) tanh(k L) (Lamb, Hydrodynamics, sec. 257 and 267): gravity,
// surface tension with the axisymmetric curvature (both principal curvatures, the axis limit),
// the unsteady Bernoulli update and RK4 together.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gsl/gsl_sf_bessel.h>
#include <gtest/gtest.h>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

namespace {

/// Half period from the first upward zero crossing of the apex velocity (interpolated).
double half_period(const JetResult& r) {
  for (std::size_t i = 2; i < r.history.size(); ++i) {
    const auto &a = r.history[i - 1], &b = r.history[i];
    if (a.u_tip_m_per_s < 0 && b.u_tip_m_per_s >= 0)
      return a.t_s + (b.t_s - a.t_s) * (-a.u_tip_m_per_s) / (b.u_tip_m_per_s - a.u_tip_m_per_s);
  }
  return 0;
}

double run_wave(double g, double sigma, double expected_T, int n, double nu = 0,
                double periods = 0.6, JetResult* out = nullptr) {
  JetParams p;
  p.R_m = 7.1e-3;
  p.fill_height_m = 20e-3;
  p.U0_m_per_s = 0;
  p.gravity_m_per_s2 = g;
  p.sigma_N_per_m = sigma;
  p.meniscus = "flat";
  p.contact_line = "free_slip";
  p.initial_mode_amplitude_m = 0.004 * p.R_m;
  p.surface_elements = n;
  p.points_per_radian = 1;  // curvature-based refinement off (flat surface)
  p.wall_h_over_R = 0.1;
  p.cfl = 0.25;
  p.kinematic_viscosity_m2_per_s = nu;
  p.t_end_s = periods * expected_T;
  const JetResult r = run_jet(p);
  EXPECT_TRUE(r.reached) << r.stop_reason;
  if (out) *out = r;
  return 2 * half_period(r);
}

double period(double g, double sigma, double rho, double R, double L) {
  const double k = gsl_sf_bessel_zero_J1(2) / R;
  return 2 * std::numbers::pi / std::sqrt((g * k + sigma * k * k * k / rho) * std::tanh(k * L));
}

}  // namespace

TEST(JetFlow, GravityStandingWavePeriod) {
  const double T = period(9.81, 0, 820, 7.1e-3, 20e-3);
  const double T1 = run_wave(9.81, 0, T, 24);
  std::printf("gravity wave: T = %.5f s, expected %.5f s, rel err %.2e\n", T1, T, T1 / T - 1);
  EXPECT_NEAR(T1 / T, 1.0, 1e-2);
}

TEST(JetFlow, CapillaryStandingWavePeriod) {
  const double T = period(0, 20.1e-3, 820, 7.1e-3, 20e-3);
  const double T1 = run_wave(0, 20.1e-3, T, 48);
  std::printf("capillary wave: T = %.5f s, expected %.5f s, rel err %.2e\n", T1, T, T1 / T - 1);
  EXPECT_NEAR(T1 / T, 1.0, 1e-2);
}

// Viscous potential flow: the normal stress 2 mu phi_nn in the Bernoulli update turns the mode into
// a damped oscillator eta'' + 2 nu k^2 eta' + omega0^2 eta = 0 (phi_nn = k^2 phi on the flat
// surface). From rest at eta = a: eta(t) = a exp(-gamma t) (cos omega_d t + gamma/omega_d sin
// omega_d t), gamma = nu k^2, whose first minimum is -a exp(-gamma pi/omega_d) at t = pi/omega_d.
// The apex height is measured from the initial apex: z_min = -a (1 + exp(-gamma pi/omega_d)). The
// inviscid run with the same discretisation (its amplitude error ~5 % at this resolution) is the
// reference: ln((-z_min,0/a - 1) / (-z_min,nu/a - 1)) = gamma pi / omega_d.
TEST(JetFlow, CapillaryStandingWaveViscousDecay) {
  const double nu = 2e-5, R = 7.1e-3, a = 0.004 * R;
  const double T = period(0, 20.1e-3, 820, R, 20e-3);
  auto first_minimum = [&](double v) {
    JetResult r;
    run_wave(0, 20.1e-3, T, 48, v, 0.7, &r);
    double zmin = 0;
    for (const auto& h : r.history) zmin = std::min(zmin, h.z_tip_m);
    return -zmin / a - 1;
  };
  const double k = gsl_sf_bessel_zero_J1(2) / R, gamma = nu * k * k;
  const double wd = std::sqrt(std::pow(2 * std::numbers::pi / T, 2) - gamma * gamma);
  const double expected = gamma * std::numbers::pi / wd;
  const double measured = std::log(first_minimum(0) / first_minimum(nu));
  std::printf("viscous decay over pi/omega_d: %.5f, expected %.5f, rel err %.2e\n", measured,
              expected, measured / expected - 1);
  EXPECT_NEAR(measured / expected, 1.0, 2e-2);
}
