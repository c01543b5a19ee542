// focusjet cavitation: the tube's own impact (see tube_impact.hpp).
#include "liquid/cavitation/tube_impact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fj::liquid::cavitation {

double reissner_point_stiffness(double E_Pa, double nu, double h, double R_m) {
  return 4.0 * E_Pa * h * h / (R_m * std::sqrt(3.0 * (1.0 - nu * nu)));
}

double series_contact_force(double x, double K_H, double k_s) {
  if (!(x > 0)) return 0.0;
  double hi = K_H * x * std::sqrt(x);  // Hertz alone: the series force is below both limits
  if (std::isfinite(k_s)) hi = std::min(hi, k_s * x);
  double lo = 0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double F = 0.5 * (lo + hi);
    const double xs = std::pow(F / K_H, 2.0 / 3.0) + (std::isfinite(k_s) ? F / k_s : 0.0);
    (xs < x ? lo : hi) = F;
  }
  return 0.5 * (lo + hi);
}

TubeImpactResult tube_impact(const TubeImpactParams& p) {
  const double v = p.impact_speed_m_per_s, m = p.tube_mass_kg;
  if (!(v > 0) || !(m > 0) || !(p.hertz_K > 0) || !(p.shell_stiffness_N_per_m > 0))
    throw std::invalid_argument("tube_impact: speed, mass and stiffnesses must be > 0");
  const bool column = p.fill_height_m > 0;
  // One step dt = dz/c follows the characteristics exactly; the contact needs >= 4000 steps per
  // tau_est, the sum of the linear-spring half period pi sqrt(m/k_s) and the rigid-mass Hertz
  // duration 2.9432 x_max / v (x_max = (15 m v^2 / (12 K_H))^(2/5)), an upper bound of the
  // series contact's duration; the column gets at least that many cells.
  const double xh = std::pow(15.0 * m * v * v / (12.0 * p.hertz_K), 0.4);
  const double tau_est =
      std::numbers::pi * std::sqrt(m / p.shell_stiffness_N_per_m) + 2.9432 * xh / v;
  double dt = tau_est / 4000;
  int N = 0;
  if (column) {
    N = std::max({4, p.cells, static_cast<int>(std::ceil(p.fill_height_m / (p.c_m_per_s * dt)))});
    dt = p.fill_height_m / N / p.c_m_per_s;
  }
  const double Z = p.rho_kg_per_m3 * p.c_m_per_s, A = p.area_m2;
  std::vector<double> pp(N + 1, 0.0), uu(N + 1, 0.0), pn(N + 1, 0.0), un(N + 1, 0.0);
  double x = 0, dv = 0, gap = 0, t = 0;
  TubeImpactResult res;
  std::vector<double> ts{0.0}, as{0.0}, dvs{0.0};
  bool in_contact = false;
  const long max_steps = static_cast<long>(100 * tau_est / dt) + 10;
  for (long step = 0; step < max_steps; ++step) {
    const double F = series_contact_force(x, p.hertz_K, p.shell_stiffness_N_per_m);
    double dv_new = dv + dt * F / m;
    if (column) {
      for (int j = 1; j < N; ++j) {  // interior: C+ from j - 1, C- from j + 1
        const double Cp = pp[j - 1] + Z * uu[j - 1], Cn = pp[j + 1] - Z * uu[j + 1];
        pn[j] = 0.5 * (Cp + Cn);
        un[j] = (Cp - Cn) / (2 * Z);
      }
      pn[N] = 0;  // free surface
      un[N] = (pp[N - 1] + Z * uu[N - 1]) / Z;
      const double Cm = pp[1] - Z * uu[1];  // C- arriving at the bottom
      const double pc = p.p_cav_Pa - p.p_ref_Pa;
      bool attached = gap <= 0;
      if (attached) {  // p0 = Cm + Z dv_new and m (dv_new - dv)/dt = F - A p0, implicit in p0
        const double az = dt * A / m;
        dv_new = (dv + dt * F / m - az * Cm) / (1 + az * Z);
        pn[0] = Cm + Z * dv_new;
        un[0] = dv_new;
        attached = pn[0] >= pc;
        if (!attached) res.column_separated = true;
      }
      if (!attached) {  // cavity at p_cav between bottom and liquid
        pn[0] = pc;
        dv_new = dv + dt * (F - A * pc) / m;
        un[0] = (pc - Cm) / Z;
        gap = std::max(0.0, gap + dt * (un[0] - dv_new));
      }
      pp.swap(pn);
      uu.swap(un);
    }
    const double a = (dv_new - dv) / dt;
    res.floor_impulse_N_s += F * dt;
    if (column) res.bottom_pressure_impulse_N_s += A * pp[0] * dt;
    x += dt * (v - 0.5 * (dv + dv_new));
    dv = dv_new;
    t += dt;
    if (F > 0) {
      in_contact = true;
      const double xs = F / p.shell_stiffness_N_per_m;
      res.peak_force_N = std::max(res.peak_force_N, F);
      res.max_shell_deflection_m = std::max(res.max_shell_deflection_m, xs);
      res.max_hertz_approach_m =
          std::max(res.max_hertz_approach_m, std::pow(F / p.hertz_K, 2.0 / 3.0));
    }
    ts.push_back(t);
    as.push_back(a);
    dvs.push_back(dv);
    if (in_contact && x <= 0) {
      res.contact_duration_s = t;
      res.rebound_m_per_s = dv - v;
      std::ostringstream src;
      src << "tube impact (Hertz K_H = " << p.hertz_K
          << " N/m^1.5 in series with the shell k_s = " << p.shell_stiffness_N_per_m
          << " N/m, tube " << m << " kg, 1-D column of " << p.fill_height_m << " m coupled)";
      res.loading = make_loading(ts, as, src.str());
      res.loading.dv_m_per_s = dvs;  // the integrator's own velocity, not the trapezoid of a
      if (column) {
        const double dz = p.fill_height_m / N;
        for (int j = 0; j <= N; ++j)
          res.liquid_momentum_N_s +=
              p.rho_kg_per_m3 * A * uu[j] * dz * (j == 0 || j == N ? 0.5 : 1);
      }
      res.loading.impact_speed_m_per_s = v;
      return res;
    }
  }
  throw std::runtime_error("tube_impact: the contact did not end within 100 contact durations");
}

}  // namespace fj::liquid::cavitation
