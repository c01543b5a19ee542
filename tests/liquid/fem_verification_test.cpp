// Verification of the axisymmetric pressure-impulse FEM (docs/liquid.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "liquid/impulse.hpp"
#include "liquid/series.hpp"

using namespace fj::liquid;

namespace {
constexpr double kPi = std::numbers::pi;
double rate(double e_coarse, double e_fine) {
  return std::log2(e_coarse / e_fine);
}

// Manufactured solution, smooth and even in r: u = (1 + r^2) exp(0.7 z) + z^2 with R = 1.
double u_ex(double r, double z) {
  return (1 + r * r) * std::exp(0.7 * z) + z * z;
}
std::array<double, 2> grad_ex(double r, double z) {
  return {2 * r * std::exp(0.7 * z), 0.7 * (1 + r * r) * std::exp(0.7 * z) + 2 * z};
}
LaplaceData mms_data() {
  LaplaceData d;
  // s = -(1/r)(r u_r)_r - u_zz
  d.source = [](double r, double z) {
    return -4 * std::exp(0.7 * z) - 0.49 * (1 + r * r) * std::exp(0.7 * z) - 2;
  };
  d.bottom_flux = [](double r, double z) { return -grad_ex(r, z)[1]; };
  d.wall_flux = [](double r, double z) { return grad_ex(r, z)[0]; };
  d.surface_value = u_ex;
  return d;
}
}  // namespace

// (a) L2 and H1 rates with the r weight on a curved (theta = 30 deg) column: P1 (2, 1), P2 (3, 2);
// the recovered surface flux converges at least like h^p.
TEST(LiquidFem, ManufacturedSolutionRates) {
  auto prof = spherical_cap(1.0, 30 * kPi / 180);
  Column col{prof.get(), 0.8};
  for (int order : {1, 2}) {
    std::vector<FieldErrors> e;
    std::vector<double> ef;
    for (double h : {0.1, 0.05, 0.025}) {
      MeshParams mp{order, h, 0.5, 0.3};
      const auto s = solve_column(col, mp, mms_data(), {});
      e.push_back(field_errors(s.mesh, s.fem.u, u_ex, grad_ex));
      ef.push_back(surface_flux_error(s.mesh, s.fem, [](double r, double z) {
        // outward normal of the cap: from the sphere centre (0, zc) to the point
        const double Rc = 1 / std::cos(30 * kPi / 180), zc = 0.8 + Rc;
        const double nr = -r / Rc, nz = (zc - z) / Rc;  // outward = away from the liquid (up)
        const auto g = grad_ex(r, z);
        return g[0] * nr + g[1] * nz;
      }));
    }
    for (int l = 0; l + 1 < 3; ++l) {
      EXPECT_GT(rate(e[l].l2, e[l + 1].l2), order + 1 - 0.15) << "P" << order << " L2 level " << l;
      EXPECT_GT(rate(e[l].h1, e[l + 1].h1), order - 0.15) << "P" << order << " H1 level " << l;
    }
    // Surface flux: asymptotic rate between the two finest levels (pre-asymptotic on the first).
    EXPECT_GT(rate(ef[1], ef[2]), order - 0.15) << "P" << order << " flux";
    RecordProperty("order", order);
  }
}

// (b) flat surface, non-uniform bottom forcing dP/dn = 1 - r^2: FEM against the Bessel series.
TEST(LiquidFem, FlatSurfaceBesselSeries) {
  auto prof = spherical_cap(1.0, kPi / 2);
  const double h = 1.5;
  Column col{prof.get(), h};
  auto g = [](double r) { return (1 - r * r) * (1 - r * r); };  // g'(R) = 0: fast series
  const FlatSeries ser(1.0, h, g, 400);
  // The series itself: bottom flux reproduced (where it converges slowest, algebraically).
  for (double r : {0.0, 0.3, 0.7, 1.0}) EXPECT_NEAR(-ser.dPdz(r, 0.0), g(r), 1e-5) << r;
  LaplaceData d;
  d.bottom_flux = [&](double r, double) { return g(r); };
  MeshParams mp{2, 0.0125, 0.99, 0.15};
  const auto s = solve_column(col, mp, d, {});
  double emax_p = 0, emax_flux = 0;
  for (std::size_t i = 0; i < s.mesh.nodes.size(); i += 17) {  // a sample: the series is slow
    const Point2 q = s.mesh.nodes[i];
    emax_p = std::max(emax_p, std::abs(s.fem.u[i] - ser.P(q.r, q.z)));
  }
  for (std::size_t i = 0; i < s.mesh.surface_nodes.size(); ++i) {
    const Point2 q = s.mesh.nodes[s.mesh.surface_nodes[i]];
    emax_flux = std::max(emax_flux, std::abs(s.fem.surface_flux[i] - ser.surface_flux(q.r)));
  }
  EXPECT_LT(emax_p, 1e-6);
  EXPECT_LT(emax_flux, 1e-6);
  EXPECT_NEAR(-s.fem.surface_flux.front(), -ser.surface_flux(0.0), 1e-6);
}

// (c) flat surface, uniform forcing: f = 1 to roundoff, every surface velocity = U0, kinetic energy
// = the column's 1/2 M U0^2 (int r |grad P|^2 = h / 2 for R = 1).
TEST(LiquidFem, FlatUniformIsExact) {
  auto prof = spherical_cap(1.0, kPi / 2);
  for (int order : {1, 2}) {
    Column col{prof.get(), 2.0};
    const auto s = solve_impulse(col, MeshParams{order, 0.1, 0.99, 0.15}, {});
    EXPECT_NEAR(s.f, 1.0, 1e-11);
    for (double q : s.fem.surface_flux) EXPECT_NEAR(q, -1.0, 1e-10);
    EXPECT_NEAR(s.energy_m3, 1.0, 1e-10);
  }
}

// Kinetic energy by Green's identity: int r |grad P|^2 = int_bottom r P (dP/dn = 1).
TEST(LiquidFem, EnergyGreenIdentity) {
  auto prof = spherical_cap(1.0, 0.0);
  Column col{prof.get(), 2.0};
  const auto s = solve_impulse(col, MeshParams{2, 0.05, 0.99, 0.15}, {});
  EXPECT_NEAR(s.energy_m3, bottom_moment(s.mesh, s.fem.u), 1e-9 * s.energy_m3);
  EXPECT_GT(s.energy_m3, 0.5 * 2.0);  // focusing adds kinetic energy over the flat column
}

// The convergence study (focusjet converge) against the independent collocation, theta = 0: the
// P2 surface-velocity profile converges at P2's max-norm flux rate (2; pre-asymptotic 1.7 between
// h = 0.05 and 0.025 R, docs/liquid.md), the error away from the contact line (r <= 0.9 R) is no
// larger than on the whole surface, and f converges faster (graded apex).
TEST(LiquidFem, ConvergeStudyProfileRate) {
  auto p = spherical_cap(1.0, 0.0);
  const Column col{p.get(), 4.633803};
  double fref = 0;
  std::string what;
  const auto rows = converge_study(col, MeshParams{2, 0.05, 0.99, 0.15}, {}, 0, 2, &fref, &what);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NE(what.find("collocation"), std::string::npos);
  EXPECT_NEAR(fref, MeniscusCollocation(col, 100).focusing_factor(), 1e-10);
  const double rate_profile = std::log2(rows[0].err_profile / rows[1].err_profile);
  const double rate_f = std::log2(rows[0].err_f / rows[1].err_f);
  EXPECT_GT(rate_profile, 1.5);
  EXPECT_GT(rate_f, rate_profile);
  for (const auto& r : rows) EXPECT_LE(r.err_profile_inner, r.err_profile);
}

// (d) curved meniscus: FEM against the independent Bessel collocation, 1e-4 in f, for theta in
// {0, 30, 60} deg and liquid under the apex from 0.2 R to 14 R.
class LiquidCollocation : public ::testing::TestWithParam<std::tuple<double, double>> {};
TEST_P(LiquidCollocation, FocusingFactorAgrees) {
  const auto [theta_deg, depth] = GetParam();
  auto prof = spherical_cap(1.0, theta_deg * kPi / 180);
  Column col{prof.get(), depth};
  const MeniscusCollocation c140(col, 140), c200(col, 200);
  // The collocation is converged well below the comparison tolerance.
  EXPECT_LT(std::abs(c140.focusing_factor() - c200.focusing_factor()), 1e-6);
  const auto s = solve_impulse(col, MeshParams{2, 0.05, 0.99, 0.15}, {});
  EXPECT_NEAR(s.f, c200.focusing_factor(), 1e-4) << "theta " << theta_deg << " depth " << depth;
  RecordProperty("f_fem_minus_collocation", std::to_string(s.f - c200.focusing_factor()));
  EXPECT_GT(s.f, 1.0);
}
INSTANTIATE_TEST_SUITE_P(ThetaDepth, LiquidCollocation,
                         ::testing::Combine(::testing::Values(0.0, 30.0, 60.0),
                                            ::testing::Values(0.2, 1.0, 4.6, 14.0)));
