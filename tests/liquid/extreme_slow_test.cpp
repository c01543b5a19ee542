// Several-million-dof pressure-impulse solve (label verification+slow): P2 on the
// hemispherical meniscus (theta = 0, 2 R of liquid under the apex), CHOLMOD, within memory. The
// reference is the independent Bessel collocation (liquid/series.hpp, 200 modes; self-converged to
// 1e-12 in f: 100 to 400 modes agree to 12 digits). f at h = 0.0025 R (> 2 M dofs) must be closer
// to it than 5e-8 and at least 4x closer than the same solve at h = 0.0125 R (P2 converges at
// order >= 2 in f there, docs/liquid.md), so the big solve really converges. Prints the time of
// each phase and the peak resident memory (VmHWM).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "liquid/impulse.hpp"
#include "liquid/series.hpp"

using namespace fj::liquid;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// Peak resident set size of this process [kB] from /proc/self/status (0 if unavailable).
long vm_hwm_kB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long v = 0;
  while (in >> key) {
    if (key == "VmHWM:") {
      in >> v;
      return v;
    }
    std::getline(in, key);
  }
  return 0;
}
}  // namespace

TEST(LiquidExtremeSlow, SeveralMillionDofs) {
  auto p = spherical_cap(1.0, 0.0);
  Column col{p.get(), 2.0};
  const auto t0 = std::chrono::steady_clock::now();
  const Mesh m = build_mesh(col, MeshParams{2, 0.0025, 0.99, 0.15});
  const double t_mesh = since(t0);
  LaplaceData d;
  d.bottom_flux = [](double, double) { return 1.0; };
  const FemSolution s = solve_laplace(m, d, {});
  const double f = -s.surface_flux.front();
  const auto t1 = std::chrono::steady_clock::now();
  const double E = energy_integral(m, s.u);
  const double t_energy = since(t1);
  const auto t2 = std::chrono::steady_clock::now();
  const double f_coll = MeniscusCollocation(col, 200).focusing_factor();
  const double t_coll = since(t2);
  const long hwm = vm_hwm_kB();
  std::printf(
      "dofs %zu, nnz %zu, nnz(L) %.3g, flops %.3g\n"
      "mesh %.2f s, assembly %.2f s, solve %.2f s (analyze %.2f s), recovery %.2f s, energy %.2f "
      "s, collocation %.2f s; peak RSS %.0f MB\n"
      "f = %.12f, f_collocation = %.12f, |diff| = %.2e, energy %.9f\n",
      s.dofs, s.nnz, s.factor_nnz, s.factor_flops, t_mesh, s.assembly_s, s.solve_s, s.analyze_s,
      s.recovery_s, t_energy, t_coll, hwm / 1024.0, f, f_coll, std::abs(f - f_coll), E);
  EXPECT_GT(s.dofs, 2000000u);
  const double f_coarse = solve_impulse(col, MeshParams{2, 0.0125, 0.99, 0.15}, {}).f;
  std::printf("h = 0.0125 R: f = %.12f, |diff| = %.2e\n", f_coarse, std::abs(f_coarse - f_coll));
  EXPECT_NEAR(f, f_coll, 5e-8);
  EXPECT_LT(std::abs(f - f_coll), 0.25 * std::abs(f_coarse - f_coll));
  // Within memory: well under half of the 24 GiB machine.
  if (hwm > 0) {
    EXPECT_LT(hwm, 8L * 1024 * 1024);
  }
}
