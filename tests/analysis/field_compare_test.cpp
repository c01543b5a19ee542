// Field comparison (analysis/field_compare.hpp): interpolation of the pressure-impulse field and
// the DEM-against-potential-flow comparison on fields with known answers.
#include "analysis/field_compare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using fj::analysis::Grain;
using fj::analysis::ImpulseField;

/// A structured triangulation of the column r in [0, R], z in [0, L] with a flat surface at L,
/// carrying the linear field du = (a r, b + c z).
ImpulseField linear_column(double R, double L, double a, double b, double c, int n = 12) {
  ImpulseField f;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double r = R * i / n, z = L * j / n;
      f.node_rz_m.push_back({r, z});
      f.du_m_per_s.push_back({a * r, b + c * z});
    }
  auto id = [&](int i, int j) { return static_cast<std::int64_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      f.corners.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.corners.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  for (int i = 0; i <= n; ++i) {
    f.surface_r_m.push_back(R * i / n);
    f.surface_z_m.push_back(L);
  }
  f.U0_m_per_s = 1.0;
  return f;
}

TEST(FieldCompare, LinearFieldIsInterpolatedExactly) {
  const auto f = linear_column(7.1e-3, 40e-3, 30.0, 1.0, 12.0);
  std::array<double, 2> du{};
  ASSERT_TRUE(fj::analysis::interpolate_impulse(f, 3.3e-3, 17.7e-3, du));
  EXPECT_NEAR(du[0], 30.0 * 3.3e-3, 1e-12);
  EXPECT_NEAR(du[1], 1.0 + 12.0 * 17.7e-3, 1e-12);
  EXPECT_FALSE(fj::analysis::interpolate_impulse(f, 3.3e-3, 41e-3, du));  // above the liquid
  EXPECT_FALSE(fj::analysis::interpolate_impulse(f, 7.2e-3, 10e-3, du));  // outside the wall
}

/// Grains filling the scaled column (radius Rd, fill Ld) with the same field in tube units,
/// shifted by -U0 e_z (the tube frame the DEM writes).
std::vector<Grain> grains_of(double Rd, double Ld, double R, double a, double b, double c,
                             double sign, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Grain> g;
  const double L = Ld / Rd * R;  // real fill height for the same aspect ratio
  while (static_cast<int>(g.size()) < n) {
    const double x = Rd * (2 * u(rng) - 1), y = Rd * (2 * u(rng) - 1), z = Ld * u(rng);
    const double r = std::hypot(x, y);
    if (r > Rd) continue;
    // the point in the real tube: same xi = r / R, same depth below the fill in radii
    const double zr = L - (Ld - z) / Rd * R;
    const double vr = sign * a * r / Rd * R, vz = sign * (b + c * zr) - 1.0;
    g.push_back({x, y, z, r > 0 ? vr * x / r : 0, r > 0 ? vr * y / r : 0, vz, 1.0});
  }
  return g;
}

TEST(FieldCompare, SameFieldCorrelatesAndOppositeFieldAnticorrelates) {
  const double R = 7.1e-3, L = 40e-3, Rd = 0.45e-3, Ld = L / R * Rd;
  const double a = 40.0, b = 0.2, c = 30.0;
  const auto liq = linear_column(R, L, a, b, c);
  fj::analysis::FieldCompareParams p;
  p.liquid_radius_m = R;
  p.liquid_fill_m = L;
  p.dem_radius_m = Rd;
  p.dem_fill_m = Ld;
  p.U0_m_per_s = 1.0;
  p.kernel_width_m = 20e-6;  // narrow: the linear field is reproduced up to the kernel's edge
  p.band_over_R = 1.5;
  p.n_r = 10;
  p.n_z = 10;
  const auto same =
      fj::analysis::compare_impulse_with_dem(liq, grains_of(Rd, Ld, R, a, b, c, +1, 200000, 3), p);
  ASSERT_GT(same.cmp.n_points, 20u);
  EXPECT_GT(same.cmp.correlation, 0.99);
  EXPECT_GT(same.cmp.correlation_r, 0.99);
  EXPECT_GT(same.cmp.correlation_z, 0.99);
  EXPECT_LT(same.cmp.relative_l2, 0.05);
  const auto opp =
      fj::analysis::compare_impulse_with_dem(liq, grains_of(Rd, Ld, R, a, b, c, -1, 200000, 3), p);
  EXPECT_LT(opp.cmp.correlation, -0.99);
  EXPECT_LT(opp.cmp.correlation_z, -0.99);
  // A DEM at rest in the tube frame (uniform U0 upward in the pre-impact frame) has no focusing:
  // the stacked correlation still looks high (both fields point up), the per-component one of
  // v_z is zero, which is why the study reports the per-component values.
  const auto rest =
      fj::analysis::compare_impulse_with_dem(liq, grains_of(Rd, Ld, R, 0, 1, 0, +1, 200000, 3), p);
  EXPECT_GT(rest.cmp.correlation, 0.5);
  EXPECT_NEAR(rest.cmp.correlation_z, 0.0, 1e-6);
  EXPECT_NEAR(opp.cmp.relative_l2, 2.0, 0.1);
  // Only points in the band below the free surface and inside both columns are compared.
  for (const auto& row : same.rows)
    if (row.in_band) {
      EXPECT_LE(row.zeta, 1.5 + 1e-12);
    }
}

}  // namespace
