// Verification of the time-dependent forcing of the jet solver (liquid/jet/jet.hpp):
// * tube deceleration a(t) as a half-sine pulse of duration tau whose integral is U0: as
//   tau -> 0 the run tends to the impulsive one (phi = -U0 z at t = 0+); the difference is O(tau)
//   (the meniscus moves ~U0 tau/2 during the pulse), checked at tau = 10, 20, 40 us;
// * uniform bottom piston w_b = U0 from t = 0 with no tube deceleration: by Galilean invariance
//   (the piston frame is the tube frame of the impulsive stop) the tip moves like the impulsive
//   run plus U0 t, so V_jet/U0 = V_jet/U0(impulse) + 1 (the column-length effect is
//   exp(-3.83 L_G/R) ~ 1e-9 here).
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

namespace {

JetParams base() {
  JetParams p;
  p.R_m = 7.1e-3;
  p.fill_height_m = 40e-3;
  p.U0_m_per_s = std::sqrt(2 * 9.81 * 30e-3);
  p.surface_elements = 24;
  p.wall_h_over_R = 0.2;
  p.t_end_s = 2e-3;
  return p;
}

double vjet(const JetParams& p) {
  const JetResult r = run_jet(p);
  EXPECT_TRUE(r.reached) << r.stop_reason;
  return r.L_jet_m / r.t_end_s / p.U0_m_per_s;
}

}  // namespace

TEST(JetForcing, ShortPulseTendsToTheImpulse) {
  const double v0 = vjet(base());
  double d[3];
  const double taus[3] = {10e-6, 20e-6, 40e-6};
  for (int k = 0; k < 3; ++k) {
    JetParams p = base();
    const double tau = taus[k], U0 = p.U0_m_per_s;
    p.tube_acceleration = [tau, U0](double t) {
      return t >= 0 && t <= tau
                 ? 0.5 * std::numbers::pi * U0 / tau * std::sin(std::numbers::pi * t / tau)
                 : 0.0;
    };
    p.forcing_end_s = tau;
    p.forcing_dt_max_s = tau / 40;
    const double v = vjet(p);
    d[k] = v - v0;
    std::printf("tau = %.0f us: V_jet/U0 = %.6f, impulse %.6f, difference %.3e\n", tau * 1e6, v, v0,
                d[k]);
  }
  EXPECT_LT(std::abs(d[0]), 3 * taus[0] / base().t_end_s);  // the meniscus lag ~ tau / t_end
  EXPECT_NEAR(d[1] / d[0], 2.0, 0.3);                       // first order in tau
  EXPECT_NEAR(d[2] / d[1], 2.0, 0.3);
}

TEST(JetForcing, BottomPistonIsTheImpulseInAMovingFrame) {
  // The piston column grows by U0 t while the impulsive one does not, so the wall is discretised
  // differently: the agreement is limited by the spatial error of this coarse mesh (n = 24,
  // wall 0.2 R; ~2e-4, cf. the resolution table in docs/jet.md), not by the time step.
  const double v0 = vjet(base());
  JetParams p = base();
  const double U0 = p.U0_m_per_s;
  p.tube_acceleration = [](double) { return 0.0; };
  p.bottom_velocity = [U0](double) { return U0; };
  const double v = vjet(p);
  std::printf("piston: V_jet/U0 = %.7f, impulse + 1 = %.7f\n", v, v0 + 1);
  EXPECT_NEAR(v, v0 + 1, 5e-4);
  EXPECT_GT(std::abs(v - v0), 0.9);  // the piston does act
}
