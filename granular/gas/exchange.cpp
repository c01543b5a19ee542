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

void cell_permeability(const ExchangeParams& prm, const std::vector<double>& eps,
                       const std::vector<double>& slip, const std::vector<double>& p_Pa,
                       std::vector<double>& k_m2, std::vector<double>& force_factor) {
  const std::size_t nc = eps.size();
  k_m2.assign(nc, 0.0);
  force_factor.assign(nc, 1.0);
  const double d = prm.grain_diameter_m, mu = prm.gas.viscosity_Pa_s;
  const double vp = std::numbers::pi / 6 * d * d * d;
  for (std::size_t c = 0; c < nc; ++c) {
    const double rho = prm.gas.density_kg_per_m3 * p_Pa[c] / prm.gas.ambient_pressure_Pa;
    const double e = std::min(eps[c], prm.porosity_cap);
    k_m2[c] = permeability_m2(e, d, rho, mu, slip[c]);
    if (eps[c] < 1) {
      const double cd = grain_drag_coefficient(eps[c], d, rho, mu, slip[c]);
      force_factor[c] = 1 + cd * k_m2[c] / (mu * eps[c] * vp);
    }
  }
}

void cell_slip(const PorePressure& gas, std::vector<double>& slip) {
  std::vector<double> gr, gz;
  gas.gradient(gr, gz);
  const auto& k = gas.permeability_m2();
  const auto& eps = gas.porosity();
  const double mu = gas.params().viscosity_Pa_s;
  slip.assign(gr.size(), 0.0);
  for (std::size_t c = 0; c < gr.size(); ++c)
    slip[c] = k[c] / (mu * eps[c]) * std::hypot(gr[c], gz[c]);
}

void grain_gas_forces(const CicKernel& k, const GrainView& g, const PorePressure& gas,
                      const std::vector<double>& force_factor, std::vector<double>& f_N,
                      std::vector<double>& cell_fr, std::vector<double>& cell_fz) {
  std::vector<double> gr, gz;
  gas.gradient(gr, gz);
  const std::size_t nc = gr.size();
  for (std::size_t c = 0; c < nc; ++c) {
    gr[c] *= force_factor[c];
    gz[c] *= force_factor[c];
  }
  f_N.assign(3 * g.n, 0.0);
  cell_fr.assign(nc, 0.0);
  cell_fz.assign(nc, 0.0);
  for (std::size_t i = 0; i < g.n; ++i) {
    if (g.skip && g.skip[i]) continue;
    const Polar pl = polar(g, i);
    const Stencil s = k.weights(pl.r, g.x[3 * i + 2]);
    const double vp = grain_volume(g.r[i]);
    double fr = 0, fz = 0;
    for (std::size_t q = 0; q < s.n; ++q) {  // each cell's share, and its reaction
      const double a = -vp * s.w[q] * gr[s.cell[q]], b = -vp * s.w[q] * gz[s.cell[q]];
      fr += a;
      fz += b;
      cell_fr[s.cell[q]] -= a;
      cell_fz[s.cell[q]] -= b;
    }
    f_N[3 * i] = fr * pl.cx;
    f_N[3 * i + 1] = fr * pl.cy;
    f_N[3 * i + 2] = fz;
  }
}

}  // namespace fj::granular::gas
