// Verification of the interior velocity field (liquid/jet/jet.hpp, velocity_grid): the exact
// harmonic field phi = J0(k r) cosh(k z) with J1(k R) = 0 (no flux on the wall, and on the
// bottom z = 0 through the image) given on a spherical-cap (theta = 0) free surface; the grid
// velocity grad(phi) from the Green's representation formula against u_r = -k J1(k r) cosh(k z),
// u_z = k J0(k r) sinh(k z), at the cell centres farther than 0.1 R from the free surface.
// Converges with the surface resolution (BEM O(h^2), docs/jet.md).
#include <cmath>
#include <cstdio>

#include <gsl/gsl_sf_bessel.h>
#include <gtest/gtest.h>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

namespace {

struct Err {
  double max_rel = 0;
  int inside = 0, checked = 0;
};

Err grid_error(int n) {
  JetParams p;
  p.R_m = 7.1e-3;
  p.fill_height_m = 10e-3;
  p.wall_h_over_R = 0.1;
  const Curve c = spherical_cap(p.R_m, p.fill_height_m, 0.0, n);
  const double k = gsl_sf_bessel_zero_J1(2) / p.R_m;
  std::vector<double> phi(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    phi[i] = gsl_sf_bessel_J0(k * c.r[i]) * std::cosh(k * c.z[i]);
  const VelocityGrid g = velocity_grid(p, c, phi, 10);
  Err e;
  double umax = 0;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i) {
      const double r = g.r_m[i], z = g.z_m[j];
      umax = std::max(umax, std::hypot(k * gsl_sf_bessel_J1(k * r) * std::cosh(k * z),
                                       k * gsl_sf_bessel_J0(k * r) * std::sinh(k * z)));
    }
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i) {
      const std::size_t m = static_cast<std::size_t>(j) * g.nr + i;
      if (!g.inside[m]) continue;
      ++e.inside;
      const double r = g.r_m[i], z = g.z_m[j];
      double dmin = 1e300;  // distance to the free surface markers
      for (std::size_t q = 0; q < c.size(); ++q)
        dmin = std::min(dmin, std::hypot(r - c.r[q], z - c.z[q]));
      if (dmin < 0.1 * p.R_m) continue;
      ++e.checked;
      const double ur = -k * gsl_sf_bessel_J1(k * r) * std::cosh(k * z);
      const double uz = k * gsl_sf_bessel_J0(k * r) * std::sinh(k * z);
      e.max_rel = std::max(e.max_rel, std::hypot(g.ur[m] - ur, g.uz[m] - uz) / umax);
    }
  return e;
}

}  // namespace

TEST(JetGrid, InteriorVelocityOfExactHarmonicField) {
  const Err a = grid_error(20), b = grid_error(40), c = grid_error(80);
  std::printf(
      "interior velocity: max rel error %.3e / %.3e / %.3e at n = 20 / 40 / 80 (%d of %d "
      "cells checked)\n",
      a.max_rel, b.max_rel, c.max_rel, c.checked, c.inside);
  EXPECT_GT(c.checked, 40);
  EXPECT_LT(c.max_rel, 1e-4);
  EXPECT_LT(c.max_rel, 0.5 * a.max_rel);  // converges with the surface resolution
}

TEST(JetGrid, OutsideTheLiquidIsMaskedAndFlatImpulseIsUniform) {
  // Flat surface at t = 0+: phi = -U0 z_cl everywhere on it and no flux elsewhere, so the
  // tube-frame velocity is zero inside (the whole column stops with the tube).
  JetParams p;
  p.R_m = 7.1e-3;
  p.fill_height_m = 10e-3;
  Curve c = flat_meniscus(p.R_m, p.fill_height_m, 20);
  c.z[0] += 1e-3;  // a bump on the axis makes the top cells straddle the surface
  std::vector<double> phi(c.size(), -0.77 * p.fill_height_m);
  const VelocityGrid g = velocity_grid(p, c, phi, 8);
  int in = 0, out = 0;
  double umax = 0;
  for (std::size_t m = 0; m < g.inside.size(); ++m) {
    if (g.inside[m]) {
      ++in;
      umax = std::max(umax, std::hypot(g.ur[m], g.uz[m]));
    } else {
      ++out;
      EXPECT_EQ(g.ur[m], 0.0);
      EXPECT_EQ(g.uz[m], 0.0);
    }
  }
  std::printf("flat: %d inside, %d masked, max |u| = %.3e m/s\n", in, out, umax);
  EXPECT_GT(in, 8 * 10);
  EXPECT_GT(out, 0);
  EXPECT_LT(umax, 1e-6);
}
