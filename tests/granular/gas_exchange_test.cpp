// Pore gas: the grain <-> cell kernel (partition of unity, kernel volume, uniform porosity up to
// the axis, adjointness of deposit and interpolation, linear fields), the drag law (Ergun's
// permeability, the isolated sphere's drag, no jump at the switch, a grain's terminal velocity),
// action and reaction between grains and cells to roundoff, the set-I force (1 / (1 - eps) of
// the pressure force in a packed cell, -grad p per volume over the bed), the gas mass balance with
// moving grains, and Ergun's pressure drop and minimum fluidisation velocity of a fixed bed with
// gas blown in from below.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "granular/gas/drag.hpp"
#include "granular/gas/exchange.hpp"
#include "granular/gas/grid.hpp"
#include "granular/gas/pore_pressure.hpp"

using namespace fj::granular::gas;

namespace {

constexpr double kPi = std::numbers::pi;

/// Grains sampling a uniform packing of solid fraction phi in the cylinder r < R, z in [0, H]:
/// one per cell of a fine r-z lattice (n_r x n_z, at the sub-cells' centroids), each with the
/// solid volume of its sub-cell.
struct Cloud {
  std::vector<double> x, v, r;
  GrainView view() const {
    GrainView g;
    g.x = x.data();
    g.v = v.data();
    g.r = r.data();
    g.n = r.size();
    return g;
  }
};
Cloud uniform_cloud(double R, double H, double phi, int n_r, int n_z, double theta0 = 0.3) {
  Cloud c;
  const double dr = R / n_r, dz = H / n_z;
  for (int j = 0; j < n_z; ++j)
    for (int i = 0; i < n_r; ++i) {
      const double a = i * dr, b = a + dr;
      const double rc = 2.0 / 3.0 * (b * b * b - a * a * a) / (b * b - a * a);  // centroid
      const double vol = phi * kPi * (b * b - a * a) * dz;
      const double th = theta0 + 0.7 * (i + j);
      c.x.insert(c.x.end(), {rc * std::cos(th), rc * std::sin(th), (j + 0.5) * dz});
      c.v.insert(c.v.end(), {0.0, 0.0, 0.0});
      c.r.push_back(std::cbrt(3 * vol / (4 * kPi)));
    }
  return c;
}

Cloud random_cloud(double R, double H, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  Cloud c;
  for (int k = 0; k < n; ++k) {
    const double r = R * std::sqrt(u(rng)), th = 2 * kPi * u(rng);
    c.x.insert(c.x.end(), {r * std::cos(th), r * std::sin(th), H * u(rng)});
    c.v.insert(c.v.end(), {s(rng), s(rng), s(rng)});
    c.r.push_back(60e-6 * (1 + 0.3 * u(rng)));  // (4000 of them: solid fraction ~0.45)
  }
  return c;
}

}  // namespace

TEST(GasKernel, WeightsArePartitionOfUnityAndKernelVolumeIsTheGrids) {
  const AxiGrid g(5, 8, 2e-3, -1e-3, 7e-3);
  const CicKernel k(g);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ur(-0.1e-3, 2.1e-3), uz(-1.2e-3, 7.2e-3);
  for (int t = 0; t < 10000; ++t) {
    const Stencil s = k.weights(std::abs(ur(rng)), uz(rng));
    double sum = 0;
    for (std::size_t q = 0; q < s.n; ++q) {
      EXPECT_GE(s.w[q], 0);
      EXPECT_LT(s.cell[q], g.cells());
      sum += s.w[q];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
  }
  double vk = 0;
  for (double v : k.kernel_volume()) vk += v;
  EXPECT_NEAR(vk, kPi * 4e-6 * 8e-3, 1e-12 * vk);
  // the interior rings' kernel volume is their geometric volume; the axis ring's is 13/12 of it
  EXPECT_NEAR(k.kernel_volume()[g.index(2, 3)], g.volume(2), 1e-12 * g.volume(2));
  EXPECT_NEAR(k.kernel_volume()[g.index(0, 3)], 13.0 / 12.0 * g.volume(0), 1e-12 * g.volume(0));
}

// A uniform packing deposits a uniform porosity in every cell, the axis ring included (with the
// geometric volume the axis ring would read a solid fraction 13/12 too high).
TEST(GasKernel, UniformPackingGivesUniformPorosityUpToTheAxis) {
  const double R = 2e-3, H = 4e-3, phi = 0.55;
  const AxiGrid g(6, 8, R, 0, H);
  const CicKernel k(g);
  const Cloud c = uniform_cloud(R, H, phi, 600, 400);
  std::vector<double> eps, ur, uz;
  ExchangeParams prm;
  EXPECT_EQ(deposit_grains(k, c.view(), prm, eps, ur, uz), 0);
  for (std::size_t q = 0; q < eps.size(); ++q) EXPECT_NEAR(eps[q], 1 - phi, 2e-4) << "cell " << q;
}

// Deposit and interpolation are each other's transpose: sum_c f_c D(g)_c = sum_p g_p I(f)_p;
// and the interpolation reproduces a linear field between the centres.
TEST(GasKernel, InterpolationIsTheTransposeOfTheDeposit) {
  const AxiGrid g(4, 6, 1e-3, 0, 3e-3);
  const CicKernel k(g);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> f(g.cells()), dep(g.cells(), 0.0);
  for (auto& x : f) x = u(rng);
  double lhs = 0, rhs = 0;
  for (int p = 0; p < 500; ++p) {
    const Stencil s = k.weights(1e-3 * u(rng), 3e-3 * u(rng));
    const double gp = u(rng) - 0.5;
    CicKernel::deposit(s, gp, dep);
    rhs += gp * CicKernel::interpolate(s, f);
  }
  for (std::size_t c = 0; c < f.size(); ++c) lhs += f[c] * dep[c];
  EXPECT_NEAR(lhs, rhs, 1e-13 * std::abs(lhs));
  std::vector<double> lin(g.cells());
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i)
      lin[g.index(i, j)] = 2 + 3e3 * g.r_centre(i) - 5e3 * g.z_centre(j);
  for (int t = 0; t < 200; ++t) {
    const double r = g.r_centre(0) + (g.r_centre(3) - g.r_centre(0)) * u(rng);
    const double z = g.z_centre(0) + (g.z_centre(5) - g.z_centre(0)) * u(rng);
    EXPECT_NEAR(CicKernel::interpolate(k.weights(r, z), lin), 2 + 3e3 * r - 5e3 * z, 1e-12);
  }
}

TEST(GasDrag, ErgunInThePackedBedIsolatedSphereInTheDiluteLimitNoJump) {
  const double d = 45e-6, mu = 1.81e-5, rho = 1.204;
  // packed bed: Ergun's (Carman-Kozeny's with 150) permeability, within the switch's admixture
  for (double eps : {0.36, 0.45, 0.55})
    EXPECT_NEAR(permeability_m2(eps, d, rho, mu, 0) / ergun_permeability_m2(eps, d), 1, 2e-3)
        << eps;
  // dilute limit: Schiller-Naumann's isolated sphere, 3 pi mu d (1 + 0.15 Re^0.687), but for
  // the tail of the switch: at eps = 1 it keeps 1 - phi1 = 0.61 % of Ergun's inertial term
  // 1.75 rho |w| V_p / d (its viscous term vanishes there)
  const double phi1 = 0.5 + std::atan(262.5 * 0.2) / kPi;
  for (double w : {1e-3, 0.1, 1.0, 10.0}) {
    const double re = rho * d * w / mu, f = 1 + 0.15 * std::pow(re, 0.687);
    const double ratio = grain_drag_coefficient(1.0, d, rho, mu, w) / (3 * kPi * mu * d * f);
    EXPECT_NEAR(ratio, phi1 + (1 - phi1) * 1.75 * re / (18 * f), 1e-12) << w;
    EXPECT_LT(std::abs(ratio - 1), 1 - phi1) << w;
  }
  // no jump at the switch: beta moves by O(delta) across eps = 0.8 +- delta
  const double lo = exchange_coefficient(0.8 - 1e-7, d, rho, mu, 0.1);
  const double hi = exchange_coefficient(0.8 + 1e-7, d, rho, mu, 0.1);
  EXPECT_LT(std::abs(hi - lo) / lo, 1e-4);
}

// A grain falling through still gas reaches the terminal velocity of the isolated sphere: the
// root of (m - rho_g V) g = 3 pi mu d v (1 + 0.15 Re^0.687) (found here by bisection) within the
// switch's tail (0.61 % of the drag, see above), and Stokes's (rho_p - rho_g) g d^2 / (18 mu) for
// a 5 um grain (Re ~ 1e-3).
TEST(GasDrag, TerminalVelocityOfASingleGrain) {
  const double mu = 1.81e-5, rho = 1.204, rho_p = 2500, gacc = 9.81;
  for (double d : {5e-6, 45e-6, 70e-6}) {
    const double vp = kPi / 6 * d * d * d, m = rho_p * vp, wgt = (rho_p - rho) * vp * gacc;
    double a = 0, b = 10;
    for (int it = 0; it < 200; ++it) {
      const double v = 0.5 * (a + b), re = rho * d * v / mu;
      (3 * kPi * mu * d * v * (1 + 0.15 * std::pow(re, 0.687)) > wgt ? b : a) = v;
    }
    const double v_ref = 0.5 * (a + b);
    // integrate m dv/dt = wgt - c_d(v) v (RK4) to many relaxation times
    const double tau = m / (3 * kPi * mu * d);
    const double h = tau / 200;
    double v = 0;
    auto acc = [&](double vv) {
      return (wgt - grain_drag_coefficient(1.0, d, rho, mu, vv) * vv) / m;
    };
    for (int s = 0; s < 200 * 40; ++s) {
      const double k1 = acc(v), k2 = acc(v + 0.5 * h * k1), k3 = acc(v + 0.5 * h * k2),
                   k4 = acc(v + h * k3);
      v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    // (the tail lowers the low-Re drag to phi1 of the sphere's: the speed rises by 1 / phi1)
    const double tail = 1 / (0.5 + std::atan(262.5 * 0.2) / kPi) - 1;
    EXPECT_NEAR(v / v_ref, 1, tail) << d;
    if (d < 1e-5) {
      EXPECT_NEAR(v / ((rho_p - rho) * gacc * d * d / (18 * mu)), 1, tail);
    }
  }
}

// The gas force on the grains is minus what the cells receive, in total, to roundoff (moving
// grains, a random pressure field).
TEST(GasExchange, ActionEqualsMinusReaction) {
  const double R = 1e-3, H = 4e-3;
  const AxiGrid g(4, 10, R, 0, H);
  const CicKernel k(g);
  const Cloud c = random_cloud(R, H, 4000, 5);
  ExchangeParams prm;
  PorePressure gas(g, PorePressureParams{});
  std::vector<double> eps, ur, uz, slip(g.cells(), 0.0), kk;
  deposit_grains(k, c.view(), prm, eps, ur, uz);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-50, 50);
  for (auto& p : gas.pressure_Pa()) p = 101325 + u(rng);
  gas.porosity() = eps;
  CellCoefficients cc;
  cell_coefficients(prm, g, eps, slip, gas.pressure_Pa(), cc, kk);
  gas.permeability_m2() = kk;
  cell_gas_velocity(gas, ur, uz, cc, slip);
  std::vector<double> f, cfr, cfz;
  grain_gas_forces(k, c.view(), gas, cc, prm, f, cfr, cfz);
  double fr = 0, fz = 0, scale = 0, rr = 0, rz = 0;
  for (std::size_t i = 0; i < c.r.size(); ++i) {
    const double rad = std::hypot(c.x[3 * i], c.x[3 * i + 1]);
    fr += (f[3 * i] * c.x[3 * i] + f[3 * i + 1] * c.x[3 * i + 1]) / rad;
    fz += f[3 * i + 2];
    scale += std::abs(f[3 * i + 2]) + std::hypot(f[3 * i], f[3 * i + 1]);
  }
  for (std::size_t q = 0; q < cfr.size(); ++q) {
    rr += cfr[q];
    rz += cfz[q];
  }
  EXPECT_GT(scale, 0);
  EXPECT_LT(std::abs(fr + rr), 1e-13 * scale);
  EXPECT_LT(std::abs(fz + rz), 1e-13 * scale);
}

// Grains at rest in a packed bed under a pressure gradient: each feels -V_p grad p / (1 - eps)
// (set I: the pressure force plus the drag of the Darcy slip), to O(beta_f / beta); a lone grain
// moving through still gas feels the isolated sphere's drag, to the share chi of the cell's gas
// it entrains.
TEST(GasExchange, PackedBedForceAndLoneGrainDrag) {
  const double R = 1e-3, H = 4e-3;
  const AxiGrid g(4, 10, R, 0, H);
  const CicKernel k(g);
  const double phi = 0.55;
  const Cloud c = uniform_cloud(R, H, phi, 120, 200);  // (at rest)
  ExchangeParams prm;
  prm.gas.density_kg_per_m3 = 1e-9;  // creeping flow: the drag does not depend on the slip
  PorePressure gas(g, PorePressureParams{});
  std::vector<double> eps, ur, uz, slip(g.cells(), 0.0), kk;
  deposit_grains(k, c.view(), prm, eps, ur, uz);
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i)
      gas.pressure_Pa()[g.index(i, j)] = 101325 + 2e4 * (H - g.z_centre(j));  // 20 kPa/m
  gas.porosity() = eps;
  CellCoefficients cc;
  cell_coefficients(prm, g, eps, slip, gas.pressure_Pa(), cc, kk);
  gas.permeability_m2() = kk;
  cell_gas_velocity(gas, ur, uz, cc, slip);
  std::vector<double> f, cfr, cfz, gr, gz;
  grain_gas_forces(k, c.view(), gas, cc, prm, f, cfr, cfz);
  gas.gradient(gr, gz);
  const double bf = free_gas_resistance(g, prm.gas.viscosity_Pa_s), mu = prm.gas.viscosity_Pa_s;
  int packed = 0;
  for (std::size_t q = 0; q < eps.size(); ++q) {
    if (eps[q] > 0.8) continue;
    ++packed;
    const double factor = 1 + cc.drag[q] * kk[q] / (mu * eps[q]);  // f / (-V_p grad p)
    EXPECT_NEAR(factor * (1 - eps[q]), 1, bf / cc.beta[q]) << q;
    EXPECT_LT(bf / cc.beta[q], 0.02);
  }
  EXPECT_EQ(packed, static_cast<int>(eps.size()));
  // each grain: -V_p grad p / (1 - eps) at its place (the porosity is uniform to 2e-4)
  double worst = 0;
  for (std::size_t i = 0; i < c.r.size(); ++i) {
    const Stencil s = k.weights(std::hypot(c.x[3 * i], c.x[3 * i + 1]), c.x[3 * i + 2]);
    const double ref =
        -4.0 / 3.0 * kPi * c.r[i] * c.r[i] * c.r[i] * CicKernel::interpolate(s, gz) / phi;
    worst = std::max(worst, std::abs(f[3 * i + 2] / ref - 1));
    EXPECT_LT(std::abs(f[3 * i] + f[3 * i + 1]), 1e-12 * std::abs(ref));
  }
  EXPECT_LT(worst, bf / cc.beta[0] + 1e-3);
  // a lone 45 um grain at 0.37 m/s (axially and azimuthally) through still air
  prm.gas.density_kg_per_m3 = 1.204;
  const AxiGrid g2(2, 8, 1e-3, 0, 4e-3);
  const CicKernel k2(g2);
  PorePressure gas2(g2, PorePressureParams{});
  const double x[3] = {0.3e-3, 0.2e-3, 1.9e-3}, v[3] = {-0.2 * 0.3 / 0.5, 0.3 * 0.3 / 0.5, -0.3};
  const double r = 22.5e-6;
  GrainView one;
  one.x = x;
  one.v = v;
  one.r = &r;
  one.n = 1;
  std::vector<double> slip2(g2.cells(), 0.0), k2m;
  deposit_grains(k2, one, prm, gas2.porosity(), ur, uz);
  CellCoefficients c2;
  cell_coefficients(prm, g2, gas2.porosity(), slip2, gas2.pressure_Pa(), c2, k2m);
  gas2.permeability_m2() = k2m;
  cell_gas_velocity(gas2, ur, uz, c2, slip2);
  grain_gas_forces(k2, one, gas2, c2, prm, f, cfr, cfz);
  const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double sphere = grain_drag_coefficient(1.0, 45e-6, 1.204, mu, speed) * speed;
  double chi_max = 0;
  for (double ch : c2.chi) chi_max = std::max(chi_max, ch);
  EXPECT_GT(chi_max, 0);
  // (chi ~ phi 3/2 f (h / d)^2 = 0.026 for one grain alone in a cell, phi = V_p / V_cell)
  EXPECT_LT(chi_max, 0.03);
  const double fmag = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  EXPECT_NEAR(fmag / sphere, 1, chi_max + 1e-6);
  for (int a = 0; a < 3; ++a) EXPECT_LT(f[a] * v[a], 0);  // opposite to the motion
}

// With grains moving (and the porosity changing) the gas content changes only by the flux
// through the open top, to roundoff.
TEST(GasPorePressure, MassBalanceWithMovingGrains) {
  const AxiGrid g(5, 12, 1e-3, 0, 6e-3);
  PorePressure gas(g, PorePressureParams{});
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  for (auto& e : gas.porosity()) e = 0.4 + 0.5 * u(rng);
  for (auto& p : gas.pressure_Pa()) p = 101325 * (1 + 1e-3 * u(rng));
  ExchangeParams prm;
  std::vector<double> slip(g.cells(), 0.0), kk;
  double worst = 0;
  for (int s = 0; s < 50; ++s) {
    const std::vector<double> eps_old = gas.porosity();
    const double before = [&] {
      double m = 0;
      for (int j = 0; j < g.nz; ++j)
        for (int i = 0; i < g.nr; ++i)
          m += eps_old[g.index(i, j)] * gas.pressure_Pa()[g.index(i, j)] * g.volume(i);
      return m;
    }();
    for (auto& e : gas.porosity()) e = std::clamp(e + 0.02 * (u(rng) - 0.5), 0.35, 0.95);
    for (auto& v : gas.solid_velocity_r()) v = 0.5 * (u(rng) - 0.5);
    for (auto& v : gas.solid_velocity_z()) v = 0.5 * (u(rng) - 0.5);
    CellCoefficients cc;
    cell_coefficients(prm, g, gas.porosity(), slip, gas.pressure_Pa(), cc, kk);
    gas.permeability_m2() = kk;
    gas.step(1e-6, eps_old);
    EXPECT_LT(gas.last_cfl(), 1);
    const double after = gas.gas_content_Pa_m3();
    worst = std::max(worst, std::abs(after - before + gas.last_outflow_Pa_m3()) / before);
  }
  EXPECT_LT(worst, 1e-13);
}

// Gas blown in from below through a fixed bed: the steady pressure drop is Ergun's (with its
// inertial term; for an isothermal gas p dp/dz is uniform, so p_b^2 - p_t^2 = 2 L p_t (150 mu
// (1 - eps)^2 u / (eps^3 d^2) + 1.75 rho_0 p_t / p_0 (1 - eps) u^2 / (eps^3 d))), and the
// velocity at which it carries the bed's buoyant weight is Ergun's minimum fluidisation velocity.
TEST(GasPorePressure, ErgunPressureDropAndMinimumFluidisation) {
  const double L = 0.02, eps = 0.42, d = 70e-6, rho_p = 2500, gacc = 9.81;
  ExchangeParams prm;
  prm.grain_diameter_m = d;
  const double mu = prm.gas.viscosity_Pa_s, rho0 = prm.gas.density_kg_per_m3,
               p0 = prm.gas.ambient_pressure_Pa;
  double resist = 0;           // beta_f / beta: the free gas's share of the resistance
  auto drop = [&](double u) {  // the solver's steady p_bottom - p_top
    const AxiGrid g(1, 10, 5e-3, 0, L);
    PorePressureParams pp;
    pp.bottom_inflow_m_per_s = u;
    PorePressure gas(g, pp);
    std::fill(gas.porosity().begin(), gas.porosity().end(), eps);
    const std::vector<double> us(g.cells(), 0.0);
    std::vector<double> slip(g.cells(), 0.0), kk;
    CellCoefficients cc;
    for (int s = 0; s < 60; ++s) {
      cell_coefficients(prm, g, gas.porosity(), slip, gas.pressure_Pa(), cc, kk);
      gas.permeability_m2() = kk;
      gas.step(10.0, gas.porosity());
      cell_gas_velocity(gas, us, us, cc, slip);
    }
    resist = free_gas_resistance(g, mu) / cc.beta[0];
    const double pb = 1.5 * gas.pressure_Pa()[0] - 0.5 * gas.pressure_Pa()[1];  // at z = 0
    return pb - p0;
  };
  auto ergun = [&](double u) {
    const double a = 150 * mu * (1 - eps) * (1 - eps) / (eps * eps * eps * d * d);
    const double b = 1.75 * rho0 * (1 - eps) / (eps * eps * eps * d);
    return std::sqrt(p0 * p0 + 2 * L * p0 * (a * u + b * u * u)) - p0;
  };
  for (double u : {1e-3, 5e-3, 2e-2, 0.3}) {  // (at 0.3 m/s the inertial term is 3 %)
    const double dp = drop(u), ref = ergun(u);
    std::printf("u = %.3g m/s: drop %.6g Pa, Ergun %.6g Pa\n", u, dp, ref);
    // (within the switch's admixture, 4e-4 at eps = 0.42, and the free gas's share)
    EXPECT_NEAR(dp / ref, 1, 1e-3 + resist) << u;
    EXPECT_LT(resist, 1e-3);
  }
  const double weight = (1 - eps) * (rho_p - rho0) * gacc * L;  // per unit area [Pa]
  double a = 0, b = 0.1, ea = 0, eb = 0.1;
  for (int it = 0; it < 40; ++it) {
    const double m = 0.5 * (a + b), me = 0.5 * (ea + eb);
    (drop(m) > weight ? b : a) = m;
    (ergun(me) > weight ? eb : ea) = me;
  }
  std::printf("u_mf: solver %.6g m/s, Ergun %.6g m/s\n", 0.5 * (a + b), 0.5 * (ea + eb));
  EXPECT_NEAR((a + b) / (ea + eb), 1, 1e-3 + resist);
}
