// Stability matrix of the jet solver (docs/jet.md): U0 = 3 m/s, surface tension zero
// and strong (Bond 0.01), weak (Bond 100), contact angle 80 deg, a very shallow (L_G = 7.5 mm,
// meniscus depth 7.1 mm) and a very deep (200 mm) column, paper tube and oil otherwise, 10 ms,
// case defaults. Each must either reach the measurement time or stop with one of the documented
// stop reasons (docs/jet.md) and finite observables: never a NaN. Where a case reached 10 ms when
// the matrix was measured, that is asserted too (docs/jet.md, "Stability matrix").
// Slow (up to minutes per case): label slow.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

namespace {

JetParams paper() {
  JetParams p;
  p.R_m = 7.1e-3;
  p.fill_height_m = 40e-3;
  p.U0_m_per_s = std::sqrt(2 * 9.81 * 30e-3);
  p.surface_elements = 40;
  p.points_per_radian = 6;
  p.h_min_over_R = 0.01;
  p.wall_h_over_R = 0.15;
  return p;
}

bool known_stop(const std::string& s) {
  for (const char* k : {"reached_measurement_time", "pinch_off", "lost_mesh_quality",
                        "surface_reached_bottom", "time_step_collapse", "step_limit"})
    if (s.rfind(k, 0) == 0) return true;
  return false;
}

JetResult check(const JetParams& p, const char* name) {
  const JetResult r = run_jet(p);
  const double v = r.t_end_s > 0 ? r.L_jet_m / r.t_end_s / p.U0_m_per_s : 0.0;
  std::printf("%s: V_jet/U0 = %.4f, t_end = %.4g s, %ld steps, stop: %s\n", name, v, r.t_end_s,
              r.steps, r.stop_reason.c_str());
  EXPECT_TRUE(known_stop(r.stop_reason)) << r.stop_reason;
  // A fold or a velocity blow-up names where on the surface it happened (docs/jet.md).
  if (r.stop_reason.find("intersects itself") != std::string::npos ||
      r.stop_reason.find("velocity blew up") != std::string::npos) {
    EXPECT_NE(r.stop_reason.find("from the contact line"), std::string::npos) << r.stop_reason;
  }
  EXPECT_TRUE(std::isfinite(v));
  EXPECT_GT(r.t_end_s, 0.0);
  for (const auto& h : r.history) {
    EXPECT_TRUE(std::isfinite(h.z_tip_m) && std::isfinite(h.u_tip_m_per_s));
    if (!std::isfinite(h.z_tip_m)) break;
  }
  return r;
}

}  // namespace

// At the default spacing the run stops at 2.18 ms with a marker-scale fold at the jet tip
// (under-resolved tip shoulder; 5.65 ms at half the smallest spacing): docs/jet.md, "U0 = 3 m/s".
TEST(JetStability, U0ThreeMetresPerSecond) {
  JetParams p = paper();
  p.U0_m_per_s = 3.0;
  const JetResult r = check(p, "U0 = 3 m/s");
  if (!r.reached) {
    EXPECT_NE(r.stop_reason.find("on the jet side"), std::string::npos) << r.stop_reason;
  }
}

TEST(JetStability, ZeroSurfaceTension) {
  JetParams p = paper();
  p.sigma_N_per_m = 0;
  check(p, "sigma = 0");
}

TEST(JetStability, StrongSurfaceTensionBond001) {
  JetParams p = paper();
  p.sigma_N_per_m = p.rho_kg_per_m3 * 9.81 * p.R_m * p.R_m / 0.01;  // 40.5 N/m
  EXPECT_TRUE(check(p, "Bond 0.01").reached);
}

TEST(JetStability, WeakSurfaceTensionBond100) {
  JetParams p = paper();
  p.sigma_N_per_m = p.rho_kg_per_m3 * 9.81 * p.R_m * p.R_m / 100;  // 4.05 mN/m
  EXPECT_TRUE(check(p, "Bond 100").reached);
}

TEST(JetStability, ContactAngle80) {
  JetParams p = paper();
  p.theta_rad = 80 * 3.14159265358979 / 180;
  EXPECT_TRUE(check(p, "theta = 80 deg").reached);
}

TEST(JetStability, VeryShallowColumn) {
  JetParams p = paper();
  p.fill_height_m = 7.5e-3;  // apex 0.4 mm above the bottom
  check(p, "L_G = 7.5 mm");
}

TEST(JetStability, VeryDeepColumn) {
  JetParams p = paper();
  p.fill_height_m = 0.2;
  EXPECT_TRUE(check(p, "L_G = 200 mm").reached);
}
