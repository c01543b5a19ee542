// The axial momentum over an impact with the pore gas (granular/gas/coupling.hpp; docs/gas.md,
// "Verification"): a bed of 45 um grains moving onto the closed bottom of its tube at 0.77 m/s,
// the gas exchanged every 20 DEM steps, over the impact and the rebound.
//  (a) The gas has no inertia, so what it gives the grains it takes from the tube. On the grid:
//      the cell-centred pressure gradient telescopes over each column to the pressure on the
//      bottom wall and the open top, and each cell's gas balance 0 = -eps grad p + beta (u_s - u_g)
//      - beta_f u_g holds with the cell's own coefficients; so the tube's forces (bottom and top
//      pressure, the free gas's resistance beta_f u_g) equal the cells' force on their grains,
//      -(1 - eps) V grad p + beta V (u_g - u_s), to roundoff, at every exchange.
//  (b) Booked per step (velocity Verlet's two half kicks, the gas impulse after the step), the
//      grains' momentum change equals the walls' contact impulse plus gravity plus the gas
//      impulse as applied, to roundoff.
//  (c) The gas impulse on the grains (each grain's drag at its own slip and interpolated
//      porosity) equals the cells' (a) up to the interpolation's defect.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "granular/gas/coupling.hpp"
#include "granular/lattice_bed.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"

using namespace fj::granular;

namespace {

constexpr double kD = 45e-6, kR = 6 * kD;

/// A touching simple-cubic lattice of n grains (1 % jitter) filling the tube from its bottom up,
/// every grain moving down at 0.77 m/s (the bed of bench_gas, smaller).
std::unique_ptr<System> impact_bed(int n) {
  auto s = falling_lattice_bed(n, kD, kR, -0.77, 3, 8);
  s->set_threads(1);  // (the same bits at any thread count)
  return s;
}

struct Sums {
  double momentum_z = 0, force_z = 0, force_abs_z = 0, mass = 0;
};
Sums grain_sums(const System& s) {
  Sums out;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    out.momentum_z += s.p.m_kg[i] * s.p.v_m_per_s[i].z;
    out.force_z += s.p.f_N[i].z;
    out.force_abs_z += std::abs(s.p.f_N[i].z);
    out.mass += s.p.m_kg[i];
  }
  return out;
}

/// The cells' axial force on their grains from each cell's own coefficients,
/// sum_c V_c [-(1 - eps) dp/dz + beta (u_g - u_s)], with beta u_s = (beta + beta_f) chi u_s (the
/// velocity the gas is carried at), and the same sum in absolute value (the roundoff's scale).
std::pair<double, double> cell_force_on_grains_z(const gas::GasCoupling& gc) {
  const gas::AxiGrid& g = gc.params().grid;
  const gas::PorePressure& p = gc.gas();
  const gas::CellCoefficients& cc = gc.coefficients();
  const double bf = gas::free_gas_resistance(g, gc.params().exchange.gas.viscosity_Pa_s);
  std::vector<double> gr, gz;
  p.gradient(gr, gz);
  double f = 0, scale = 0;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i) {
      const std::size_t c = g.index(i, j);
      const double V = g.volume(i);
      const double a = -(1 - p.porosity()[c]) * V * gz[c];
      const double b = V * (cc.beta[c] * cc.ug_z[c] - (cc.beta[c] + bf) * p.solid_velocity_z()[c]);
      f += a + b;
      scale += std::abs(V * gz[c]) + std::abs(b);
    }
  return {f, scale};
}

/// The part of the grains' axial gas force that the kernel's volume differing from the ring's
/// makes (the grains of cell c carry (1 - eps) V_k, the cell's balance (1 - eps) V):
/// -sum_c (1 - eps) (V_k - V) dp/dz [N].
double kernel_volume_part_z(const gas::GasCoupling& gc, const gas::CicKernel& k) {
  const gas::AxiGrid& g = gc.params().grid;
  std::vector<double> gr, gz;
  gc.gas().gradient(gr, gz);
  double f = 0;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i) {
      const std::size_t c = g.index(i, j);
      f -= (1 - gc.gas().porosity()[c]) * (k.kernel_volume()[c] - g.volume(i)) * gz[c];
    }
  return f;
}

}  // namespace

TEST(GasMomentum, ImpactBalancesWallsGravityAndGas) {
  auto s = impact_bed(2000);
  double top = 0;
  for (const Vec3& x : s->p.x_m) top = std::max(top, x.z);
  gas::CouplingParams cp;
  cp.grid = gas::AxiGrid(3, static_cast<int>(2 * top / (2 * kD)), kR, 0.0, 2 * top);
  cp.exchange.grain_diameter_m = kD;
  cp.interval_steps = 20;
  gas::GasCoupling gc(cp);
  const double dt = s->prm.dt_s, g_z = s->prm.gravity_m_per_s2.z;
  Sums a = grain_sums(*s);
  const double p_start = a.momentum_z, mass = a.mass;
  const gas::CicKernel kernel(cp.grid);
  double contact_and_gravity = 0, scale = 0, cells_max_rel = 0, kernel_part = 0, kernel_z = 0;
  std::int64_t seen = 0;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    s->step();
    gc.after_step(*s);
    // (b) velocity Verlet: v_n+1 = v_n + dt / (2 m) (f_n + f_n+1), then the gas's dt f_gas / m
    const Sums b = grain_sums(*s);
    contact_and_gravity += 0.5 * dt * (a.force_z + b.force_z);
    scale += 0.5 * dt * (a.force_abs_z + b.force_abs_z);
    a = b;
    // (a) at each exchange: the tube's forces against the cells' force on their grains
    if (gc.exchanges() != seen) {
      seen = gc.exchanges();
      const auto h = gc.held_forces_N();
      const auto [cells, cells_scale] = cell_force_on_grains_z(gc);
      const double tube = h.bottom_z_N_s + h.top_z_N_s + h.tube_z_N_s;
      if (cells_scale > 0)
        cells_max_rel = std::max(cells_max_rel, std::abs(tube - cells) / cells_scale);
      kernel_z = kernel_volume_part_z(gc, kernel);
    }
    kernel_part += dt * kernel_z;
  }
  ASSERT_EQ(s->lost_count(), 0);
  const double t = steps * dt, gravity = mass * g_z * t, walls = contact_and_gravity - gravity;
  const auto& J = gc.impulses();
  const double dp = a.momentum_z - p_start;
  const double residual = dp - (walls + gravity + J.grains_z_N_s);
  const double tube = J.bottom_z_N_s + J.top_z_N_s + J.tube_z_N_s;
  const double defect = (J.grains_z_N_s - tube) / J.grains_z_N_s;
  fj::Summary S;
  gc.summarize(S);
  const double identity = S.json().at("gas_pressure_identity_max_rel").get<double>();
  std::printf(
      "%zu grains, grid %d x %d, impact over %.4g s: momentum change %.6e N s = walls %.6e + "
      "gravity %.6e + gas %.6e "
      "(residual %.2e N s, %.2e of the force impulses' sum %.3e)\n",
      s->p.size(), cp.grid.nr, cp.grid.nz, t, dp, walls, gravity, J.grains_z_N_s, residual,
      residual / scale, scale);
  std::printf(
      "the tube: bottom pressure %.6e + top %.6e + free-gas resistance %.6e = %.6e N s; "
      "gradient identity %.2e, cells' balance %.2e (largest over %lld exchanges); the grains' gas "
      "impulse against the tube's: %+.3e (the kernel's volume: %+.3e); gas pressure %.6g to %.6g "
      "Pa\n",
      J.bottom_z_N_s, J.top_z_N_s, J.tube_z_N_s, tube, identity, cells_max_rel,
      static_cast<long long>(gc.exchanges()), defect, kernel_part / J.grains_z_N_s,
      S.json().at("gas_pressure_min_Pa").get<double>(),
      S.json().at("gas_pressure_max_Pa").get<double>());
  // (a) to roundoff
  EXPECT_LT(identity, 1e-13);
  EXPECT_LT(cells_max_rel, 1e-13);
  EXPECT_EQ(J.top_z_N_s, 0.0);  // (the open top at p0)
  // (b) to roundoff: the pair forces cancel in the sum, whose terms are up to `scale`
  EXPECT_LT(std::abs(residual), 1e-12 * scale);
  EXPECT_GT(std::abs(J.grains_z_N_s), 1e3 * 1e-12 * scale);  // (the gas impulse resolved)
  // (c) the defect of the grain-level drag (C at each grain's own slip and interpolated porosity,
  // u_g interpolated; zero for uniform fields), 1 % here: bounded at 5 %, which an inconsistent
  // force or reaction (other weights, a term counted twice) would exceed
  EXPECT_LT(std::abs(defect), 0.05);
}
