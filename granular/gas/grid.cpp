// focusjet granular gas: the r-z grid and its cloud-in-cell kernel (see grid.hpp).
#include "granular/gas/grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fj::granular::gas {

namespace {

constexpr double kPi = std::numbers::pi;

/// The two cells and weights of a coordinate s on n cells of width h from lo (hat on the cell
/// centres, clamped at both ends).
struct Hat1 {
  int i0 = 0, i1 = 0;
  double w0 = 1, w1 = 0;
};
Hat1 hat(double s, double lo, double h, int n) {
  const double t = (s - lo) / h - 0.5;
  Hat1 out;
  if (n == 1 || t <= 0) return out;  // (i0 = i1 = 0, all to the first centre)
  if (t >= n - 1) {
    out.i0 = out.i1 = n - 1;
    return out;
  }
  const int i = std::min(static_cast<int>(std::floor(t)), n - 2);
  const double f = t - i;
  out.i0 = i;
  out.i1 = i + 1;
  out.w0 = 1 - f;
  out.w1 = f;
  return out;
}

/// int_a^b w(r) 2 pi r dr for w linear from wa at a to wb at b (the integrand is quadratic in r:
/// Simpson's rule is exact).
double ring_integral(double a, double b, double wa, double wb) {
  const double m = 0.5 * (a + b), wm = 0.5 * (wa + wb);
  return 2 * kPi * (b - a) / 6 * (wa * a + 4 * wm * m + wb * b);
}

}  // namespace

AxiGrid::AxiGrid(int nr_cells, int nz_cells, double r_max, double z_min, double z_max)
    : nr(nr_cells), nz(nz_cells), r_max_m(r_max), z_min_m(z_min), z_max_m(z_max) {}

double AxiGrid::volume(int i) const {
  return axial_face_area(i) * dz();
}

double AxiGrid::radial_face_area(int i) const {
  return 2 * kPi * (i + 1) * dr() * dz();
}

double AxiGrid::axial_face_area(int i) const {
  const double a = i * dr(), b = (i + 1) * dr();
  return kPi * (b * b - a * a);
}

bool AxiGrid::covers(double r, double z) const {
  return r >= 0 && r <= r_max_m && z >= z_min_m && z <= z_max_m;
}

CicKernel::CicKernel(const AxiGrid& g) : g_(g), vk_(g.cells(), 0.0) {
  // radial part of each cell's kernel volume: the hat of centre i over its segments
  const double h = g.dr();
  std::vector<double> ar(static_cast<std::size_t>(g.nr), 0.0);
  if (g.nr == 1) {
    ar[0] = kPi * g.r_max_m * g.r_max_m;
  } else {
    for (int i = 0; i < g.nr; ++i) {
      const double rc = g.r_centre(i);
      double a = 0;
      if (i == 0) a += ring_integral(0, rc, 1, 1);  // clamped to the first centre
      if (i > 0) a += ring_integral(rc - h, rc, 0, 1);
      if (i < g.nr - 1) a += ring_integral(rc, rc + h, 1, 0);
      if (i == g.nr - 1) a += ring_integral(rc, g.r_max_m, 1, 1);  // clamped to the last centre
      ar[static_cast<std::size_t>(i)] = a;
    }
  }
  // axial part: every centre's hat (clamped at both ends) integrates to dz
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i) vk_[g.index(i, j)] = ar[static_cast<std::size_t>(i)] * g.dz();
}

Stencil CicKernel::weights(double r, double z) const {
  const Hat1 hr = hat(r, 0, g_.dr(), g_.nr);
  const Hat1 hz = hat(z, g_.z_min_m, g_.dz(), g_.nz);
  Stencil s;
  const int ir[2] = {hr.i0, hr.i1}, jz[2] = {hz.i0, hz.i1};
  const double wr[2] = {hr.w0, hr.w1}, wz[2] = {hz.w0, hz.w1};
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      const double w = wr[a] * wz[b];
      if (w == 0) continue;
      s.cell[s.n] = g_.index(ir[a], jz[b]);
      s.w[s.n] = w;
      ++s.n;
    }
  return s;
}

}  // namespace fj::granular::gas
