// focusjet: the free surface as a chain of markers in the meridian plane (axis -> contact line).
//
// Derivatives along the arc length use 5-point Lagrange stencils (Fornberg 1988 weights) with the
// mirror image across the axis (r odd, z and phi even), so the axis needs no special case; the
// mean curvature is div n = kappa_1 + n_r / r with the second principal curvature's limit at the
// axis (kappa_2 -> kappa_1). Markers are redistributed by arc length with a spacing set by the
// local curvature (Dommermuth & Yue 1987; Oguz & Prosperetti 1993) and interpolated with cubic
// Hermite polynomials. Initial menisci: flat, spherical cap of the contact angle (the free-fall,
// zero-gravity equilibrium) or the Young-Laplace meniscus under an effective gravity.
#pragma once

#include <string>
#include <vector>

namespace fj::liquid::jet {

struct Curve {
  std::vector<double> r, z;  ///< markers [m], r[0] = 0 on the axis, r.back() = R at the wall
  std::size_t size() const { return r.size(); }
};

/// Cumulative chord length from the axis [m].
std::vector<double> arclength(const Curve& c);

/// First and second derivatives with respect to arc length of a nodal function `f` on the curve
/// (`odd` = true for r-like data across the axis, false for z, phi).
void derivatives(const std::vector<double>& s, const std::vector<double>& f, bool odd,
                 std::vector<double>& d1, std::vector<double>& d2);

struct Geometry {
  std::vector<double> s, nr, nz, tr, tz;  ///< arc length, outward unit normal, unit tangent
  std::vector<double> kappa;              ///< div n = kappa_1 + kappa_2 [1/m]
  std::vector<double> kappa_abs_max;      ///< max(|kappa_1|, |kappa_2|) [1/m]
};
Geometry geometry(const Curve& c);

struct Redistribution {
  double h_max_m;            ///< largest marker spacing [m]
  double h_min_m;            ///< smallest marker spacing [m]
  double points_per_radian;  ///< spacing <= 1 / (points_per_radian |kappa|)
};
/// Resamples the curve and the nodal fields `fields` (even across the axis) by arc length.
void redistribute(Curve& c, std::vector<std::vector<double>*> fields, const Redistribution& p);

/// Initial menisci with the contact line at (R, z_cl).
Curve flat_meniscus(double R, double z_cl, int n);
/// Spherical cap meeting the wall at contact angle theta [rad] (theta = pi/2 is flat).
Curve spherical_cap(double R, double z_cl, double theta_rad, int n);
/// Static Young-Laplace meniscus, effective gravity g [m/s^2], capillary length from
/// sigma/(rho g); shooting on the apex curvature. Throws std::runtime_error if it fails.
Curve young_laplace(double R, double z_cl, double theta_rad, double g_m_per_s2,
                    double sigma_N_per_m, double rho_kg_per_m3, int n);

}  // namespace fj::liquid::jet
