// focusjet: free-surface markers (see surface.hpp).
#include "liquid/jet/surface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fj::liquid::jet {

namespace {

/// Fornberg weights for derivatives 0..2 at x0 from nodes x[0..n-1].
void fornberg(double x0, const double* x, int n, double w[][3]) {
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) w[i][k] = 0;
  double c1 = 1, c4 = x[0] - x0;
  w[0][0] = 1;
  for (int i = 1; i < n; ++i) {
    const int mn = std::min(i, 2);
    double c2 = 1;
    const double c5 = c4;
    c4 = x[i] - x0;
    for (int j = 0; j < i; ++j) {
      const double c3 = x[i] - x[j];
      c2 *= c3;
      if (j == i - 1) {
        for (int k = mn; k >= 1; --k) w[i][k] = c1 * (k * w[i - 1][k - 1] - c5 * w[i - 1][k]) / c2;
        w[i][0] = -c1 * c5 * w[i - 1][0] / c2;
      }
      for (int k = mn; k >= 1; --k) w[j][k] = (c4 * w[j][k] - k * w[j][k - 1]) / c3;
      w[j][0] = c4 * w[j][0] / c3;
    }
    c1 = c2;
  }
}

}  // namespace

std::vector<double> arclength(const Curve& c) {
  std::vector<double> s(c.size(), 0.0);
  for (std::size_t i = 1; i < c.size(); ++i)
    s[i] = s[i - 1] + std::hypot(c.r[i] - c.r[i - 1], c.z[i] - c.z[i - 1]);
  return s;
}

void derivatives(const std::vector<double>& s, const std::vector<double>& f, bool odd,
                 std::vector<double>& d1, std::vector<double>& d2) {
  const long n = static_cast<long>(s.size());
  d1.assign(n, 0);
  d2.assign(n, 0);
  const int st = n >= 5 ? 5 : static_cast<int>(n);
  for (long i = 0; i < n; ++i) {
    long lo = i - st / 2;
    if (lo + st > n) lo = n - st;
    lo = std::max(lo, -(n - 1));
    double x[5], y[5], w[5][3];
    for (int k = 0; k < st; ++k) {
      const long j = lo + k;
      if (j >= 0) {
        x[k] = s[j];
        y[k] = f[j];
      } else {
        x[k] = -s[-j];
        y[k] = odd ? -f[-j] : f[-j];
      }
    }
    fornberg(s[i], x, st, w);
    for (int k = 0; k < st; ++k) {
      d1[i] += w[k][1] * y[k];
      d2[i] += w[k][2] * y[k];
    }
  }
}

Geometry geometry(const Curve& c) {
  Geometry g;
  g.s = arclength(c);
  std::vector<double> r1, r2, z1, z2;
  derivatives(g.s, c.r, true, r1, r2);
  derivatives(g.s, c.z, false, z1, z2);
  const std::size_t n = c.size();
  g.nr.resize(n);
  g.nz.resize(n);
  g.tr.resize(n);
  g.tz.resize(n);
  g.kappa.resize(n);
  g.kappa_abs_max.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double sp = std::hypot(r1[i], z1[i]);
    g.tr[i] = r1[i] / sp;
    g.tz[i] = z1[i] / sp;
    g.nr[i] = -g.tz[i];
    g.nz[i] = g.tr[i];
    const double k1 = (z1[i] * r2[i] - r1[i] * z2[i]) / (sp * sp * sp);
    const double k2 = c.r[i] > 0 ? g.nr[i] / c.r[i] : k1;
    g.kappa[i] = k1 + k2;
    g.kappa_abs_max[i] = std::max(std::abs(k1), std::abs(k2));
  }
  return g;
}

void redistribute(Curve& c, std::vector<std::vector<double>*> fields, const Redistribution& p) {
  const Geometry g = geometry(c);
  const std::size_t n = c.size();
  const std::vector<double>& s = g.s;
  // Target spacing at the old markers, Lipschitz-limited (slope 0.25) so it varies smoothly.
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i)
    h[i] = std::clamp(1.0 / (p.points_per_radian * std::max(g.kappa_abs_max[i], 1e-300)), p.h_min_m,
                      p.h_max_m);
  for (std::size_t i = 1; i < n; ++i) h[i] = std::min(h[i], h[i - 1] + 0.25 * (s[i] - s[i - 1]));
  for (std::size_t i = n - 1; i-- > 0;) h[i] = std::min(h[i], h[i + 1] + 0.25 * (s[i + 1] - s[i]));
  // Cumulative marker count N(s) = int ds / h (trapezoid).
  std::vector<double> N(n, 0);
  for (std::size_t i = 1; i < n; ++i)
    N[i] = N[i - 1] + 0.5 * (s[i] - s[i - 1]) * (1 / h[i] + 1 / h[i - 1]);
  const std::size_t m = std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(N.back())));
  std::vector<double> snew(m + 1);
  std::size_t j = 0;
  for (std::size_t k = 0; k <= m; ++k) {
    const double target = N.back() * static_cast<double>(k) / m;
    while (j + 2 < n && N[j + 1] < target) ++j;
    const double a = (target - N[j]) / std::max(N[j + 1] - N[j], 1e-300);
    snew[k] = s[j] + std::clamp(a, 0.0, 1.0) * (s[j + 1] - s[j]);
  }
  snew.front() = 0;
  snew.back() = s.back();
  auto resample = [&](std::vector<double>& f, bool odd) {
    std::vector<double> d1, d2;
    derivatives(s, f, odd, d1, d2);
    std::vector<double> out(m + 1);
    std::size_t i = 0;
    for (std::size_t k = 0; k <= m; ++k) {
      while (i + 2 < n && s[i + 1] < snew[k]) ++i;
      const double L = s[i + 1] - s[i], t = std::clamp((snew[k] - s[i]) / L, 0.0, 1.0);
      const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
      const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
      out[k] = h00 * f[i] + h10 * L * d1[i] + h01 * f[i + 1] + h11 * L * d1[i + 1];
    }
    out.front() = odd ? 0.0 : out.front();
    f = std::move(out);
  };
  const double R = c.r.back(), zcl = c.z.back();
  for (auto* f : fields) resample(*f, false);
  resample(c.r, true);
  resample(c.z, false);
  c.r.back() = R;
  c.z.back() = zcl;
}

Curve flat_meniscus(double R, double z_cl, int n) {
  Curve c;
  for (int i = 0; i <= n; ++i) {
    c.r.push_back(R * i / n);
    c.z.push_back(z_cl);
  }
  return c;
}

Curve spherical_cap(double R, double z_cl, double theta, int n) {
  if (std::abs(theta - std::numbers::pi / 2) < 1e-9) return flat_meniscus(R, z_cl, n);
  const double a = R / std::cos(theta), zc = z_cl + R * std::tan(theta);
  const double amax = std::numbers::pi / 2 - theta;
  Curve c;
  for (int i = 0; i <= n; ++i) {
    const double al = amax * i / n;
    c.r.push_back(i == n ? R : a * std::sin(al));
    c.z.push_back(i == n ? z_cl : zc - a * std::cos(al));
  }
  return c;
}

Curve young_laplace(double R, double z_cl, double theta, double g, double sigma, double rho,
                    int n) {
  if (!(sigma > 0)) throw std::runtime_error("Young-Laplace meniscus needs surface tension > 0");
  const double inv_lc2 = rho * g / sigma;  // 1 / capillary length^2 [1/m^2]
  const double psi_wall = std::numbers::pi / 2 - theta;
  const double ds = R / 4000;
  // Integrates from the apex (0, 0) with apex curvature c; returns the profile up to r = R or
  // until psi passes pi/2 (then psi_end > pi/2 flags "too curved").
  auto shoot = [&](double cap, std::vector<double>* rr, std::vector<double>* zz) {
    double r = 0, z = 0, psi = 0;
    if (rr) {
      rr->assign(1, 0.0);
      zz->assign(1, 0.0);
    }
    auto f = [&](double r_, double z_, double p_, double& dr, double& dz, double& dp) {
      dr = std::cos(p_);
      dz = std::sin(p_);
      dp = r_ > 1e-12 * R ? 2 * cap + z_ * inv_lc2 - std::sin(p_) / r_ : cap;
    };
    for (int it = 0; it < 400000; ++it) {
      double k1r, k1z, k1p, k2r, k2z, k2p, k3r, k3z, k3p, k4r, k4z, k4p;
      f(r, z, psi, k1r, k1z, k1p);
      f(r + 0.5 * ds * k1r, z + 0.5 * ds * k1z, psi + 0.5 * ds * k1p, k2r, k2z, k2p);
      f(r + 0.5 * ds * k2r, z + 0.5 * ds * k2z, psi + 0.5 * ds * k2p, k3r, k3z, k3p);
      f(r + ds * k3r, z + ds * k3z, psi + ds * k3p, k4r, k4z, k4p);
      const double rn = r + ds / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
      const double zn = z + ds / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
      const double pn = psi + ds / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
      if (rn >= R) {  // interpolate to r = R
        const double a = (R - r) / (rn - r);
        z += a * (zn - z);
        psi += a * (pn - psi);
        r = R;
        if (rr) {
          rr->push_back(r);
          zz->push_back(z);
        }
        return psi;
      }
      if (pn > std::numbers::pi / 2 || rn < r) return std::numbers::pi;  // folds back: too curved
      r = rn;
      z = zn;
      psi = pn;
      if (rr) {
        rr->push_back(r);
        zz->push_back(z);
      }
    }
    return std::numbers::pi;
  };
  double lo = 0, hi = 1.0 / R;
  while (shoot(hi, nullptr, nullptr) < psi_wall) {
    hi *= 2;
    if (hi > 1e8 / R) throw std::runtime_error("Young-Laplace shooting failed (no bracket)");
  }
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (shoot(mid, nullptr, nullptr) < psi_wall ? lo : hi) = mid;
  }
  std::vector<double> rr, zz;
  shoot(lo, &rr, &zz);
  if (rr.back() < R) {  // lo never reached the wall within the bracket precision
    shoot(hi, &rr, &zz);
    if (rr.back() < R) throw std::runtime_error("Young-Laplace shooting did not reach the wall");
  }
  // Resample by arc length into n elements, shift so the contact line sits at z_cl.
  std::vector<double> s(rr.size(), 0);
  for (std::size_t i = 1; i < rr.size(); ++i)
    s[i] = s[i - 1] + std::hypot(rr[i] - rr[i - 1], zz[i] - zz[i - 1]);
  const double dz = z_cl - zz.back();
  Curve c;
  std::size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = s.back() * k / n;
    while (j + 2 < s.size() && s[j + 1] < t) ++j;
    const double a = std::clamp((t - s[j]) / (s[j + 1] - s[j]), 0.0, 1.0);
    c.r.push_back(k == n ? R : rr[j] + a * (rr[j + 1] - rr[j]));
    c.z.push_back((k == n ? zz.back() : zz[j] + a * (zz[j + 1] - zz[j])) + dz);
  }
  c.r.front() = 0;
  return c;
}

}  // namespace fj::liquid::jet
