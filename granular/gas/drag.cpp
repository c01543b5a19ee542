// focusjet granular gas: the Gidaspow / Huilin-Gidaspow exchange coefficient (see drag.hpp).
#include "granular/gas/drag.hpp"

#include <cmath>
#include <numbers>

namespace fj::granular::gas {

namespace {

/// The Huilin-Gidaspow switch: 0 in the dense bed, 1 in the dilute suspension.
double dilute_share(double eps) {
  return 0.5 + std::atan(262.5 * (eps - 0.8)) / std::numbers::pi;
}

/// Schiller-Naumann C_D Re / 24 at Reynolds number Re (0.44 Re / 24 above Re = 1000).
double drag_factor(double re) {
  return re < 1000 ? 1 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24;
}

}  // namespace

double exchange_coefficient(double eps, double d_m, double rho_g, double mu, double slip) {
  const double s = 1 - eps;
  const double ergun = 150 * s * s * mu / (eps * d_m * d_m) + 1.75 * s * rho_g * slip / d_m;
  // 3/4 C_D eps s rho |w| eps^-2.65 / d with C_D = 24 / Re f(Re), Re = eps rho d |w| / mu
  const double re = eps * rho_g * d_m * slip / mu;
  const double wen_yu = 18 * mu * s * drag_factor(re) * std::pow(eps, -2.65) / (d_m * d_m);
  const double phi = dilute_share(eps);
  return (1 - phi) * ergun + phi * wen_yu;
}

double grain_drag_coefficient(double eps, double d_m, double rho_g, double mu, double slip) {
  const double vp = std::numbers::pi / 6 * d_m * d_m * d_m;
  const double s = 1 - eps;
  // beta / (1 - eps), written without the division so that it stays finite at eps -> 1
  const double ergun = 150 * s * mu / (eps * d_m * d_m) + 1.75 * rho_g * slip / d_m;
  const double re = eps * rho_g * d_m * slip / mu;
  const double wen_yu = 18 * mu * drag_factor(re) * std::pow(eps, -2.65) / (d_m * d_m);
  const double phi = dilute_share(eps);
  return vp * ((1 - phi) * ergun + phi * wen_yu);
}

double permeability_m2(double eps, double d_m, double rho_g, double mu, double slip) {
  return eps * eps * mu / exchange_coefficient(eps, d_m, rho_g, mu, slip);
}

double ergun_permeability_m2(double eps, double d_m) {
  const double s = 1 - eps;
  return eps * eps * eps * d_m * d_m / (150 * s * s);
}

}  // namespace fj::granular::gas
