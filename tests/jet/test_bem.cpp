// Verification of the axisymmetric BEM Laplace solver in the tube (liquid/jet/bem.hpp):
// elliptic integrals against GSL, exact harmonic fields (phi = z, r^2 - 2 z^2, J0(k r) cosh(k z)
// with J1(k R) = 0) on flat and curved free surfaces with observed convergence rates, and the
// pressure-impulse apex velocity (flat surface: f = 1; hemisphere: Antkowiak et al. 2007).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>

#include <gsl/gsl_sf_bessel.h>
#include <gsl/gsl_sf_ellint.h>
#include <gtest/gtest.h>

#include "liquid/jet/bem.hpp"
#include "liquid/jet/jet.hpp"
#include "liquid/jet/surface.hpp"

using namespace fj::liquid::jet;

namespace {

constexpr double kR = 7.1e-3, kL = 20e-3;

struct Exact {
  std::function<double(double, double)> phi, dr, dz;
};

Exact field(int which) {
  if (which == 0)
    return {[](double, double z) { return z; }, [](double, double) { return 0.0; },
            [](double, double) { return 1.0; }};
  if (which == 1)
    return {[](double r, double z) { return (r * r - 2 * z * z) / (kR * kR); },
            [](double r, double) { return 2 * r / (kR * kR); },
            [](double, double z) { return -4 * z / (kR * kR); }};
  const double k = gsl_sf_bessel_zero_J1(2) / kR;  // first nonzero root of J1
  return {[k](double r, double z) {
            return gsl_sf_bessel_J0(k * r) * std::cosh(k * z) / std::cosh(k * kL);
          },
          [k](double r, double z) {
            return -k * gsl_sf_bessel_J1(k * r) * std::cosh(k * z) / std::cosh(k * kL);
          },
          [k](double r, double z) {
            return k * gsl_sf_bessel_J0(k * r) * std::sinh(k * z) / std::cosh(k * kL);
          }};
}

/// Max error of dphi/dn on the surface (r <= 0.8 R) (scaled by max |grad phi|) and of phi on the
/// Neumann nodes.
std::pair<double, double> errors(int which, bool curved, int n, bool image) {
  const Exact ex = field(which);
  const double theta = 40 * std::numbers::pi / 180;
  const Curve c = curved ? spherical_cap(kR, kL, theta, n) : flat_meniscus(kR, kL, n);
  BemProblem p;
  p.R = kR;
  p.image_bottom = image;
  for (std::size_t i = 0; i < c.size(); ++i) {
    p.surface.push_back({c.r[i], c.z[i]});
    p.phi_s.push_back(ex.phi(c.r[i], c.z[i]));
  }
  // Wall and bottom as finely resolved as the surface (the wall data limit the flux accuracy).
  p.wall_nodes = std::max(4, static_cast<int>(4 * n * kL / kR / 1.4));
  p.bottom_nodes = 4 * n;
  p.flux = [&ex](double r, double z, double nr, double nz) {
    return ex.dr(r, z) * nr + ex.dz(r, z) * nz;
  };
  const BemSolution s = solve(p);
  double eq = 0, ep = 0, scale = 0, pscale = 0;
  const double a = kR / std::cos(theta), zc = kL + kR * std::tan(theta);
  for (std::size_t i = 0; i < s.n_surface; ++i) {
    const double r = c.r[i], z = c.z[i];
    double nr = 0, nz = 1;
    if (curved) {
      nr = -r / a;
      nz = (zc - z) / a;
    }
    const double q = ex.dr(r, z) * nr + ex.dz(r, z) * nz;
    if (r > 0.8 * kR) continue;  // judged a little inside the contact-line corner (DESIGN.md)
    eq = std::max(eq, std::abs(s.q_s[i] - q));
    scale = std::max(scale, std::hypot(ex.dr(r, z), ex.dz(r, z)));
  }
  for (std::size_t i = s.n_surface; i < s.nodes.size(); ++i) {
    ep = std::max(ep, std::abs(s.phi[i] - ex.phi(s.nodes[i].r, s.nodes[i].z)));
    pscale = std::max(pscale, std::abs(ex.phi(s.nodes[i].r, s.nodes[i].z)));
  }
  return {eq / scale, ep / std::max(pscale, 1e-300)};
}

}  // namespace

TEST(JetBem, EllipticIntegralsMatchGsl) {
  for (double m : {0.0, 0.1, 0.5, 0.9, 0.99, 0.999999}) {
    const double k = std::sqrt(m);
    EXPECT_NEAR(ellip_K(m), gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE), 5e-8) << m;
    EXPECT_NEAR(ellip_E(m), gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE), 5e-8) << m;
  }
}

TEST(JetBem, ExactHarmonicFieldsConverge) {
  const char* names[] = {"z", "r^2-2z^2", "J0 cosh"};
  for (int which = 0; which < 3; ++which)
    for (int curved = 0; curved < 2; ++curved)
      for (int image = 0; image < 2; ++image) {
        if (image && which == 0) continue;  // phi = z has a bottom flux: not an image field
        double prev_q = 0, prev_p = 0;
        for (int n : {16, 32, 64}) {
          const auto [eq, ep] = errors(which, curved, n, image);
          std::printf("%-9s %-6s %-6s n=%3d  err_q=%.3e  err_phi=%.3e", names[which],
                      curved ? "curved" : "flat", image ? "image" : "bottom", n, eq, ep);
          if (prev_q > 0) {
            const double rq = std::log2(prev_q / eq), rp = std::log2(prev_p / ep);
            std::printf("  rate_q=%.2f rate_phi=%.2f", rq, rp);
            if (which != 0 || curved) {  // phi = z on a flat surface is exact (below)
              // Linear elements: phi and the surface flux converge O(h^2) (the flux judged
              // inside r <= 0.8 R; at the contact-line corner itself it is O(h), docs/jet.md).
              EXPECT_GT(rp, 1.8) << names[which] << " n=" << n;
              if (eq > 1e-5) {  // above the quadrature floor
                EXPECT_GT(rq, 1.8) << names[which] << " n=" << n;
              }
            }
          }
          std::printf("\n");
          if (n == 64) {
            EXPECT_LT(eq, 1.5e-3) << names[which];
            EXPECT_LT(ep, 2e-3) << names[which];
          }
          if (which == 0 && !curved) {  // a linear field is represented exactly
            EXPECT_LT(eq, 1e-5);
            EXPECT_LT(ep, 1e-6);
          }
          prev_q = eq;
          prev_p = ep;
        }
      }
}

TEST(JetBem, ApexVelocityPressureImpulse) {
  for (double theta_deg : {90.0, 0.0, 30.0, 60.0}) {
    double prev = 0, prev_d = 0;
    double rate = 0;
    for (int n : {20, 40, 80}) {
      JetParams p;
      p.R_m = kR;
      p.fill_height_m = 40e-3;
      p.theta_rad = theta_deg * std::numbers::pi / 180;
      p.wall_h_over_R = 1.0 / n;
      const Curve c = spherical_cap(kR, p.fill_height_m, p.theta_rad, n);
      const double f = 1 + apex_velocity_tube_over_U0(p, c);
      std::printf("theta=%4.0f n=%4d f=%.6f", theta_deg, n, f);
      if (prev != 0) {
        std::printf("  diff=%.2e", f - prev);
        if (prev_d != 0) {
          rate = std::log2(std::abs(prev_d / (f - prev)));
          std::printf(" rate=%.2f", rate);
        }
        prev_d = f - prev;
      }
      std::printf("\n");
      prev = f;
    }
    if (theta_deg == 90.0) {
      // Flat surface, uniform forcing: the liquid stops with the tube, f = 1 exactly.
      EXPECT_NEAR(prev, 1.0, 1e-9);
    } else {
      EXPECT_GT(rate, 1.8) << theta_deg;          // second order in the surface spacing
      const double f_extrap = prev + prev_d / 3;  // Richardson, O(h^2)
      EXPECT_NEAR(prev, f_extrap, 1e-3) << theta_deg;
      if (theta_deg == 0.0) {
        // Hemispherical meniscus, deep column: f ~ 1.8 (Antkowiak et al. 2007); our
        // converged value 1.8094 (n = 160 gives 1.809441) is the reference for the FEM.
        EXPECT_NEAR(f_extrap, 1.8094, 5e-4);
      }
      // Flow focusing: a curved meniscus always exceeds the flat one and the hemisphere most.
      EXPECT_GT(prev, 1.0);
    }
  }
}
