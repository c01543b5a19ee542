// Independent reference for the DEM tests: the damped Hertz normal impact ODE integrated by RK4
// with a tiny step (LIGGGHTS damping gamma_n = -2 sqrt(5/6) beta sqrt(2 Y* sqrt(R* d) m*)).
#pragma once

#include <cmath>

namespace fj::granular::test {

struct ImpactRef {
  double restitution, max_force_N, max_overlap_m, duration_s;
};

inline ImpactRef damped_hertz_impact(double Y, double R, double m, double e, double v) {
  const double l = e >= 1 ? 0.0 : std::log(e);
  const double beta = e >= 1 ? 0.0 : l / std::sqrt(l * l + M_PI * M_PI);
  auto acc = [&](double d, double dv) {
    if (d <= 0) return 0.0;
    const double kn = 4.0 / 3.0 * Y * std::sqrt(R * d);
    const double g = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * Y * std::sqrt(R * d) * m);
    return -(kn * d + g * dv) / m;
  };
  const double tH = 2.868 * std::pow(m * m / (R * Y * Y * v), 0.2);
  const double h = tH / 200000.0;
  double d = 0, dv = v, t = 0, fmax = 0, dmax = 0;
  while (true) {
    const double k1x = dv, k1v = acc(d, dv);
    const double k2x = dv + 0.5 * h * k1v, k2v = acc(d + 0.5 * h * k1x, k2x);
    const double k3x = dv + 0.5 * h * k2v, k3v = acc(d + 0.5 * h * k2x, k3x);
    const double k4x = dv + h * k3v, k4v = acc(d + h * k3x, k4x);
    d += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    dv += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
    if (d <= 0) break;
    dmax = std::max(dmax, d);
    fmax = std::max(fmax, -m * acc(d, dv));
  }
  return {-dv / v, fmax, dmax, t};
}

}  // namespace fj::granular::test
