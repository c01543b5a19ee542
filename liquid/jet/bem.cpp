// focusjet: axisymmetric BEM Laplace solver (see bem.hpp).
#include "liquid/jet/bem.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

namespace fj::liquid::jet {

double ellip_K(double m) {
  return ellip_K1(1.0 - m);
}
double ellip_E(double m) {
  return ellip_E1(1.0 - m);
}

double ellip_K1(double m1) {
  // Abramowitz & Stegun 17.3.34, |error| <= 2e-8.
  m1 = std::max(m1, 1e-300);
  const double a =
      1.38629436112 +
      m1 * (0.09666344259 + m1 * (0.03590092383 + m1 * (0.03742563713 + m1 * 0.01451196212)));
  const double b =
      0.5 + m1 * (0.12498593597 + m1 * (0.06880248576 + m1 * (0.03328355346 + m1 * 0.00441787012)));
  return a - b * std::log(m1);
}

double ellip_E1(double m1) {
  // Abramowitz & Stegun 17.3.36, |error| <= 2e-8.
  m1 = std::max(m1, 1e-300);
  const double a =
      1.0 + m1 * (0.44325141463 + m1 * (0.06260601220 + m1 * (0.04757383546 + m1 * 0.01736506451)));
  const double b =
      m1 * (0.24998368310 + m1 * (0.09200180037 + m1 * (0.04069697526 + m1 * 0.00526449639)));
  return a - b * std::log(m1);
}

namespace {
/// K and E of the complementary parameter m1 together (A&S 17.3.34/36 sharing one log, the
/// kernel's hot spot; the same values as ellip_K1 and ellip_E1).
void ellip_KE1(double m1, double& K, double& E) {
  m1 = std::max(m1, 1e-300);
  const double lg = std::log(m1);
  const double ak =
      1.38629436112 +
      m1 * (0.09666344259 + m1 * (0.03590092383 + m1 * (0.03742563713 + m1 * 0.01451196212)));
  const double bk =
      0.5 + m1 * (0.12498593597 + m1 * (0.06880248576 + m1 * (0.03328355346 + m1 * 0.00441787012)));
  const double ae =
      1.0 + m1 * (0.44325141463 + m1 * (0.06260601220 + m1 * (0.04757383546 + m1 * 0.01736506451)));
  const double be =
      m1 * (0.24998368310 + m1 * (0.09200180037 + m1 * (0.04069697526 + m1 * 0.00526449639)));
  K = ak - bk * lg;
  E = ae - be * lg;
}
}  // namespace

RingKernel ring_kernel(double r, double z, double rho, double zeta, double nrho, double nzeta) {
  const double dz = z - zeta;
  const double A = (r + rho) * (r + rho) + dz * dz;
  const double B = (r - rho) * (r - rho) + dz * dz;
  // 1 - m = B / A directly: 1 - 4 r rho / A loses all digits next to the singularity.
  const double m1 = B / A;
  double K, E;
  ellip_KE1(m1, K, E);
  const double sA = std::sqrt(A);
  RingKernel k;
  k.G = rho * K / (std::numbers::pi * sA);
  k.dGdn = (nrho * (E * (r * r - rho * rho + dz * dz) / B - K) + nzeta * 2.0 * rho * dz * E / B) /
           (2.0 * std::numbers::pi * sA);
  return k;
}

namespace {

struct Rule {
  std::vector<double> x, w;  // on [0, 1]
};

Rule gauss(int n) {
  Rule q;
  q.x.resize(n);
  q.w.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-15) break;
    }
    q.x[i] = 0.5 * (1 - x);
    q.w[i] = 1.0 / ((1 - x * x) * dp * dp);
  }
  return q;
}

const Rule& g4() {
  static const Rule r = gauss(4);
  return r;
}
const Rule& g8() {
  static const Rule r = gauss(8);
  return r;
}
const Rule& g16() {
  static const Rule r = gauss(32);
  return r;
}

struct ElemInt {
  double h0 = 0, h1 = 0, g0 = 0, g1 = 0;
};

double seg_distance(double r, double z, const Node& a, const Node& b) {
  const double tr = b.r - a.r, tz = b.z - a.z, L2 = tr * tr + tz * tz;
  double t = ((r - a.r) * tr + (z - a.z) * tz) / L2;
  t = std::clamp(t, 0.0, 1.0);
  const double dr = r - (a.r + t * tr), dzz = z - (a.z + t * tz);
  return std::sqrt(dr * dr + dzz * dzz);
}

/// Integrals of G and dG/dn times the two linear shape functions over the segment a -> b
/// (normal n), field point (r, z). `sing` = 0 or 1 when the field point is that end node.
void integrate(double r, double z, const Node& a, const Node& b, double nr, double nz, int sing,
               ElemInt& out) {
  const double L = std::hypot(b.r - a.r, b.z - a.z);
  auto add = [&](double t, double w) {
    const double rho = a.r + t * (b.r - a.r), zeta = a.z + t * (b.z - a.z);
    const RingKernel k = ring_kernel(r, z, rho, zeta, nr, nz);
    const double wl = w * L;
    out.g0 += (1 - t) * k.G * wl;
    out.g1 += t * k.G * wl;
    out.h0 += (1 - t) * k.dGdn * wl;
    out.h1 += t * k.dGdn * wl;
  };
  if (sing >= 0) {
    // Log singularity at one end: t = u^3 clusters the 16 Gauss points there.
    const Rule& q = g16();
    for (std::size_t i = 0; i < q.x.size(); ++i) {
      const double u = q.x[i], t = u * u * u, w = 3 * u * u * q.w[i];
      add(sing == 0 ? t : 1 - t, w);
    }
    return;
  }
  const double d = seg_distance(r, z, a, b);
  if (d > 6 * L) {
    const Rule& q = g4();
    for (std::size_t i = 0; i < q.x.size(); ++i) add(q.x[i], q.w[i]);
    return;
  }
  const int nsub = std::clamp(static_cast<int>(std::ceil(3.0 * L / std::max(d, 1e-300))), 1, 64);
  const Rule& q = g8();
  for (int s = 0; s < nsub; ++s)
    for (std::size_t i = 0; i < q.x.size(); ++i) add((s + q.x[i]) / nsub, q.w[i] / nsub);
}

struct Chain {
  std::vector<Node> nodes;
  std::size_t ns = 0;          // surface nodes (Dirichlet), the first ns
  std::vector<double> qa, qb;  // Neumann data at the two ends of each Neumann element
  std::vector<double> nr, nz;  // element normals
};

Chain build_chain(const BemProblem& p) {
  Chain c;
  c.nodes = p.surface;
  c.ns = p.surface.size();
  if (c.ns < 2) throw std::invalid_argument("BEM: at least two surface nodes");
  const double zcl = p.surface.back().z;
  std::vector<double> wz = p.wall_z;
  if (wz.empty()) {
    const int nw = std::max(2, p.wall_nodes);
    for (int i = 1; i <= nw; ++i) wz.push_back(zcl * (1.0 - static_cast<double>(i) / nw));
  }
  for (double z : wz) c.nodes.push_back({p.R, z});
  if (!p.image_bottom) {
    const int nb = std::max(2, p.bottom_nodes);
    for (int i = 1; i <= nb; ++i) c.nodes.push_back({p.R * (1.0 - static_cast<double>(i) / nb), 0});
  }
  const std::size_t ne = c.nodes.size() - 1;
  c.nr.resize(ne);
  c.nz.resize(ne);
  c.qa.assign(ne, 0);
  c.qb.assign(ne, 0);
  for (std::size_t e = 0; e < ne; ++e) {
    const Node &a = c.nodes[e], &b = c.nodes[e + 1];
    const double L = std::hypot(b.r - a.r, b.z - a.z);
    if (!(L > 0)) throw std::invalid_argument("BEM: coincident boundary nodes");
    c.nr[e] = -(b.z - a.z) / L;
    c.nz[e] = (b.r - a.r) / L;
    if (e + 1 >= c.ns && p.flux) {
      c.qa[e] = p.flux(a.r, a.z, c.nr[e], c.nz[e]);
      c.qb[e] = p.flux(b.r, b.z, c.nr[e], c.nz[e]);
    }
  }
  return c;
}

/// Integrals over element e (and its mirror image when `image`) at field node position x.
ElemInt element(const Chain& c, std::size_t e, double r, double z, long self, bool image) {
  ElemInt I;
  const Node &a = c.nodes[e], &b = c.nodes[e + 1];
  const int sing = self == static_cast<long>(e) ? 0 : self == static_cast<long>(e + 1) ? 1 : -1;
  integrate(r, z, a, b, c.nr[e], c.nz[e], sing, I);
  if (image) {
    const Node ai{a.r, -a.z}, bi{b.r, -b.z};
    int si = -1;
    if (self >= 0 && std::abs(z) == 0.0) si = sing;  // node on z = 0 touches its own image
    integrate(r, z, ai, bi, c.nr[e], -c.nz[e], si, I);
  }
  return I;
}

}  // namespace

std::vector<double> wall_nodes_z(double z_cl, double h_cl, double h_max, double h_far,
                                 double depth_far) {
  std::vector<double> z;
  double h = std::min(h_cl, h_max), zz = z_cl;
  while (zz - h > 0.5 * h) {
    zz -= h;
    z.push_back(zz);
    const double cap = h_far > h_max && z_cl - zz > depth_far ? h_far : h_max;
    h = std::min(h * 1.15, cap);
  }
  // Spread the remainder so the last node sits on z = 0.
  if (z.empty()) return {0.0};
  const double scale = z_cl / (z_cl - z.back());
  for (double& v : z) v = z_cl - (z_cl - v) * scale;
  z.back() = 0.0;
  return z;
}

BemSolution solve(const BemProblem& p) {
  const Chain c = build_chain(p);
  const std::size_t n = c.nodes.size(), ne = n - 1, ns = c.ns;
  if (p.phi_s.size() != ns) throw std::invalid_argument("BEM: phi_s size != surface nodes");
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n), A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
#pragma omp parallel for schedule(dynamic, 4)
  for (long i = 0; i < static_cast<long>(n); ++i) {
    const double r = c.nodes[i].r, z = c.nodes[i].z;
    for (std::size_t e = 0; e < ne; ++e) {
      const ElemInt I = element(c, e, r, z, i, p.image_bottom);
      H(i, e) += I.h0;
      H(i, e + 1) += I.h1;
      if (e + 1 < ns) {  // surface element: q unknown at its nodes
        A(i, e) -= I.g0;
        A(i, e + 1) -= I.g1;
      } else {
        rhs(i) += I.g0 * c.qa[e] + I.g1 * c.qb[e];
      }
    }
    // Rigid mode: c_i + H_ii = -sum_{j != i} H_ij.
    H(i, i) = 0;
    H(i, i) = -H.row(i).sum();
    for (std::size_t j = 0; j < n; ++j) {
      if (j < ns)
        rhs(i) -= H(i, j) * p.phi_s[j];
      else
        A(i, j) += H(i, j);
    }
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  const Eigen::VectorXd x = lu.solve(rhs);
  BemSolution s;
  s.nodes = c.nodes;
  s.n_surface = ns;
  s.residual = (A * x - rhs).norm() / std::max(rhs.norm(), 1e-300);
  s.phi.resize(n);
  s.q_s.resize(ns);
  for (std::size_t j = 0; j < n; ++j) {
    if (j < ns) {
      s.phi[j] = p.phi_s[j];
      s.q_s[j] = x(j);
    } else {
      s.phi[j] = x(j);
    }
  }
  return s;
}

namespace {
double representation(const Chain& c, const BemSolution& s, bool image, double r, double z) {
  const std::size_t ne = c.nodes.size() - 1, ns = c.ns;
  double v = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    const ElemInt I = element(c, e, r, z, -1, image);
    const double qa = e + 1 < ns ? s.q_s[e] : c.qa[e];
    const double qb = e + 1 < ns ? s.q_s[e + 1] : c.qb[e];
    v += I.g0 * qa + I.g1 * qb - I.h0 * s.phi[e] - I.h1 * s.phi[e + 1];
  }
  return v;
}
}  // namespace

double interior_phi(const BemProblem& p, const BemSolution& s, double r, double z) {
  return representation(build_chain(p), s, p.image_bottom, r, z);
}

std::vector<double> interior_phi(const BemProblem& p, const BemSolution& s,
                                 const std::vector<Node>& points) {
  const Chain c = build_chain(p);
  std::vector<double> v(points.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long i = 0; i < static_cast<long>(points.size()); ++i)
    v[i] = representation(c, s, p.image_bottom, points[i].r, points[i].z);
  return v;
}

double wall_derivative_at_contact_line(const BemSolution& s) {
  const std::size_t k = s.n_surface - 1;  // the contact line; k + 1, k + 2 on the wall below
  if (s.n_surface == 0 || s.nodes.size() < k + 3) return 0.0;
  const double d1 = s.nodes[k].z - s.nodes[k + 1].z, d2 = s.nodes[k].z - s.nodes[k + 2].z;
  const double f1 = s.phi[k] - s.phi[k + 1], f2 = s.phi[k] - s.phi[k + 2];
  return (d2 * d2 * f1 - d1 * d1 * f2) / (d1 * d2 * (d2 - d1));
}

}  // namespace fj::liquid::jet
