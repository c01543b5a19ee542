// Verification of the Cox-Voinov contact line (jet.contact_line = "cox_voinov",
// liquid/jet/jet.hpp): the speed law against its closed form (Voinov 1976; Cox 1986), and a
// meniscus pushed up the tube at a steady speed w, which in potential flow translates rigidly with
// a free-slip line and with the Cox-Voinov line settles at the advancing angle theta_d^3 =
// theta_e^3 + 9 Ca ln(L/lambda), Ca = mu w / sigma (the steady advancing meniscus of a capillary
// tube, Hoffman 1975).
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gsl/gsl_sf_bessel.h>
#include <gtest/gtest.h>

#include "liquid/jet/bem.hpp"
#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

namespace {

constexpr double kPi = std::numbers::pi;

struct Track {
  std::vector<double> t, z_cl, theta, h;
};

/// A theta_e = 30 deg spherical-cap meniscus in a 1 mm tube, no gravity, moving up with the
/// liquid at the uniform speed w [m/s] for t_end [s]: the impulsive start phi = -U0 (z - z_apex)
/// with U0 = -w is the uniform motion phi = w z + const, which the bottom piston w keeps up
/// (phi' = phi - w z is constant). The viscous normal stress (10 cSt) damps the capillary
/// oscillations the Cox-Voinov line excites.
Track push_meniscus(const std::string& contact_line, double w, double t_end, JetResult* out) {
  JetParams p;
  p.R_m = 1e-3;
  p.fill_height_m = 5e-3;
  p.U0_m_per_s = -w;
  p.kinematic_viscosity_m2_per_s = 10e-6;
  p.gravity_m_per_s2 = 0;
  p.sigma_N_per_m = 20.1e-3;
  p.rho_kg_per_m3 = 820;
  p.dynamic_viscosity_Pa_s = 820 * 10e-6;
  p.slip_length_m = 1e-9;
  p.theta_rad = 30 * kPi / 180;
  p.contact_line = contact_line;
  p.surface_elements = 16;
  p.points_per_radian = 4;
  p.h_min_over_R = 0.04;
  p.wall_h_over_R = 0.2;
  p.t_end_s = t_end;
  p.bottom_velocity = [w](double) { return w; };
  Track tr;
  const Snapshot snap = [&](double t, const Curve& c, const std::vector<double>&,
                            const std::vector<double>&, const std::vector<double>&,
                            const std::vector<double>&) {
    const std::size_t n = c.size();
    const double dr = c.r[n - 2] - c.r[n - 1], dz = c.z[n - 2] - c.z[n - 1];
    tr.t.push_back(t);
    tr.z_cl.push_back(c.z[n - 1]);
    tr.theta.push_back(std::acos(-dz / std::hypot(dr, dz)));
    tr.h.push_back(std::hypot(dr, dz));
  };
  *out = run_jet(p, t_end / 40, snap);
  return tr;
}

}  // namespace

TEST(JetContactLine, CoxVoinovSpeedClosedForm) {
  // sigma (theta^3 - theta_e^3) / (9 mu ln(L / lambda)) for the paper's oil at 90 deg, L = 35 um.
  const double sigma = 20.1e-3, mu = 8.2e-3, L = 35e-6, lambda = 1e-9;
  const double expect = sigma * (kPi * kPi * kPi / 8) / (9 * mu * std::log(35e3));
  EXPECT_NEAR(cox_voinov_speed_m_per_s(kPi / 2, 0, sigma, mu, L, lambda), expect, 1e-12);
  EXPECT_NEAR(expect, 0.10089, 1e-5);  // 0.10 m/s: Ca = 0.041
  // theta^3 - theta_e^3: 60 deg against 30 deg
  const double d3 = std::pow(kPi / 3, 3) - std::pow(kPi / 6, 3);
  EXPECT_NEAR(cox_voinov_speed_m_per_s(kPi / 3, kPi / 6, sigma, mu, L, lambda),
              sigma * d3 / (9 * mu * std::log(L / lambda)), 1e-12);
  EXPECT_EQ(cox_voinov_speed_m_per_s(kPi / 6, kPi / 6, sigma, mu, L, lambda), 0.0);
  EXPECT_EQ(cox_voinov_speed_m_per_s(0.1, kPi / 6, sigma, mu, L, lambda), 0.0);
  EXPECT_THROW(cox_voinov_speed_m_per_s(1, 0, sigma, 0, L, lambda), std::invalid_argument);
  EXPECT_THROW(cox_voinov_speed_m_per_s(1, 0, sigma, mu, 1e-9, lambda), std::invalid_argument);
}

TEST(JetContactLine, PushedMeniscusTranslatesWithFreeSlip) {
  JetResult r;
  const double w = 0.05, T = 10e-3;
  const Track tr = push_meniscus("free_slip", w, T, &r);
  ASSERT_TRUE(r.reached) << r.stop_reason;
  EXPECT_NEAR(tr.z_cl.back() - tr.z_cl.front(), w * T, 1e-3 * w * T);
  // the chord angle of the contact-line element (32.3 deg on the 30 deg cap) is kept
  EXPECT_NEAR(tr.theta.back(), tr.theta.front(), 0.1 * kPi / 180);
}

TEST(JetContactLine, PushedMeniscusSettlesAtTheCoxVoinovAngle) {
  JetResult r;
  const double w = 0.01, T = 40e-3;  // Ca = 4.1e-3: theta_d = 47 deg
  const Track tr = push_meniscus("cox_voinov", w, T, &r);
  ASSERT_TRUE(r.reached) << r.stop_reason;
  const std::size_t n = tr.t.size();
  ASSERT_GE(n, 10u);
  // The line starts at rest (theta = theta_e) and lags behind the liquid ...
  EXPECT_LT(tr.z_cl.back() - tr.z_cl.front(), 0.9 * w * T);
  // ... until it advances at w with the Cox-Voinov angle of its element (L = h / 2); the
  // free-slip line keeps the initial 32 deg.
  const double rate = (tr.z_cl[n - 1] - tr.z_cl[n - 5]) / (tr.t[n - 1] - tr.t[n - 5]);
  EXPECT_NEAR(rate, w, 0.03 * w);
  const double Ca = 820 * 10e-6 * w / 20.1e-3;
  const double theta_d =
      std::cbrt(std::pow(kPi / 6, 3) + 9 * Ca * std::log(0.5 * tr.h[n - 1] / 1e-9));
  EXPECT_NEAR(tr.theta.back(), theta_d, 0.5 * kPi / 180)
      << "theta = " << tr.theta.back() * 180 / kPi << " deg, Cox-Voinov " << theta_d * 180 / kPi;
}

TEST(JetContactLine, WallSideVelocityConverges) {
  // phi = J0(k r) cosh(k z), J1(k R) = 0 (no wall flux), flat surface at z = L: dphi/dz at the
  // contact line (R, L) = k J0(k R) sinh(k L), from the wall side against the corner node's flux.
  const double R = 7.1e-3, L = 20e-3, k = gsl_sf_bessel_zero_J1(2) / R;
  const double exact = k * gsl_sf_bessel_J0(k * R) * std::sinh(k * L);
  double e_wall[3], e_corner[3];
  const int ns[3] = {16, 32, 64};
  for (int m = 0; m < 3; ++m) {
    const Curve c = flat_meniscus(R, L, ns[m]);
    BemProblem p;
    p.R = R;
    for (std::size_t i = 0; i < c.size(); ++i) {
      p.surface.push_back({c.r[i], c.z[i]});
      p.phi_s.push_back(gsl_sf_bessel_J0(k * c.r[i]) * std::cosh(k * c.z[i]));
    }
    p.wall_nodes = static_cast<int>(std::lround(ns[m] * L / R));  // spacing ~ the surface's
    const BemSolution s = solve(p);
    e_wall[m] = std::abs(wall_derivative_at_contact_line(s) / exact - 1);
    e_corner[m] = std::abs(s.q_s[s.n_surface - 1] / exact - 1);
  }
  // Both converge at first order or better over 16 -> 64 elements (relative errors 2.2e-2,
  // 4.9e-4, 3.9e-3 from the wall side, 3.0e-2, 1.3e-2, 6.0e-3 for the corner flux); the wall
  // side is the smaller at n = 64.
  for (const double* e : {e_wall, e_corner})
    EXPECT_LT(e[2], 0.25 * e[0]) << e[0] << " " << e[1] << " " << e[2];
  EXPECT_LT(e_wall[2], 5e-3);
  EXPECT_LT(e_wall[2], e_corner[2]);
}
