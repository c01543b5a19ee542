// Stiff and extreme pressure-impulse cases: each converges or is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "liquid/impulse.hpp"
#include "liquid/series.hpp"

using namespace fj::liquid;
constexpr double kPi = std::numbers::pi;

namespace {
// f on three nested meshes; asserts monotone Cauchy convergence, returns the finest f.
double converged_f(const Column& col, double h0, double tol) {
  double f[3];
  for (int l = 0; l < 3; ++l)
    f[l] = solve_impulse(col, MeshParams{2, h0 / (1 << l), 0.99, 0.15}, {}).f;
  EXPECT_LT(std::abs(f[2] - f[1]), std::abs(f[1] - f[0]));
  EXPECT_LT(std::abs(f[2] - f[1]), tol);
  return f[2];
}
}  // namespace

TEST(LiquidExtreme, HemisphereThetaZero) {
  auto p = spherical_cap(1.0, 0.0);
  Column col{p.get(), 2.0};
  const double f = converged_f(col, 0.1, 1e-3);
  EXPECT_NEAR(f, MeniscusCollocation(col, 200).focusing_factor(), 1e-4);
  // theta < 90: the normal velocity vanishes at the contact line (corner exponent 90/theta > 1).
  const auto s = solve_impulse(col, MeshParams{2, 0.05, 0.99, 0.15}, {});
  EXPECT_LT(std::abs(s.contact_line_du_n), 1e-6);
}

TEST(LiquidExtreme, FlatThetaNinety) {
  auto p = spherical_cap(1.0, kPi / 2);
  Column col{p.get(), 3.0};
  const auto s = solve_impulse(col, MeshParams{2, 0.1, 0.99, 0.15}, {});
  EXPECT_NEAR(s.f, 1.0, 1e-11);
  EXPECT_NEAR(s.contact_line_du_n, 1.0, 1e-10);
}

TEST(LiquidExtreme, VeryShallowColumn) {
  auto p = spherical_cap(1.0, 0.0);
  Column col{p.get(), 0.05};
  const double f = converged_f(col, 0.1, 1e-3);
  EXPECT_NEAR(f, MeniscusCollocation(col, 200).focusing_factor(), 1e-3);
}

TEST(LiquidExtreme, VeryDeepColumn) {
  auto p = spherical_cap(1.0, 0.0);
  Column deep{p.get(), 40.0}, ref{p.get(), 14.0};
  const double f = converged_f(deep, 0.1, 1e-3);
  // Beyond a few R the modes exp(-k_1 z), k_1 R = 3.83, have died out: f no longer depends on
  // depth.
  EXPECT_NEAR(f, MeniscusCollocation(ref, 200).focusing_factor(), 1e-4);
}

TEST(LiquidExtreme, VeryCoarseMesh) {
  auto p = spherical_cap(1.0, 0.0);
  Column col{p.get(), 1.0};
  const double fref = MeniscusCollocation(col, 200).focusing_factor();
  for (int order : {1, 2}) {
    // Two cells across the radius: runs (finite, focusing) and refining once reduces the error.
    const auto c = solve_impulse(col, MeshParams{order, 0.5, 0.0, 0.3}, {});
    const auto f2 = solve_impulse(col, MeshParams{order, 0.25, 0.0, 0.3}, {});
    EXPECT_TRUE(std::isfinite(c.f)) << "P" << order;
    EXPECT_GT(c.f, 1.0) << "P" << order;
    EXPECT_LT(std::abs(f2.f - fref), std::abs(c.f - fref)) << "P" << order;
    EXPECT_EQ(c.mesh.nxi, 2);
  }
}

TEST(LiquidExtreme, MeniscusTouchingBottomRefused) {
  auto p = spherical_cap(1.0, 0.0);
  Column col{p.get(), 0.0};
  try {
    solve_impulse(col, MeshParams{}, {});
    FAIL() << "expected RunRefused";
  } catch (const fj::RunRefused& e) {
    EXPECT_NE(std::string(e.what()).find("touches the tube bottom"), std::string::npos);
  }
}
