// focusjet liquid: P1/P2 Lagrange FEM for the axisymmetric Laplace equation on the liquid column.
//
// Weak form with the axisymmetric weight r (the 2 pi of the volume element cancels):
//   find P with P = P_D on the free surface such that for all v vanishing there
//   int r grad P . grad v dr dz = int r s v dr dz + int_{bottom, wall} r g v ds,
// g = dP/dn the outward normal derivative (natural condition; the axis r = 0 needs nothing: the
// weight vanishes there, which is the regularity condition dP/dr = 0). P2 elements are
// isoparametric on the mapped mesh (geometry.hpp). Assembly: element loop with OpenMP
// thread-local triplets into Eigen sparse matrices; the SPD system is solved by CHOLMOD
// (SuiteSparse, through Eigen::CholmodDecomposition) or, when built with PETSc, by a PETSc KSP.
//
// Flux recovery: the outward normal derivative on the Dirichlet (free-surface) boundary is
// recovered from the residual of the discrete equations at the Dirichlet nodes (the
// "variationally consistent" or Galerkin boundary flux, e.g. Carey, Chow & Seager 1985; Melbo &
// Kvamsdal 2003): int_Gamma r lambda_h phi_i ds = a(P_h, phi_i) - l(phi_i) for every surface node
// i, a small r-weighted boundary mass system. It converges faster than differentiating P_h at the
// surface and is exact when P is in the FE space.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "liquid/geometry.hpp"

namespace fj::liquid {

using Fn = std::function<double(double r, double z)>;

/// Data of the mixed problem -(1/r) d/dr (r dP/dr) - d2P/dz2 = s. Empty functions mean zero.
struct LaplaceData {
  Fn source;         ///< s
  Fn bottom_flux;    ///< dP/dn on z = 0, n = -e_z outward
  Fn wall_flux;      ///< dP/dn on r = R, n = +e_r outward
  Fn surface_value;  ///< P on the free surface
};

enum class Backend { Cholmod, Petsc };

struct SolverOptions {
  Backend backend = Backend::Cholmod;
  std::string petsc_options;  ///< e.g. "-ksp_type cg -pc_type gamg" (PETSc builds only)
  double rtol = 1e-12;        ///< PETSc KSP relative tolerance
  int threads = 1;            ///< OpenMP threads for the assembly
  /// CHOLMOD fill-reducing ordering. Default: CHOLMOD's own choice (AMD, and METIS too when AMD
  /// fills much, keeping the better; at 4.4 M dofs the METIS attempt is a third of the solve
  /// time, at 0.7 M dofs METIS alone halves the flops but its analysis costs as much): or force
  /// Amd or Metis.
  enum class Ordering { CholmodDefault, Amd, Metis } ordering = Ordering::CholmodDefault;
};

struct FemSolution {
  std::vector<double> u;                 ///< nodal values, every mesh node
  std::vector<double> surface_flux;      ///< recovered dP/dn (outward) at mesh.surface_nodes
  std::vector<double> surface_residual;  ///< a(P_h, phi_i) - l(phi_i) at mesh.surface_nodes
  std::size_t dofs = 0;                  ///< free unknowns
  std::size_t nnz = 0;                   ///< stored non-zeros of the free-free matrix
  double assembly_s = 0, solve_s = 0, recovery_s = 0;
  double analyze_s = 0;  ///< CHOLMOD ordering + symbolic analysis (part of solve_s)
  double factor_nnz = 0, factor_flops = 0;  ///< CHOLMOD nnz(L) and factorisation flop count
  int iterations = 0;                       ///< Krylov iterations (PETSc), 0 for CHOLMOD
};

/// Assembles and solves. Throws fj::RunRefused for an element with a non-positive Jacobian, or
/// when the backend is not available in this build.
FemSolution solve_laplace(const Mesh& mesh, const LaplaceData& data, const SolverOptions& opt);

/// EXPERIMENTAL, not used by the run kind (its truncation error stagnates, see docs): dP/dn at the
/// apex extracted from superconvergent weighted residual moments over r < delta.
double apex_flux_extracted(const Mesh& mesh, const FemSolution& sol, double delta_m, int K);

/// Recovered surface flux at profile parameter t (the FE trace interpolated on the surface edge).
double surface_flux_at(const Mesh& mesh, const FemSolution& sol, double t);

/// P_h at the physical point of (element e, reference coordinates x, y).
struct FieldErrors {
  double l2 = 0;  ///< sqrt(int r (u_h - u)^2)
  double h1 = 0;  ///< sqrt(int r |grad(u_h - u)|^2)
};
FieldErrors field_errors(const Mesh& mesh, const std::vector<double>& u, const Fn& exact,
                         const std::function<std::array<double, 2>(double, double)>& grad);

/// sqrt(int_Gamma r (lambda_h - lambda)^2 ds) / sqrt(int_Gamma r ds), lambda_h the recovered flux.
double surface_flux_error(const Mesh& mesh, const FemSolution& sol, const Fn& exact_flux);

/// int r |grad u_h|^2 dr dz (times 2 pi / (2 rho) gives the kinetic energy of -grad P / rho).
double energy_integral(const Mesh& mesh, const std::vector<double>& u);

/// Area-weighted average of the element gradients at each node: (dP/dr, dP/dz).
std::vector<std::array<double, 2>> nodal_gradient(const Mesh& mesh, const std::vector<double>& u);

/// int_bottom r P dr (used for the kinetic energy by Green's identity, a cross-check).
double bottom_moment(const Mesh& mesh, const std::vector<double>& u);

/// True when this build has the PETSc backend.
bool petsc_available();

}  // namespace fj::liquid
