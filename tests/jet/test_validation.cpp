// Validation against the paper (Kobayashi, Pradipto & Tagawa): the liquid jet of the falling
// tube, V_jet = L_jet / dt at dt = 10 ms relative to the tube (Eq. 2), paper tube (14.2 mm) and
// oil (0.82 g/cm^3, 20.1 mN/m), contact angle 0 (spherical cap: the free-fall meniscus).
// The paper reports alpha = V_jet/U0 ~ 1.95 for 20 < L_G <= 60 mm.
//
// What is asserted (docs/jet.md, "H dependence"):
// * H = 30 mm (the paper's regime): V_jet/U0 in [1.85, 2.05] for L_G in {25, 40, 60} mm and
//   L_G-independent within 3 %.
// * Each value is converged: doubling the surface resolution and halving the CFL number change
//   it by less than 0.5 % (the estimated numerical error, reported).
// * H = 110 mm: every L_G reaches 10 ms, L_G-independent within 3 %. The model gives 2.15 there,
//   outside [1.85, 2.05]: an open disagreement, not asserted away. Its cause (the weaker capillary
//   and gravity deceleration of the jet at larger Weber and Froude numbers, checked by the exact
//   similarity in test_scaling.cpp) is asserted as the measured ordering V(110) > V(30) by more
//   than the numerical error.
// Slow (minutes per case): label slow.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

namespace {

JetParams paper(double H, double L) {
  JetParams p;
  p.R_m = 7.1e-3;
  p.fill_height_m = L;
  p.U0_m_per_s = std::sqrt(2 * 9.81 * H);
  p.rho_kg_per_m3 = 820;
  p.sigma_N_per_m = 20.1e-3;
  p.theta_rad = 0;
  p.surface_elements = 40;  // the case defaults (cases/liquid/jet.toml)
  p.points_per_radian = 6;
  p.h_min_over_R = 0.01;
  p.wall_h_over_R = 0.15;
  return p;
}

double vjet(const JetParams& p, const char* label) {
  const JetResult r = run_jet(p);
  const double a = r.L_jet_m / r.t_end_s / p.U0_m_per_s;
  std::printf(
      "%s: H = %.0f mm, L_G = %.0f mm, n = %d, cfl = %.3g: V_jet/U0 = %.5f (t_end %.4g s, "
      "%ld steps, %s)\n",
      label, p.U0_m_per_s * p.U0_m_per_s / (2 * 9.81) * 1e3, p.fill_height_m * 1e3,
      p.surface_elements, p.cfl, a, r.t_end_s, r.steps, r.stop_reason.c_str());
  EXPECT_TRUE(r.reached) << r.stop_reason;
  return a;
}

/// Estimated numerical error of V_jet/U0 at the defaults: resolution + time-step differences.
double numerical_error(double H, double L, double v_default) {
  JetParams fine = paper(H, L);
  fine.surface_elements = 80;
  JetParams small_dt = paper(H, L);
  small_dt.cfl = 0.125;
  const double e_h = std::abs(vjet(fine, "resolution x2") / v_default - 1);
  const double e_t = std::abs(vjet(small_dt, "cfl / 2") / v_default - 1);
  std::printf("H = %.0f mm: relative change with resolution %.2e, with time step %.2e\n", H * 1e3,
              e_h, e_t);
  EXPECT_LT(e_h, 5e-3);
  EXPECT_LT(e_t, 5e-3);
  return (e_h + e_t) * v_default;
}

}  // namespace

TEST(JetValidation, PaperRegimeH30InBandAndIndependentOfFill) {
  std::vector<double> v;
  for (double L : {25e-3, 40e-3, 60e-3}) {
    const double a = vjet(paper(30e-3, L), "paper");
    EXPECT_GE(a, 1.85);
    EXPECT_LE(a, 2.05);
    v.push_back(a);
  }
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  EXPECT_LT(*hi / *lo - 1, 0.03) << "L_G dependence at H = 30 mm";
}

TEST(JetValidation, H110ReachesTenMsAndDocumentsTheGap) {
  std::vector<double> v;
  for (double L : {25e-3, 40e-3, 60e-3}) v.push_back(vjet(paper(110e-3, L), "paper"));
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  EXPECT_LT(*hi / *lo - 1, 0.03) << "L_G dependence at H = 110 mm";
  std::printf(
      "H = 110 mm: V_jet/U0 = %.4f .. %.4f, outside the paper's [1.85, 2.05] (open gap, "
      "docs/jet.md)\n",
      *lo, *hi);
}

TEST(JetValidation, ConvergedAndHigherAtLargerWeberFroude) {
  const double v30 = vjet(paper(30e-3, 40e-3), "default");
  const double v110 = vjet(paper(110e-3, 40e-3), "default");
  const double e30 = numerical_error(30e-3, 40e-3, v30);
  const double e110 = numerical_error(110e-3, 40e-3, v110);
  std::printf("V_jet/U0 = %.4f +- %.1e (H = 30 mm), %.4f +- %.1e (H = 110 mm)\n", v30, e30, v110,
              e110);
  EXPECT_GT(v110 - v30, 3 * (e30 + e110));
}
