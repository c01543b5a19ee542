// focusjet liquid: axisymmetric P1/P2 FEM (see fem.hpp).
#include "liquid/fem.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "common/error.hpp"
#include "liquid/petsc_backend.hpp"

namespace fj::liquid {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Dunavant degree-5 rule on the reference triangle (weights sum to 1; area 1/2 applied below).
struct QP {
  double x, y, w;
};
const std::array<QP, 7>& tri_rule() {
  static const std::array<QP, 7> q = [] {
    const double a1 = 0.059715871789770, b1 = 0.470142064105115, w1 = 0.132394152788506;
    const double a2 = 0.797426985353087, b2 = 0.101286507323456, w2 = 0.125939180544827;
    return std::array<QP, 7>{QP{1.0 / 3, 1.0 / 3, 0.225},
                             QP{b1, b1, w1},
                             QP{a1, b1, w1},
                             QP{b1, a1, w1},
                             QP{b2, b2, w2},
                             QP{a2, b2, w2},
                             QP{b2, a2, w2}};
  }();
  return q;
}
// 5-point Gauss-Legendre on [0, 1].
const std::array<std::pair<double, double>, 5>& line_rule() {
  static const std::array<std::pair<double, double>, 5> g = [] {
    const double x[5] = {-0.906179845938664, -0.538469310105683, 0.0, 0.538469310105683,
                         0.906179845938664};
    const double w[5] = {0.236926885056189, 0.478628670499366, 0.568888888888889, 0.478628670499366,
                         0.236926885056189};
    std::array<std::pair<double, double>, 5> out{};
    for (int i = 0; i < 5; ++i) out[i] = {0.5 * (x[i] + 1), 0.5 * w[i]};
    return out;
  }();
  return g;
}

// Shape functions and reference gradients at (x, y).
void shape(int order, double x, double y, double N[6], double dx[6], double dy[6]) {
  const double L = 1 - x - y;
  if (order == 1) {
    N[0] = L, N[1] = x, N[2] = y;
    dx[0] = -1, dx[1] = 1, dx[2] = 0;
    dy[0] = -1, dy[1] = 0, dy[2] = 1;
    return;
  }
  N[0] = L * (2 * L - 1), N[1] = x * (2 * x - 1), N[2] = y * (2 * y - 1);
  N[3] = 4 * L * x, N[4] = 4 * x * y, N[5] = 4 * y * L;
  dx[0] = -(4 * L - 1), dx[1] = 4 * x - 1, dx[2] = 0;
  dx[3] = 4 * (L - x), dx[4] = 4 * y, dx[5] = -4 * y;
  dy[0] = -(4 * L - 1), dy[1] = 0, dy[2] = 4 * y - 1;
  dy[3] = -4 * x, dy[4] = 4 * x, dy[5] = 4 * (L - y);
}

// Geometry at a quadrature point: physical gradients, r, z, |J|.
struct Eval {
  double N[6], gr[6], gz[6], r, z, det;
};
Eval eval(const Mesh& m, const std::array<int, 6>& t, double x, double y) {
  const int np = m.nodes_per_tri();
  double dx[6], dy[6];
  Eval e{};
  shape(m.order, x, y, e.N, dx, dy);
  double rx = 0, ry = 0, zx = 0, zy = 0;
  for (int a = 0; a < np; ++a) {
    const Point2& p = m.nodes[t[a]];
    e.r += e.N[a] * p.r;
    e.z += e.N[a] * p.z;
    rx += dx[a] * p.r, ry += dy[a] * p.r, zx += dx[a] * p.z, zy += dy[a] * p.z;
  }
  e.det = rx * zy - ry * zx;
  // J^{-T} grad_ref: J = [[rx, ry], [zx, zy]].
  for (int a = 0; a < np; ++a) {
    e.gr[a] = (zy * dx[a] - zx * dy[a]) / e.det;
    e.gz[a] = (-ry * dx[a] + rx * dy[a]) / e.det;
  }
  return e;
}

void edge_shape(int order, double t, double M[3], double dM[3]) {
  if (order == 1) {
    M[0] = 1 - t, M[1] = t, M[2] = 0;
    dM[0] = -1, dM[1] = 1, dM[2] = 0;
    return;
  }
  M[0] = (1 - t) * (1 - 2 * t), M[1] = t * (2 * t - 1), M[2] = 4 * t * (1 - t);
  dM[0] = 4 * t - 3, dM[1] = 4 * t - 1, dM[2] = 4 - 8 * t;
}

// Adds int r g M_a ds over the edges to b.
void edge_load(const Mesh& m, const std::vector<Mesh::Edge>& edges, const Fn& g,
               std::vector<double>& b) {
  if (!g) return;
  const int ne = m.order == 1 ? 2 : 3;
  for (const auto& e : edges) {
    for (const auto& [t, w] : line_rule()) {
      double M[3], dM[3];
      edge_shape(m.order, t, M, dM);
      double r = 0, z = 0, rt = 0, zt = 0;
      for (int a = 0; a < ne; ++a) {
        const Point2& p = m.nodes[e.n[a]];
        r += M[a] * p.r, z += M[a] * p.z, rt += dM[a] * p.r, zt += dM[a] * p.z;
      }
      const double ds = std::hypot(rt, zt);
      const double gv = g(r, z);
      for (int a = 0; a < ne; ++a) b[e.n[a]] += w * ds * r * gv * M[a];
    }
  }
}

using Trip = Eigen::Triplet<double>;

// Numbering of the mesh nodes: free unknowns (not Dirichlet) and surface (Dirichlet) nodes.
struct DofMap {
  std::vector<int> fidx, didx;  // free / surface index of each node, -1 if it has none
  std::size_t nf = 0, nd = 0;   // numbers of free and surface nodes
  std::vector<double> ud;       // Dirichlet values at the surface nodes, 0 elsewhere
};

DofMap number_dofs(const Mesh& m, const LaplaceData& data) {
  DofMap d;
  const std::size_t n = m.nodes.size();
  d.fidx.assign(n, -1);
  d.didx.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (!m.dirichlet[i]) d.fidx[i] = static_cast<int>(d.nf++);
  d.nd = m.surface_nodes.size();
  for (std::size_t k = 0; k < d.nd; ++k) d.didx[m.surface_nodes[k]] = static_cast<int>(k);
  d.ud.assign(n, 0.0);
  if (data.surface_value)
    for (int s : m.surface_nodes) d.ud[s] = data.surface_value(m.nodes[s].r, m.nodes[s].z);
  return d;
}

// Element contributions, one list per assembly thread: free-free triplets tf, surface-row triplets
// td (every column) and the load bt (source minus the Dirichlet lift).
struct ElementParts {
  std::vector<std::vector<Trip>> tf, td;
  std::vector<std::vector<double>> bt;
};

// The element stiffness r (grad N_a . grad N_c) and source loads over the mesh, in parallel.
// CHOLMOD reads only the lower triangle (Eigen::Lower below): with lower_only only that half is
// stored, which halves the triplet memory that dominates the assembly of multi-million-dof
// meshes. PETSc needs both.
ElementParts assemble_elements(const Mesh& m, const LaplaceData& data, const DofMap& d,
                               int nthreads, bool lower_only) {
  const std::size_t n = m.nodes.size();
  const int np = m.nodes_per_tri();
  const std::vector<int>& fidx = d.fidx;
  const std::vector<int>& didx = d.didx;
  const std::vector<double>& ud = d.ud;
  ElementParts parts;
  std::vector<std::vector<Trip>>& tf = parts.tf;
  std::vector<std::vector<Trip>>& td = parts.td;
  std::vector<std::vector<double>>& bt = parts.bt;
  tf.resize(nthreads);
  td.resize(nthreads);
  bt.assign(nthreads, std::vector<double>(n, 0.0));
  bool bad = false;
  Point2 bad_at{};
  const long ntri = static_cast<long>(m.tri.size());
  for (int th = 0; th < nthreads; ++th)
    tf[th].reserve(static_cast<std::size_t>(ntri / nthreads + 1) *
                   (lower_only ? np * (np + 1) / 2 : np * np));
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (long e = 0; e < ntri; ++e) {
#ifdef _OPENMP
    const int th = omp_get_thread_num();
#else
    const int th = 0;
#endif
    const auto& t = m.tri[e];
    double K[6][6] = {};
    double be[6] = {};
    for (const QP& q : tri_rule()) {
      const Eval ev = eval(m, t, q.x, q.y);
      if (!(ev.det > 0)) {
#pragma omp critical
        {
          bad = true;
          bad_at = m.nodes[t[0]];
        }
      }
      const double w = 0.5 * q.w * ev.det * ev.r;
      for (int a = 0; a < np; ++a)
        for (int c = 0; c < np; ++c) K[a][c] += w * (ev.gr[a] * ev.gr[c] + ev.gz[a] * ev.gz[c]);
      if (data.source) {
        const double s = data.source(ev.r, ev.z);
        for (int a = 0; a < np; ++a) be[a] += w * s * ev.N[a];
      }
    }
    for (int a = 0; a < np; ++a) {
      const int A = t[a];
      bt[th][A] += be[a];
      if (fidx[A] >= 0) {
        for (int c = 0; c < np; ++c) {
          const int C = t[c];
          if (fidx[C] >= 0) {
            if (!lower_only || fidx[A] >= fidx[C]) tf[th].emplace_back(fidx[A], fidx[C], K[a][c]);
          } else
            bt[th][A] -= K[a][c] * ud[C];
        }
      } else {
        for (int c = 0; c < np; ++c) td[th].emplace_back(didx[A], t[c], K[a][c]);
      }
    }
  }
  if (bad)
    throw RunRefused("FEM element with a non-positive Jacobian near (r, z) = (" +
                     std::to_string(bad_at.r) + ", " + std::to_string(bad_at.z) +
                     ") m: the mapped mesh is too coarse for this meniscus; refine it");
  return parts;
}

// The global system: free-free matrix A and load bf, the surface rows Kd of the full stiffness
// and the full load b (for the residual at the Dirichlet nodes).
struct LinearSystem {
  Eigen::SparseMatrix<double> A, Kd;
  Eigen::VectorXd bf;
  std::vector<double> b;
};

// Sums the threads' parts (their triplet lists are released on the way) and adds the Neumann
// loads.
LinearSystem gather_system(const Mesh& m, const LaplaceData& data, const DofMap& d,
                           ElementParts& parts, int nthreads) {
  const std::size_t n = m.nodes.size();
  const std::size_t nf = d.nf, nd = d.nd;
  const std::vector<int>& fidx = d.fidx;
  std::vector<std::vector<Trip>>& tf = parts.tf;
  std::vector<std::vector<Trip>>& td = parts.td;
  std::vector<std::vector<double>>& bt = parts.bt;
  LinearSystem sys;
  // Neumann loads; a Dirichlet node's b entry (used only in the residual) keeps the full load.
  std::vector<double> bneu(n, 0.0);
  edge_load(m, m.bottom, data.bottom_flux, bneu);
  edge_load(m, m.wall, data.wall_flux, bneu);
  std::vector<double>& b = sys.b;
  b.assign(n, 0.0);
  for (int th = 0; th < nthreads; ++th)
    for (std::size_t i = 0; i < n; ++i) b[i] += bt[th][i];
  for (std::size_t i = 0; i < n; ++i) b[i] += bneu[i];
  Eigen::VectorXd& bf = sys.bf;
  bf.resize(nf);
  for (std::size_t i = 0; i < n; ++i)
    if (fidx[i] >= 0) bf[fidx[i]] = b[i];
  std::size_t ntf = 0, ntd = 0;
  for (int th = 0; th < nthreads; ++th) ntf += tf[th].size(), ntd += td[th].size();
  std::vector<Trip> all;
  all.reserve(ntf);
  for (auto& v : tf) all.insert(all.end(), v.begin(), v.end()), std::vector<Trip>().swap(v);
  sys.A.resize(nf, nf);
  sys.A.setFromTriplets(all.begin(), all.end());
  std::vector<Trip>().swap(all);
  all.reserve(ntd);
  for (auto& v : td) all.insert(all.end(), v.begin(), v.end());
  sys.Kd.resize(nd, n);
  sys.Kd.setFromTriplets(all.begin(), all.end());
  return sys;
}

// Solves A x = bf with the chosen backend; CHOLMOD's analysis time and factor size go to sol.
Eigen::VectorXd solve_free_dofs(const LinearSystem& sys, const SolverOptions& opt,
                                Clock::time_point t1, FemSolution& sol) {
  const Eigen::SparseMatrix<double>& A = sys.A;
  const Eigen::VectorXd& bf = sys.bf;
  Eigen::VectorXd x;
  if (opt.backend == Backend::Cholmod) {
    Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> chol;
    const bool metis = opt.ordering == SolverOptions::Ordering::Metis;
    if (opt.ordering != SolverOptions::Ordering::CholmodDefault) {
      chol.cholmod().nmethods = 1;
      chol.cholmod().method[0].ordering = metis ? CHOLMOD_METIS : CHOLMOD_AMD;
    }
    chol.analyzePattern(A);  // fill-reducing ordering and symbolic factorisation
    sol.analyze_s = since(t1);
    chol.factorize(A);
    sol.factor_nnz = chol.cholmod().lnz;
    sol.factor_flops = chol.cholmod().fl;
    if (chol.info() != Eigen::Success)
      throw RunRefused("CHOLMOD factorisation failed (matrix not positive definite?)");
    x = chol.solve(bf);
  } else {
    x = petsc_solve(A, bf, opt.petsc_options, opt.rtol, &sol.iterations);
  }
  return x;
}

// The nodal solution sol.u, the residual at the Dirichlet nodes and, from the r-weighted
// boundary mass system, the surface flux lambda.
void recover_surface_flux(const Mesh& m, const DofMap& d, const LinearSystem& sys,
                          const Eigen::VectorXd& x, FemSolution& sol) {
  const std::size_t n = m.nodes.size();
  const std::size_t nd = d.nd;
  const std::vector<int>& fidx = d.fidx;
  const std::vector<int>& didx = d.didx;
  const std::vector<double>& b = sys.b;
  sol.u = d.ud;
  for (std::size_t i = 0; i < n; ++i)
    if (fidx[i] >= 0) sol.u[i] = x[fidx[i]];
  // Residual at the Dirichlet nodes, then the r-weighted boundary mass system for lambda.
  Eigen::Map<const Eigen::VectorXd> uall(sol.u.data(), n);
  Eigen::VectorXd res = sys.Kd * uall;
  for (std::size_t k = 0; k < nd; ++k) res[k] -= b[m.surface_nodes[k]];
  sol.surface_residual.assign(res.data(), res.data() + nd);
  std::vector<Trip> mt;
  const int ne = m.order == 1 ? 2 : 3;
  for (const auto& e : m.surface) {
    for (const auto& [t, w] : line_rule()) {
      double M[3], dM[3];
      edge_shape(m.order, t, M, dM);
      double r = 0, rt = 0, zt = 0;
      for (int a = 0; a < ne; ++a) {
        const Point2& p = m.nodes[e.n[a]];
        r += M[a] * p.r, rt += dM[a] * p.r, zt += dM[a] * p.z;
      }
      const double ds = std::hypot(rt, zt);
      for (int a = 0; a < ne; ++a)
        for (int c = 0; c < ne; ++c)
          mt.emplace_back(didx[e.n[a]], didx[e.n[c]], w * ds * r * M[a] * M[c]);
    }
  }
  Eigen::SparseMatrix<double> Ms(nd, nd);
  Ms.setFromTriplets(mt.begin(), mt.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Ms);
  const Eigen::VectorXd lam = ldlt.solve(res);
  sol.surface_flux.assign(lam.data(), lam.data() + nd);
}

}  // namespace

bool petsc_available() {
  return petsc_backend_available();
}

FemSolution solve_laplace(const Mesh& m, const LaplaceData& data, const SolverOptions& opt) {
  FemSolution sol;
  const auto t0 = Clock::now();
  const DofMap d = number_dofs(m, data);
  const int nthreads = std::max(1, opt.threads);
  const bool lower_only = opt.backend == Backend::Cholmod;
  ElementParts parts = assemble_elements(m, data, d, nthreads, lower_only);
  const LinearSystem sys = gather_system(m, data, d, parts, nthreads);
  sol.dofs = d.nf;
  const auto stored = static_cast<std::size_t>(sys.A.nonZeros());
  sol.nnz = lower_only ? 2 * stored - d.nf : stored;  // of the full matrix
  sol.assembly_s = since(t0);

  const auto t1 = Clock::now();
  const Eigen::VectorXd x = solve_free_dofs(sys, opt, t1, sol);
  sol.solve_s = since(t1);

  const auto t2 = Clock::now();
  recover_surface_flux(m, d, sys, x, sol);
  sol.recovery_s = since(t2);
  return sol;
}

double apex_flux_extracted(const Mesh& m, const FemSolution& sol, double delta_m, int K) {
  // Superconvergent moments Q_k = sum_i psi_k(r_i) R_i ~ int_Gamma r lambda psi_k ds with smooth
  // weights psi_k = (1 - rho^2)^4 rho^(2k), rho = r / delta (Babuska & Miller 1984 extraction);
  // lambda ~ sum_j c_j rho^(2j) near the apex (even in r), fitted to the K moments.
  const std::size_t nd = m.surface_nodes.size();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(K, K);
  Eigen::VectorXd Q = Eigen::VectorXd::Zero(K);
  // Shifted Legendre polynomials in x = rho^2 in [0, 1] (well conditioned for K up to ~10).
  auto leg = [](int k, double x) {
    double p0 = 1, p1 = 2 * x - 1;
    if (k == 0) return p0;
    for (int j = 1; j < k; ++j) {
      const double p2 = ((2 * j + 1) * (2 * x - 1) * p1 - j * p0) / (j + 1);
      p0 = p1, p1 = p2;
    }
    return p1;
  };
  auto psi = [&](double r, int k) {
    const double x = (r / delta_m) * (r / delta_m);
    if (x >= 1) return 0.0;
    return std::pow(1 - x, 4) * leg(k, x);
  };
  for (std::size_t i = 0; i < nd; ++i)
    for (int k = 0; k < K; ++k)
      Q[k] += psi(m.nodes[m.surface_nodes[i]].r, k) * sol.surface_residual[i];
  const int ne = m.order == 1 ? 2 : 3;
  for (const auto& e : m.surface)
    for (const auto& [t, w] : line_rule()) {
      double M[3], dM[3];
      edge_shape(m.order, t, M, dM);
      double r = 0, rt = 0, zt = 0;
      for (int a = 0; a < ne; ++a) {
        const Point2& p = m.nodes[e.n[a]];
        r += M[a] * p.r, rt += dM[a] * p.r, zt += dM[a] * p.z;
      }
      const double ds = std::hypot(rt, zt);
      // interpolated weight, consistent with the nodal sums above
      for (int k = 0; k < K; ++k) {
        double pk = 0;
        for (int a = 0; a < ne; ++a) pk += M[a] * psi(m.nodes[e.n[a]].r, k);
        const double x = (r / delta_m) * (r / delta_m);
        if (x >= 1) continue;
        for (int j = 0; j < K; ++j) G(k, j) += w * ds * r * pk * leg(j, x);
      }
    }
  const Eigen::VectorXd c = G.fullPivLu().solve(Q);
  double lam0 = 0;
  for (int j = 0; j < K; ++j) lam0 += (j % 2 ? -1.0 : 1.0) * c[j];
  return lam0;
}

double surface_flux_at(const Mesh& m, const FemSolution& sol, double t) {
  const int k = m.order;
  const auto& ts = m.surface_t;
  const int ncell = m.nxi;
  int c = static_cast<int>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin()) - 1;
  c = std::clamp(c / k, 0, ncell - 1);
  const double t0 = ts[k * c], t1 = ts[k * c + k];
  const double s = (t - t0) / (t1 - t0);
  double M[3], dM[3];
  edge_shape(k, s, M, dM);
  const auto& f = sol.surface_flux;
  double v = M[0] * f[k * c] + M[1] * f[k * c + k];
  if (k == 2) v += M[2] * f[k * c + 1];
  return v;
}

FieldErrors field_errors(const Mesh& m, const std::vector<double>& u, const Fn& exact,
                         const std::function<std::array<double, 2>(double, double)>& grad) {
  FieldErrors fe;
  const int np = m.nodes_per_tri();
  for (const auto& t : m.tri)
    for (const QP& q : tri_rule()) {
      const Eval ev = eval(m, t, q.x, q.y);
      double uh = 0, gr = 0, gz = 0;
      for (int a = 0; a < np; ++a) {
        uh += ev.N[a] * u[t[a]];
        gr += ev.gr[a] * u[t[a]];
        gz += ev.gz[a] * u[t[a]];
      }
      const auto g = grad(ev.r, ev.z);
      const double w = 0.5 * q.w * ev.det * ev.r;
      fe.l2 += w * std::pow(uh - exact(ev.r, ev.z), 2);
      fe.h1 += w * (std::pow(gr - g[0], 2) + std::pow(gz - g[1], 2));
    }
  fe.l2 = std::sqrt(fe.l2);
  fe.h1 = std::sqrt(fe.h1);
  return fe;
}

double surface_flux_error(const Mesh& m, const FemSolution& sol, const Fn& exact_flux) {
  const int ne = m.order == 1 ? 2 : 3;
  double err = 0, norm = 0;
  for (std::size_t ei = 0; ei < m.surface.size(); ++ei) {
    const auto& e = m.surface[ei];
    const int k = m.order;
    const double fv[3] = {sol.surface_flux[k * ei], sol.surface_flux[k * ei + k],
                          k == 2 ? sol.surface_flux[k * ei + 1] : 0.0};
    for (const auto& [t, w] : line_rule()) {
      double M[3], dM[3];
      edge_shape(m.order, t, M, dM);
      double r = 0, z = 0, rt = 0, zt = 0, lh = 0;
      for (int a = 0; a < ne; ++a) {
        const Point2& p = m.nodes[e.n[a]];
        r += M[a] * p.r, z += M[a] * p.z, rt += dM[a] * p.r, zt += dM[a] * p.z;
        lh += M[a] * fv[a];
      }
      const double ds = std::hypot(rt, zt);
      err += w * ds * r * std::pow(lh - exact_flux(r, z), 2);
      norm += w * ds * r;
    }
  }
  return std::sqrt(err / norm);
}

double energy_integral(const Mesh& m, const std::vector<double>& u) {
  const int np = m.nodes_per_tri();
  double E = 0;
  for (const auto& t : m.tri)
    for (const QP& q : tri_rule()) {
      const Eval ev = eval(m, t, q.x, q.y);
      double gr = 0, gz = 0;
      for (int a = 0; a < np; ++a) gr += ev.gr[a] * u[t[a]], gz += ev.gz[a] * u[t[a]];
      E += 0.5 * q.w * ev.det * ev.r * (gr * gr + gz * gz);
    }
  return E;
}

std::vector<std::array<double, 2>> nodal_gradient(const Mesh& m, const std::vector<double>& u) {
  const int np = m.nodes_per_tri();
  std::vector<std::array<double, 2>> g(m.nodes.size(), {0.0, 0.0});
  std::vector<double> wsum(m.nodes.size(), 0.0);
  const double xs[6] = {0, 1, 0, 0.5, 0.5, 0}, ys[6] = {0, 0, 1, 0, 0.5, 0.5};
  for (const auto& t : m.tri) {
    const Eval c = eval(m, t, 1.0 / 3, 1.0 / 3);
    const double area = 0.5 * c.det;
    for (int a = 0; a < np; ++a) {
      const Eval ev = eval(m, t, xs[a], ys[a]);
      double gr = 0, gz = 0;
      for (int b = 0; b < np; ++b) gr += ev.gr[b] * u[t[b]], gz += ev.gz[b] * u[t[b]];
      g[t[a]][0] += area * gr;
      g[t[a]][1] += area * gz;
      wsum[t[a]] += area;
    }
  }
  for (std::size_t i = 0; i < g.size(); ++i)
    if (wsum[i] > 0) g[i][0] /= wsum[i], g[i][1] /= wsum[i];
  return g;
}

double bottom_moment(const Mesh& m, const std::vector<double>& u) {
  const int ne = m.order == 1 ? 2 : 3;
  double s = 0;
  for (const auto& e : m.bottom)
    for (const auto& [t, w] : line_rule()) {
      double M[3], dM[3];
      edge_shape(m.order, t, M, dM);
      double r = 0, rt = 0, uh = 0;
      for (int a = 0; a < ne; ++a) {
        r += M[a] * m.nodes[e.n[a]].r, rt += dM[a] * m.nodes[e.n[a]].r;
        uh += M[a] * u[e.n[a]];
      }
      s += w * std::abs(rt) * r * uh;
    }
  return s;
}

}  // namespace fj::liquid
