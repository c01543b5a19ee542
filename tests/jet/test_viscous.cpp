// The viscous normal stress (viscous potential flow, jet.hpp kinematic_viscosity_m2_per_s) on the
// paper's impulsive jet (H = 30 mm, L_G = 40 mm, case defaults of cases/liquid/jet.toml): the
// shift of V_jet/U0 it causes is converged in resolution (the same at 2x: elements and points per
// radian x 2, spacings and CFL / 2) and it acts (more than 1 %). docs/jet.md, "Viscous normal
// stress". Slow (minutes at 2x): label slow.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

namespace {

JetParams paper(double f, double nu) {
  JetParams p;
  p.R_m = 7.1e-3;
  p.fill_height_m = 40e-3;
  p.U0_m_per_s = std::sqrt(2 * 9.81 * 30e-3);
  p.rho_kg_per_m3 = 820;
  p.sigma_N_per_m = 20.1e-3;
  p.kinematic_viscosity_m2_per_s = nu;
  p.surface_elements = static_cast<int>(std::lround(40 * f));
  p.points_per_radian = 6 * f;
  p.h_min_over_R = 0.01 / f;
  p.wall_h_over_R = 0.15 / f;
  p.wall_far_h_over_R = 1.0 / f;
  p.cfl = 0.25 / f;
  return p;
}

double vjet(const JetParams& p) {
  const JetResult r = run_jet(p);
  EXPECT_TRUE(r.reached) << r.stop_reason;
  return r.L_jet_m / r.t_end_s / p.U0_m_per_s;
}

}  // namespace

TEST(JetViscous, NormalStressShiftIsConvergedInResolution) {
  double shift[2];
  for (int k = 0; k < 2; ++k) {
    const double f = k == 0 ? 1.0 : 2.0;
    const double v0 = vjet(paper(f, 0)), v1 = vjet(paper(f, 10e-6));
    shift[k] = v1 - v0;
    std::printf("resolution x%.0f: inviscid %.5f, viscous normal stress %.5f, shift %.5f\n", f, v0,
                v1, shift[k]);
  }
  EXPECT_LT(shift[0], -0.01 * 1.98);  // it acts: the extensional stress slows the jet
  EXPECT_NEAR(shift[1] / shift[0], 1.0, 0.05);
}
