// focusjet granular gas: the backward-Euler pore-pressure step (see pore_pressure.hpp).
#include "granular/gas/pore_pressure.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace fj::granular::gas {

struct PorePressure::Solver {
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> chol;
  bool analysed = false;
  std::vector<Eigen::Triplet<double>> trip;
};

PorePressure::PorePressure(const AxiGrid& g, PorePressureParams prm)
    : g_(g),
      prm_(prm),
      p_(g.cells(), prm.top_pressure_Pa),
      eps_(g.cells(), 1.0),
      k_(g.cells(), 0.0),
      ur_(g.cells(), 0.0),
      uz_(g.cells(), 0.0),
      solver_(std::make_unique<Solver>()) {}

PorePressure::~PorePressure() = default;

void PorePressure::fill(double p_Pa) {
  std::fill(p_.begin(), p_.end(), p_Pa);
}

double PorePressure::gas_content_Pa_m3() const {
  double m = 0;
  for (int j = 0; j < g_.nz; ++j)
    for (int i = 0; i < g_.nr; ++i) {
      const std::size_t c = g_.index(i, j);
      m += eps_[c] * p_[c] * g_.volume(i);
    }
  return m;
}

namespace {

/// Harmonic mean of the two cells' mobilities k / mu (0 if either is 0).
double face_mobility(double ka, double kb, double mu) {
  return ka > 0 && kb > 0 ? 2 * ka * kb / ((ka + kb) * mu) : 0.0;
}

}  // namespace

// The explicit upwind transport of eps p with the grains: subtracts dt x the net outflow of each
// cell from rhs (in units of eps p V) and records the CFL number and the outflow through the top.
void PorePressure::add_transport(double dt_s, std::vector<double>& rhs) {
  const double dr = g_.dr(), dz = g_.dz();
  cfl_ = 0;
  auto move = [&](std::size_t a, std::size_t b, double u, double area, double h) {
    const double q = u > 0 ? eps_[a] * p_[a] : eps_[b] * p_[b];  // (eps p) upwind
    const double f = dt_s * u * area * q;
    rhs[a] -= f;
    rhs[b] += f;
    cfl_ = std::max(cfl_, std::abs(u) * dt_s / h);
  };
  for (int j = 0; j < g_.nz; ++j)
    for (int i = 0; i < g_.nr; ++i) {
      const std::size_t c = g_.index(i, j);
      if (i + 1 < g_.nr) {
        const std::size_t e = g_.index(i + 1, j);
        move(c, e, 0.5 * (ur_[c] + ur_[e]), g_.radial_face_area(i), dr);
      }
      if (j + 1 < g_.nz) {
        const std::size_t n = g_.index(i, j + 1);
        move(c, n, 0.5 * (uz_[c] + uz_[n]), g_.axial_face_area(i), dz);
      } else {  // the open top: out with the cell's eps p, in with the cell's eps at p_top
        const double u = uz_[c];
        const double q = u > 0 ? eps_[c] * p_[c] : eps_[c] * prm_.top_pressure_Pa;
        const double f = dt_s * u * g_.axial_face_area(i) * q;
        rhs[c] -= f;
        outflow_ += f;
        cfl_ = std::max(cfl_, std::abs(u) * dt_s / dz);
      }
    }
}

int PorePressure::step(double dt_s, const std::vector<double>& eps_old) {
  const std::size_t n = g_.cells();
  const double dr = g_.dr(), dz = g_.dz(), mu = prm_.viscosity_Pa_s, pt = prm_.top_pressure_Pa;
  outflow_ = 0;
  // right-hand side: the old content, the transport with the grains, the bottom inflow
  std::vector<double> rhs(n), rhs0(n);
  for (int j = 0; j < g_.nz; ++j)
    for (int i = 0; i < g_.nr; ++i) {
      const std::size_t c = g_.index(i, j);
      rhs0[c] = eps_old[c] * p_[c] * g_.volume(i);
    }
  add_transport(dt_s, rhs0);
  if (prm_.bottom_inflow_m_per_s != 0)
    for (int i = 0; i < g_.nr; ++i) {
      const double f = dt_s * prm_.bottom_inflow_m_per_s * g_.axial_face_area(i) * pt;
      rhs0[g_.index(i, 0)] += f;
      outflow_ -= f;
    }
  std::vector<double> pit = p_;  // the iterate the face coefficients are taken at
  Eigen::VectorXd x(static_cast<Eigen::Index>(n));
  std::vector<double> lam_top(static_cast<std::size_t>(g_.nr), 0.0);
  int solves = 0;
  for (; solves < std::max(1, prm_.max_picard);) {
    auto& T = solver_->trip;
    T.clear();
    std::vector<double> diag(n, 0.0);
    rhs = rhs0;
    auto link = [&](std::size_t a, std::size_t b, double area, double h) {
      const double lam =
          dt_s * area / h * face_mobility(k_[a], k_[b], mu) * 0.5 * (pit[a] + pit[b]);
      diag[a] += lam;
      diag[b] += lam;
      T.emplace_back(static_cast<int>(std::max(a, b)), static_cast<int>(std::min(a, b)), -lam);
    };
    for (int j = 0; j < g_.nz; ++j)
      for (int i = 0; i < g_.nr; ++i) {
        const std::size_t c = g_.index(i, j);
        diag[c] += eps_[c] * g_.volume(i);
        if (i + 1 < g_.nr) link(c, g_.index(i + 1, j), g_.radial_face_area(i), dr);
        if (j + 1 < g_.nz) {
          link(c, g_.index(i, j + 1), g_.axial_face_area(i), dz);
        } else {  // Dirichlet p_top at the top face, half a cell away
          const double lam =
              dt_s * g_.axial_face_area(i) / (0.5 * dz) * k_[c] / mu * 0.5 * (pit[c] + pt);
          diag[c] += lam;
          rhs[c] += lam * pt;
          lam_top[static_cast<std::size_t>(i)] = lam;
        }
      }
    for (std::size_t c = 0; c < n; ++c)
      T.emplace_back(static_cast<int>(c), static_cast<int>(c), diag[c]);
    Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    A.setFromTriplets(T.begin(), T.end());
    if (!solver_->analysed) {
      solver_->chol.analyzePattern(A);
      solver_->analysed = true;
    }
    solver_->chol.factorize(A);
    if (solver_->chol.info() != Eigen::Success)
      throw RunRefused(
          "gas pressure: CHOLMOD factorisation failed (a porosity or permeability "
          "of the grid is not positive)");
    const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), static_cast<Eigen::Index>(n));
    x = solver_->chol.solve(b);
    ++solves;
    double change = 0;
    for (std::size_t c = 0; c < n; ++c) {
      change = std::max(change, std::abs(x[static_cast<Eigen::Index>(c)] - pit[c]));
      pit[c] = x[static_cast<Eigen::Index>(c)];
    }
    if (solves > 1 && change < prm_.picard_tol * pt) break;
  }
  // the top face's diffusive outflow, with the coefficients of the last solve
  for (int i = 0; i < g_.nr; ++i)
    outflow_ += lam_top[static_cast<std::size_t>(i)] * (pit[g_.index(i, g_.nz - 1)] - pt);
  for (std::size_t c = 0; c < n; ++c) {
    if (!std::isfinite(pit[c]) || !(pit[c] > 0))
      throw RunRefused("gas pressure: a non-positive or non-finite pressure after a step of " +
                       std::to_string(dt_s) +
                       " s; lower the gas step (granular.gas_coupling_steps)");
  }
  p_ = pit;
  return solves;
}

// (the bottom: closed, or Darcy's gradient of the inflow there)
double PorePressure::bottom_face_gradient(int i) const {
  const std::size_t c = g_.index(i, 0);
  return k_[c] > 0 ? -prm_.bottom_inflow_m_per_s * prm_.top_pressure_Pa / p_[c] *
                         prm_.viscosity_Pa_s / k_[c]
                   : 0.0;
}

double PorePressure::bottom_face_pressure_Pa(int i) const {
  return p_[g_.index(i, 0)] - 0.5 * g_.dz() * bottom_face_gradient(i);
}

void PorePressure::gradient(std::vector<double>& gr, std::vector<double>& gz) const {
  const std::size_t n = g_.cells();
  gr.assign(n, 0.0);
  gz.assign(n, 0.0);
  const double dr = g_.dr(), dz = g_.dz();
  for (int j = 0; j < g_.nz; ++j)
    for (int i = 0; i < g_.nr; ++i) {
      const std::size_t c = g_.index(i, j);
      const double west = i > 0 ? (p_[c] - p_[g_.index(i - 1, j)]) / dr : 0.0;
      const double east = i + 1 < g_.nr ? (p_[g_.index(i + 1, j)] - p_[c]) / dr : 0.0;
      const double south = j > 0 ? (p_[c] - p_[g_.index(i, j - 1)]) / dz : bottom_face_gradient(i);
      const double north = j + 1 < g_.nz ? (p_[g_.index(i, j + 1)] - p_[c]) / dz
                                         : (prm_.top_pressure_Pa - p_[c]) / (0.5 * dz);
      gr[c] = 0.5 * (west + east);
      gz[c] = 0.5 * (south + north);
    }
}

}  // namespace fj::granular::gas
