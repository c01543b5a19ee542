// Hindered settling of a homogeneous suspension through the coupled gas (granular/gas/): 2000
// grains of 20 um at solid fraction phi in a closed tube of 6 d radius (8000 in 12 d at phi 0.2).
// The gas the grains displace flows back up through them (eps u_g = -(1 - eps) u_s: no net volume
// flux), and set I gives each grain V_p C w / eps (+ the free gas's resistance) with w = -u_s /
// eps: in the Stokes limit u_s = u_t eps^(2.65 + 2) = u_t eps^4.65, Richardson & Zaki's exponent
// (Trans. Inst. Chem. Eng. 32, 35, 1954) -- which is what Wen & Yu fitted. The test checks the
// settling speed in the middle of the suspension against that steady state of the model (its
// Reynolds-number and beta_f corrections included) and prints it against u_t eps^4.65.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <tuple>

#include "granular/gas/coupling.hpp"
#include "granular/gas/drag.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"

using namespace fj::granular;

namespace {

constexpr double kD = 20e-6, kMu = 1.81e-5, kRhoG = 1.204, kRhoP = 2500, kG = 9.81;

struct Settling {
  double u_s = 0, height_m = 0;
};

Settling settle(double phi, int n, double R) {
  Material glass;
  glass.youngs_modulus_Pa = 1e6;  // (soft: a long dt; the suspension has few contacts)
  glass.restitution = 0.5;
  glass.rolling_friction = 0;
  SystemParams prm;
  prm.dt_s = 0.1 * rayleigh_time_s(glass, 0.5 * kD);
  prm.model = "hertz/mindlin/none/none";
  System s(prm);
  s.add_material(glass);
  s.add_wall(std::make_unique<CylinderWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, R));
  s.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
  const double vp = std::numbers::pi / 6 * kD * kD * kD;
  const double H = n * vp / (phi * std::numbers::pi * R * R);
  // random sequential insertion (no overlaps) in r < R - d/2, z in [d/2, H]
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> xs;
  while (static_cast<int>(xs.size()) < n) {
    const double r = (R - 0.5 * kD) * std::sqrt(u(rng)), th = 2 * std::numbers::pi * u(rng);
    const Vec3 x{r * std::cos(th), r * std::sin(th), 0.5 * kD + (H - 0.5 * kD) * u(rng)};
    bool free = true;
    for (const Vec3& y : xs)
      if (norm2(x - y) < 1.0201 * kD * kD) {
        free = false;
        break;
      }
    if (free) xs.push_back(x);
  }
  for (std::size_t i = 0; i < xs.size(); ++i) s.add_particle(i, xs[i], {}, {}, 0.5 * kD, 0);
  s.init();
  gas::CouplingParams cp;
  cp.grid = gas::AxiGrid(2, static_cast<int>(2 * H / (3 * kD)), R, 0.0, 2 * H);  // 3 d cells
  cp.exchange.grain_diameter_m = kD;
  cp.interval_steps = 10;
  gas::GasCoupling gc(cp);
  const double tau = kRhoP * kD * kD / (18 * kMu);
  const auto steps = static_cast<std::int64_t>(3 * tau / prm.dt_s);
  for (std::int64_t k = 0; k < steps; ++k) {
    s.step();
    gc.after_step(s);
  }
  // the mean settling speed of the grains in the middle of the suspension (0.35 H to 0.65 H)
  double v = 0;
  int m = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (s.p.x_m[i].z > 0.35 * H && s.p.x_m[i].z < 0.65 * H) {
      v -= s.p.v_m_per_s[i].z;
      ++m;
    }
  return {v / m, H};
}

/// The model's steady settling speed of a uniform suspension at porosity eps: m g = V_p u_s
/// (C(eps, u_s / eps) / eps^2 + beta_f (1 - eps) / eps^2).
double model_speed(double eps, double h) {
  const double vp = std::numbers::pi / 6 * kD * kD * kD, bf = 12 * kMu / (h * h);
  double a = 0, b = 1;
  for (int it = 0; it < 200; ++it) {
    const double us = 0.5 * (a + b);
    const double c = gas::grain_drag_coefficient(eps, kD, kRhoG, kMu, us / eps) / vp;
    (vp * us * (c + bf * (1 - eps)) / (eps * eps) > kRhoP * vp * kG ? b : a) = us;
  }
  return 0.5 * (a + b);
}

}  // namespace

TEST(GasSettling, HomogeneousSuspensionSettlesAtTheHinderedSpeed) {
  const double u_t = model_speed(1.0 - 1e-12, 1e9);  // the lone grain in the drag law
  // (phi = 0.2 in a tube twice as wide: in the narrow one it settles 5 % faster, a wall effect)
  for (const auto& [phi, n, R] :
       {std::tuple{0.05, 2000, 6 * kD}, {0.1, 2000, 6 * kD}, {0.2, 8000, 12 * kD}}) {
    const Settling r = settle(phi, n, R);
    const double eps = 1 - phi, ref = model_speed(eps, 3 * kD);
    std::printf(
        "phi %.2f, R %.0f d: settling %.5g m/s, the model's steady %.5g m/s, u_t eps^4.65 %.5g m/s "
        "(u_t %.5g m/s)\n",
        phi, R / kD, r.u_s, ref, u_t * std::pow(eps, 4.65), u_t);
    // (2 %: the deposit's noise and the finite column; measured 0.05 % at phi = 0.1)
    EXPECT_NEAR(r.u_s / ref, 1, 0.02) << phi;
  }
}
