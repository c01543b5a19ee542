// focusjet cavitation: 1-D column acoustics (see acoustics.hpp).
#include "liquid/cavitation/acoustics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fj::liquid::cavitation {

double korteweg_speed(double c, double rho, double D, double e, double E) {
  const double K = rho * c * c;
  return c / std::sqrt(1.0 + K * D / (E * e));
}

double interp_linear(const std::vector<double>& x, const std::vector<double>& y, double t) {
  if (x.empty()) return 0.0;
  if (t <= x.front()) return y.front();
  if (t >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double w = (t - x[i - 1]) / (x[i] - x[i - 1]);
  return (1 - w) * y[i - 1] + w * y[i];
}

double ColumnResult::p_bottom_at(double t) const {
  return interp_linear(t_s, p_bottom_Pa, t);
}
double ColumnResult::cavity_thickness_at(double t) const {
  return interp_linear(t_s, cavity_thickness_m, t);
}

double ColumnResult::impulse_Pa_s(double t, double p_ref) const {
  double I = 0;
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    if (t_s[i - 1] >= t) break;
    const double t1 = std::min(t_s[i], t);
    const double p1 = t1 < t_s[i] ? p_bottom_at(t1) : p_bottom_Pa[i];
    I += 0.5 * (p_bottom_Pa[i - 1] + p1 - 2 * p_ref) * (t1 - t_s[i - 1]);
  }
  return I;
}

ColumnResult simulate_column(const ColumnParams& P, const std::function<double(double)>& dv) {
  if (P.cells < 2) throw std::invalid_argument("column needs at least 2 cells");
  const int N = P.cells;
  const std::size_t n_nodes = static_cast<std::size_t>(N) + 1;
  const double Z = P.rho_kg_per_m3 * P.c_m_per_s;
  const double ZZb = std::isinf(P.bottom_impedance) ? 0.0 : Z / P.bottom_impedance;
  const double inv_Zb = std::isinf(P.bottom_impedance) ? 0.0 : 1.0 / P.bottom_impedance;
  ColumnResult R;
  R.dz_m = P.length_m / N;
  R.dt_s = R.dz_m / P.c_m_per_s;
  const long steps = static_cast<long>(std::ceil(P.t_end_s / R.dt_s));
  const long snap_every = std::max(1L, steps / std::max(1, P.max_snapshots));
  for (std::size_t i = 0; i < n_nodes; ++i) R.z_m.push_back(static_cast<double>(i) * R.dz_m);
  std::vector<double> p(n_nodes, 0.0), u(n_nodes, 0.0), pn(n_nodes), un(n_nodes);
  const double p_cav_rel = P.p_cav_Pa - P.p_ref_Pa;
  bool open = false;  // cavity at the bottom
  double gap = 0.0, rel_old = 0.0;
  R.peak_pressure_Pa = R.min_pressure_Pa = P.p_ref_Pa;
  R.t_s.reserve(static_cast<std::size_t>(steps) + 1);
  R.t_s.push_back(0.0);
  R.p_bottom_Pa.push_back(P.p_ref_Pa);
  R.cavity_thickness_m.push_back(0.0);
  R.u_surface_m_per_s.push_back(0.0);
  const auto snapshot = [&](double t) {
    R.snapshot_t_s.push_back(t);
    for (double x : p) R.p_field_Pa.push_back(x + P.p_ref_Pa);
  };
  snapshot(0.0);
  for (long n = 1; n <= steps; ++n) {
    const double t = static_cast<double>(n) * R.dt_s;
    for (std::size_t i = 1; i + 1 < n_nodes; ++i) {
      const double cp = p[i - 1] + Z * u[i - 1], cm = p[i + 1] - Z * u[i + 1];
      pn[i] = 0.5 * (cp + cm);
      un[i] = (cp - cm) / (2 * Z);
    }
    // Free surface: p' = 0.
    pn[N] = 0.0;
    un[N] = (p[N - 1] + Z * u[N - 1]) / Z;
    // Bottom.
    const double cm = p[1] - Z * u[1];
    const double dvt = dv(t);
    if (!open) {
      pn[0] = (cm + Z * dvt) / (1.0 + ZZb);
      un[0] = dvt - pn[0] * inv_Zb;
      if (pn[0] < p_cav_rel) {
        open = true;
        gap = 0.0;
        rel_old = 0.0;
        R.separated = true;
        ++R.separations;
        if (R.first_separation_s < 0) R.first_separation_s = t;
      }
    }
    if (open) {
      pn[0] = p_cav_rel;
      un[0] = (pn[0] - cm) / Z;
      const double rel = un[0] - (dvt - pn[0] * inv_Zb);  // liquid minus wall velocity
      gap += 0.5 * (rel + rel_old) * R.dt_s;
      rel_old = rel;
      if (gap <= 0.0) {  // the column has come back onto the wall: rejoining
        gap = 0.0;
        open = false;
        pn[0] = (cm + Z * dvt) / (1.0 + ZZb);
        un[0] = dvt - pn[0] * inv_Zb;
        if (R.first_rejoin_s < 0) R.first_rejoin_s = t;
      }
    }
    std::swap(p, pn);
    std::swap(u, un);
    for (double x : p) {
      R.peak_pressure_Pa = std::max(R.peak_pressure_Pa, x + P.p_ref_Pa);
      R.min_pressure_Pa = std::min(R.min_pressure_Pa, x + P.p_ref_Pa);
    }
    if (R.first_rejoin_s >= 0)
      R.second_pulse_peak_Pa = std::max(R.second_pulse_peak_Pa, p[0] + P.p_ref_Pa);
    R.max_cavity_thickness_m = std::max(R.max_cavity_thickness_m, gap);
    R.t_s.push_back(t);
    R.p_bottom_Pa.push_back(p[0] + P.p_ref_Pa);
    R.cavity_thickness_m.push_back(gap);
    R.u_surface_m_per_s.push_back(u[N]);
    if (n % snap_every == 0) snapshot(t);
  }
  return R;
}

}  // namespace fj::liquid::cavitation
