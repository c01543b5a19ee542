// Diagnostic of the surface-velocity profile error of the pressure-impulse FEM (docs/liquid.md):
// one solve of a spherical-cap column, the recovered surface velocity du_n / U0 compared with the
// independent Bessel collocation (liquid/series.hpp, 200 modes) at every surface node, marked
// vertex / mid-edge node; the maximum nodal error, the maximum error half-way between nodes; and,
// from the same residuals, the Galerkin flux in the continuous P1 (hat-function) space on the
// surface (a smoothed recovery, not used by the run kind), whose f and profile errors it prints.
// Usage: bench_liquid_profile [h/R=0.05] [order=2] [grading=0.99] [v: print the nodes]
//        [theta_deg=0] [depth_over_R=4.633803]
// (The collocation normal below assumes the spherical-cap parametrisation t = angle / alpha.)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include "liquid/impulse.hpp"
#include "liquid/series.hpp"
using namespace fj::liquid;
int main(int argc, char** argv) {
  const double depth = argc > 6 ? std::atof(argv[6]) : 4.633803;
  const double theta = argc > 5 ? std::atof(argv[5]) : 0.0;
  const double h = argc > 1 ? std::atof(argv[1]) : 0.05;
  const int order = argc > 2 ? std::atoi(argv[2]) : 2;
  const double gr = argc > 3 ? std::atof(argv[3]) : 0.99;
  auto prof = spherical_cap(1.0, theta * std::numbers::pi / 180);
  Column col{prof.get(), depth};
  MeniscusCollocation mc(col, 200);
  auto dun = [&](double t) {
    const double ph = t * (0.5 * std::numbers::pi - theta * std::numbers::pi / 180);
    const auto p = prof->at(t);
    const auto g = mc.grad(p.r, depth + p.z);
    return -(g[0] * -std::sin(ph) + g[1] * std::cos(ph));
  };
  const auto s = solve_impulse(col, MeshParams{order, h, gr, 0.15}, {});
  const auto& m = s.mesh;
  double emax = 0;
  for (std::size_t k = 0; k < m.surface_nodes.size(); ++k) {
    const double t = m.surface_t[k];
    const double e = -s.fem.surface_flux[k] - dun(t);
    emax = std::max(emax, std::abs(e));
    if (argc > 4 && argv[4][0] == 'v')
      std::printf("%zu t=%.5f %s err=%+.3e\n", k, t, (k % order) ? "mid" : "vtx", e);
  }
  // P1 (hat-function) Galerkin flux from the same residuals: M1 lam1 = R1.
  {
    const std::size_t ns = m.surface_nodes.size();
    const std::size_t nv = (ns - 1) / order + 1;
    std::vector<double> R1(nv, 0.0), dg(nv, 0.0), off(nv, 0.0);
    for (std::size_t i = 0; i < nv; ++i) {
      R1[i] = s.fem.surface_residual[order * i];
      if (order == 2) {
        if (i > 0) R1[i] += 0.5 * s.fem.surface_residual[2 * i - 1];
        if (i + 1 < nv) R1[i] += 0.5 * s.fem.surface_residual[2 * i + 1];
      }
    }
    const double gx[5] = {-0.906179845938664, -0.538469310105683, 0.0, 0.538469310105683,
                          0.906179845938664};
    const double gw[5] = {0.236926885056189, 0.478628670499366, 0.568888888888889,
                          0.478628670499366, 0.236926885056189};
    for (std::size_t e = 0; e + 1 < nv; ++e) {
      const auto& ed = m.surface[e];
      for (int q = 0; q < 5; ++q) {
        const double t = 0.5 * (gx[q] + 1), w = 0.5 * gw[q];
        double M[3], dM[3];
        if (order == 1) {
          M[0] = 1 - t;
          M[1] = t;
          M[2] = 0;
          dM[0] = -1;
          dM[1] = 1;
          dM[2] = 0;
        } else {
          M[0] = (1 - t) * (1 - 2 * t);
          M[1] = t * (2 * t - 1);
          M[2] = 4 * t * (1 - t);
          dM[0] = 4 * t - 3;
          dM[1] = 4 * t - 1;
          dM[2] = 4 - 8 * t;
        }
        double r = 0, rt = 0, zt = 0;
        for (int a = 0; a < order + 1; ++a) {
          const auto& p = m.nodes[ed.n[a]];
          r += M[a] * p.r;
          rt += dM[a] * p.r;
          zt += dM[a] * p.z;
        }
        const double ds = std::hypot(rt, zt);
        // surface edge e goes from vertex e to e+1? check orientation by node ids
        const double h0 = 1 - t, h1 = t;
        const bool fwd = ed.n[0] == m.surface_nodes[order * e];
        const double a0 = fwd ? h0 : h1, a1 = fwd ? h1 : h0;
        dg[e] += w * ds * r * a0 * a0;
        dg[e + 1] += w * ds * r * a1 * a1;
        off[e] += w * ds * r * a0 * a1;
      }
    }
    // Thomas algorithm (symmetric tridiagonal)
    std::vector<double> c(nv), d(nv), x(nv);
    c[0] = off[0] / dg[0];
    d[0] = R1[0] / dg[0];
    for (std::size_t i = 1; i < nv; ++i) {
      const double den = dg[i] - off[i - 1] * c[i - 1];
      c[i] = i + 1 < nv ? off[i] / den : 0;
      d[i] = (R1[i] - off[i - 1] * d[i - 1]) / den;
    }
    x[nv - 1] = d[nv - 1];
    for (std::size_t i = nv - 1; i-- > 0;) x[i] = d[i] - c[i] * x[i + 1];
    double e1 = 0, e1i = 0;
    for (std::size_t i = 0; i < nv; ++i) {
      const double t = m.surface_t[order * i];
      const double e = std::abs(-x[i] - dun(t));
      e1 = std::max(e1, e);
      if (prof->at(t).r <= 0.9) e1i = std::max(e1i, e);
    }
    std::printf("P1-hat flux: f err %.3e, nodal max err %.3e (r<=0.9: %.3e)\n",
                std::abs(-x[0] - mc.focusing_factor()), e1, e1i);
  }
  // error at mid-cell points between nodes
  double emid = 0;
  for (std::size_t k = 0; k + 1 < m.surface_nodes.size(); ++k) {
    const double t = 0.5 * (m.surface_t[k] + m.surface_t[k + 1]);
    emid = std::max(emid, std::abs(s.surface_du_n(t) - dun(t)));
  }
  std::printf(
      "h=%g P%d grading=%g: nodal max err %.3e, between-node max err %.3e, f err %.2e, dofs %zu\n",
      h, order, gr, emax, emid, std::abs(s.f - mc.focusing_factor()), s.fem.dofs);
}
