// Verification of the dimensionless structure of the jet solver (liquid/jet/jet.hpp): in units
// of R and R/U0, the inviscid jet depends only on the Weber number rho U0^2 R / sigma, the
// Froude number U0^2 / (g R) and the dimensionless time U0 t / R. A run at H = 110 mm with
// sigma and g scaled by U0'^2/U0^2 = 110/30 and the time scaled by U0/U0' must reproduce the
// H = 30 mm run exactly (same steps, z_tip/R and u_tip/U0 to round-off). This is the check
// behind the H-dependence analysis of V_jet/U0 in docs/jet.md.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

TEST(JetScaling, WeberFroudeSimilarityIsExact) {
  JetParams a;
  a.R_m = 7.1e-3;
  a.fill_height_m = 40e-3;
  a.U0_m_per_s = std::sqrt(2 * 9.81 * 30e-3);
  a.surface_elements = 24;
  a.wall_h_over_R = 0.2;
  a.t_end_s = 2e-3;
  JetParams b = a;
  const double s2 = 110.0 / 30.0;  // (U0'/U0)^2
  b.U0_m_per_s = a.U0_m_per_s * std::sqrt(s2);
  b.sigma_N_per_m = a.sigma_N_per_m * s2;
  b.gravity_m_per_s2 = a.gravity_m_per_s2 * s2;
  b.t_end_s = a.t_end_s / std::sqrt(s2);
  const JetResult ra = run_jet(a), rb = run_jet(b);
  ASSERT_TRUE(ra.reached) << ra.stop_reason;
  ASSERT_TRUE(rb.reached) << rb.stop_reason;
  EXPECT_EQ(ra.steps, rb.steps);
  const double va = ra.L_jet_m / ra.t_end_s / a.U0_m_per_s;
  const double vb = rb.L_jet_m / rb.t_end_s / b.U0_m_per_s;
  std::printf("V_jet/U0 = %.12f (H = 30 mm) and %.12f (H = 110 mm, scaled sigma, g, t)\n", va, vb);
  EXPECT_NEAR(vb / va, 1.0, 1e-9);
  ASSERT_EQ(ra.history.size(), rb.history.size());
  for (std::size_t i = 0; i < ra.history.size(); ++i)
    EXPECT_NEAR(rb.history[i].u_tip_m_per_s / b.U0_m_per_s,
                ra.history[i].u_tip_m_per_s / a.U0_m_per_s, 1e-9);
}
