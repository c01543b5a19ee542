// focusjet granular gas: grains <-> cells (see exchange.hpp).
#include "granular/gas/exchange.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fj::granular::gas {

namespace {

struct Polar {
  double r, cx, cy;  ///< radius and the unit radial vector (1, 0 on the axis)
};
Polar polar(const GrainView& g, std::size_t i) {
  const double dx = g.x[3 * i] - g.axis_x_m, dy = g.x[3 * i + 1] - g.axis_y_m;
  const double r = std::hypot(dx, dy);
  return r > 0 ? Polar{r, dx / r, dy / r} : Polar{0, 1, 0};
}
double grain_volume(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

}  // namespace

int deposit_grains(const CicKernel& k, const GrainView& g, const ExchangeParams& prm,
                   std::vector<double>& eps, std::vector<double>& ur, std::vector<double>& uz) {
  const std::size_t nc = k.grid().cells();
  std::vector<double> solid(nc, 0.0), mr(nc, 0.0), mz(nc, 0.0);
  for (std::size_t i = 0; i < g.n; ++i) {
    if (g.skip && g.skip[i]) continue;
    const Polar pl = polar(g, i);
    const Stencil s = k.weights(pl.r, g.x[3 * i + 2]);
    const double vp = grain_volume(g.r[i]);
    const double vr = g.v[3 * i] * pl.cx + g.v[3 * i + 1] * pl.cy, vz = g.v[3 * i + 2];
    CicKernel::deposit(s, vp, solid);
    CicKernel::deposit(s, vp * vr, mr);
    CicKernel::deposit(s, vp * vz, mz);
  }
  eps.assign(nc, 1.0);
  ur.assign(nc, 0.0);
  uz.assign(nc, 0.0);
  int floored = 0;
  const auto& vk = k.kernel_volume();
  for (std::size_t c = 0; c < nc; ++c) {
    eps[c] = 1 - solid[c] / vk[c];
    if (eps[c] < prm.min_porosity) {
      eps[c] = prm.min_porosity;
      ++floored;
    }
    if (solid[c] > 0) {
      ur[c] = mr[c] / solid[c];
      uz[c] = mz[c] / solid[c];
    }
  }
  return floored;
}

double free_gas_resistance(const AxiGrid& g, double mu) {
  const double h = std::min(g.dr(), g.dz());
  return 12 * mu / (h * h);
}

void cell_coefficients(const ExchangeParams& prm, const AxiGrid& g, const std::vector<double>& eps,
                       const std::vector<double>& slip, const std::vector<double>& p_Pa,
                       CellCoefficients& cc, std::vector<double>& k_m2) {
  const std::size_t nc = eps.size();
  const double d = prm.grain_diameter_m, mu = prm.gas.viscosity_Pa_s;
  const double vp = std::numbers::pi / 6 * d * d * d, bf = free_gas_resistance(g, mu);
  cc.beta.assign(nc, 0.0);
  cc.chi.assign(nc, 0.0);
  cc.drag.assign(nc, 0.0);
  cc.ug_r.resize(nc, 0.0);
  cc.ug_z.resize(nc, 0.0);
  k_m2.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    const double rho = prm.gas.density_kg_per_m3 * p_Pa[c] / prm.gas.ambient_pressure_Pa;
    // C = beta / (1 - eps) from the grain's drag (finite at eps -> 1), beta = (1 - eps) C
    cc.drag[c] = grain_drag_coefficient(eps[c], d, rho, mu, slip[c]) / vp;
    cc.beta[c] = (1 - eps[c]) * cc.drag[c];
    cc.chi[c] = cc.beta[c] / (cc.beta[c] + bf);
    k_m2[c] = eps[c] * eps[c] * mu / (cc.beta[c] + bf);
  }
}

void cell_gas_velocity(const PorePressure& gas, const std::vector<double>& us_r,
                       const std::vector<double>& us_z, CellCoefficients& cc,
                       std::vector<double>& slip) {
  std::vector<double> gr, gz;
  gas.gradient(gr, gz);
  const auto& k = gas.permeability_m2();
  const auto& eps = gas.porosity();
  const double mu = gas.params().viscosity_Pa_s;
  const std::size_t nc = gr.size();
  cc.ug_r.assign(nc, 0.0);
  cc.ug_z.assign(nc, 0.0);
  slip.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    const double m = k[c] / (mu * eps[c]);
    cc.ug_r[c] = cc.chi[c] * us_r[c] - m * gr[c];
    cc.ug_z[c] = cc.chi[c] * us_z[c] - m * gz[c];
    slip[c] = std::hypot(cc.ug_r[c] - us_r[c], cc.ug_z[c] - us_z[c]);
  }
}

void grain_gas_forces(const CicKernel& k, const GrainView& g, const PorePressure& gas,
                      const CellCoefficients& cc, const ExchangeParams& prm,
                      std::vector<double>& f_N, std::vector<double>& cell_fr,
                      std::vector<double>& cell_fz) {
  std::vector<double> gr, gz;
  gas.gradient(gr, gz);
  const std::size_t nc = gr.size();
  const auto& eps = gas.porosity();
  const auto& p = gas.pressure_Pa();
  const double d = prm.grain_diameter_m, mu = prm.gas.viscosity_Pa_s;
  const double vd = std::numbers::pi / 6 * d * d * d;
  f_N.assign(3 * g.n, 0.0);
  cell_fr.assign(nc, 0.0);
  cell_fz.assign(nc, 0.0);
  for (std::size_t i = 0; i < g.n; ++i) {
    if (g.skip && g.skip[i]) continue;
    const Polar pl = polar(g, i);
    const Stencil s = k.weights(pl.r, g.x[3 * i + 2]);
    const double vp = grain_volume(g.r[i]);
    const double vx = g.v[3 * i], vy = g.v[3 * i + 1], vz = g.v[3 * i + 2];
    const double vr = vx * pl.cx + vy * pl.cy;
    const double tx = vx - vr * pl.cx, ty = vy - vr * pl.cy;  // the azimuthal part
    // the cells' fields at the grain, and its drag coefficient at its own slip
    const double e = CicKernel::interpolate(s, eps), pg = CicKernel::interpolate(s, p);
    const double ugr = CicKernel::interpolate(s, cc.ug_r), ugz = CicKernel::interpolate(s, cc.ug_z);
    const double wr = ugr - vr, wz = ugz - vz;
    const double slip = std::sqrt(wr * wr + wz * wz + tx * tx + ty * ty);
    const double rho = prm.gas.density_kg_per_m3 * pg / prm.gas.ambient_pressure_Pa;
    const double C = grain_drag_coefficient(e, d, rho, mu, slip) / vd;
    double fr = 0, fz = 0;
    for (std::size_t q = 0; q < s.n; ++q) {  // each cell's share, and its reaction
      const std::size_t c = s.cell[q];
      const double w = vp * s.w[q];
      const double a = w * (-gr[c] + C * wr), b = w * (-gz[c] + C * wz);
      fr += a;
      fz += b;
      cell_fr[c] -= a;
      cell_fz[c] -= b;
    }
    f_N[3 * i] = fr * pl.cx - vp * C * tx;
    f_N[3 * i + 1] = fr * pl.cy - vp * C * ty;
    f_N[3 * i + 2] = fz;
  }
}

}  // namespace fj::granular::gas
