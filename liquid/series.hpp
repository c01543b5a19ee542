// focusjet liquid: independent (non-FEM) solutions of the pressure-impulse problem, used to verify
// the FEM.
//
// Both expand P in the separated solutions of the axisymmetric Laplace equation in a cylinder that
// satisfy the side-wall condition dP/dr = 0 at r = R exactly: J0(k_n r) with J1(k_n R) = 0
// (Cooker & Peregrine 1995 use the same eigenfunctions for the impact of a liquid column).
//  - FlatSeries: flat free surface z = h with P = 0 and a non-uniform bottom flux dP/dn = g(r):
//    P = g0 (h - z) + sum_n g_n J0(k_n r) sinh(k_n (h - z)) / (k_n cosh(k_n h)), g0 and g_n the
//    Fourier-Bessel coefficients of g (computed by GSL adaptive quadrature).
//  - MeniscusCollocation: curved meniscus, uniform bottom flux dP/dn = rho U0 (here 1):
//    P = c0 - z + sum_n a_n J0(k_n r) cosh(k_n z) / cosh(k_n z_w) satisfies the bottom and the
//    wall exactly; c0, a_n minimise the discrete least-squares residual of P = 0 at collocation
//    points on the meniscus (Householder QR with column pivoting).
// Zeros of J1 and Bessel functions from GSL.
#pragma once

#include <functional>
#include <vector>

#include "liquid/geometry.hpp"

namespace fj::liquid {

/// k_n R = the n-th positive zero of J1 (n >= 1).
double j1_zero(int n);

class FlatSeries {
 public:
  /// Radius R [m], liquid height h [m], bottom flux g(r) (dP/dn, outward normal -e_z), n modes.
  FlatSeries(double radius_m, double height_m, const std::function<double(double)>& g,
             int modes = 200);
  double P(double r, double z) const;
  /// dP/dz at (r, z).
  double dPdz(double r, double z) const;
  /// Outward (upward) normal derivative on the free surface z = h.
  double surface_flux(double r) const { return dPdz(r, h_); }
  double g0() const { return g0_; }

 private:
  double h_, g0_ = 0;
  std::vector<double> k_, gn_;
};

class MeniscusCollocation {
 public:
  /// Bottom flux dP/dn = 1 (so P is in units of rho U0 [m]); `modes` Bessel modes, 4x as many
  /// collocation points.
  MeniscusCollocation(const Column& col, int modes);
  double P(double r, double z) const;
  /// (dP/dr, dP/dz).
  std::array<double, 2> grad(double r, double z) const;
  /// f = du_z(apex) / U0 = -dP/dz at the apex.
  double focusing_factor() const;
  /// Root-mean-square of P on a fine sampling of the meniscus (relative to the column depth).
  double residual_rms() const { return rms_; }

 private:
  double R_, za_, zw_, c0_ = 0, rms_ = 0;
  std::vector<double> k_, a_;
};

}  // namespace fj::liquid
