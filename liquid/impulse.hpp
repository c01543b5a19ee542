// focusjet liquid: the pressure impulse of the liquid column at the tube's stop.
//
// Pressure-impulse theory (Cooker & Peregrine 1995, J. Fluid Mech. 297, 193; Antkowiak, Bremond,
// Le Dizes & Villermaux 2007, J. Fluid Mech. 577, 241): an impact much shorter than the flow time
// changes the velocity by du = u_after - u_before = -grad(P) / rho, P = int p dt the pressure
// impulse, with Laplace(P) = 0 in the liquid, P = 0 on the free surface, and the normal velocity
// jump prescribed on the walls. Sign convention (z upward, tube and liquid falling at -U0 e_z
// before the stop): the bottom's velocity jumps by +U0 e_z, so du_z = U0 at z = 0, i.e.
// dP/dn = -rho du . n = rho U0 with the outward normal n = -e_z (P > 0 in the liquid); dP/dn = 0
// on the side wall (no radial velocity jump) and on the axis (symmetry).
//
// Frames: du is the velocity in the liquid's pre-impact frame (the frame falling with U0); the
// tube-frame velocity after the stop is u = du - U0 e_z (the tube's own velocity jump is U0,
// including a rebound V', paper Eq. 1). Hence f = du_z(apex)/U0 and the apex moves up relative
// to the tube at (f - 1) U0. Flat surface: f = 1, the column simply stops. Concave meniscus:
// focusing, f > 1 (hemisphere, deep column: f ~ 1.8; Antkowiak et al. 2007 Fig. 3).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/output.hpp"
#include "common/schema.hpp"
#include "liquid/fem.hpp"
#include "liquid/geometry.hpp"

namespace fj::liquid {

/// Result of one pressure-impulse solve with rho U0 = 1 (P in metres; multiply by rho U0).
struct ImpulseSolution {
  Mesh mesh;
  FemSolution fem;
  double f = 0;                  ///< du_z(apex)/U0, liquid pre-impact frame
  double contact_line_du_n = 0;  ///< du_n/U0 at the contact line (0 for theta < 90 deg)
  double energy_m3 = 0;          ///< int r |grad P|^2 dr dz with rho U0 = 1 [m^3]
  /// Surface normal velocity du_n / U0 = -dP/dn at profile parameter t in [0, 1].
  double surface_du_n(double t) const { return -surface_flux_at(mesh, fem, t); }
};

/// Solves the impulse problem (uniform bottom forcing dP/dn = 1).
ImpulseSolution solve_impulse(const Column& col, const MeshParams& mp, const SolverOptions& so);

/// Generic mixed problem on a column, for reuse (e.g. by the liquid jet): Dirichlet data on the
/// free surface, Neumann data on bottom and wall; returns the mesh, the solution and the
/// recovered outward normal derivative on the free surface (FemSolution::surface_flux, at
/// Mesh::surface_nodes; interpolate with surface_flux_at).
struct LaplaceSolution {
  Mesh mesh;
  FemSolution fem;
};
LaplaceSolution solve_column(const Column& col, const MeshParams& mp, const LaplaceData& data,
                             const SolverOptions& so);

/// Everything the run kind reads from a case (liquid.* and scene.* keys).
struct ImpulseCase {
  std::unique_ptr<Profile> profile;
  Column column;
  MeshParams mesh;
  SolverOptions solver;
  double density_kg_per_m3 = 0;
  double U0_m_per_s = 0;
  double fill_height_m = 0;
  std::string fill_reference;
};
/// Builds the column from a case; throws CaseError (bad keys) or RunRefused (impossible column).
ImpulseCase impulse_case(const Case& c);

/// Mesh-convergence study: refines P1 and P2 meshes of the case's column,
/// writes converge.csv into outdir and prints the table. Returns 0 on success.
/// Hook for `focusjet converge CASE` (which draws converge.png with analysis/plot_converge.py).
int converge(const Case& c, const std::filesystem::path& outdir, Log& log);

/// One row of the convergence table.
struct ConvergeRow {
  int order = 0;
  double h_over_R = 0;
  std::size_t dofs = 0;
  double f = 0, err_f = 0, assembly_s = 0, solve_s = 0;
  double err_profile = 0;        ///< max |du_n - ref| / U0 over the whole surface
  double err_profile_inner = 0;  ///< the same over r <= 0.9 R (away from the contact line)
};
/// The study itself (no files): levels h0, h0/2, ... for P1 and P2 against a reference: the
/// independent Bessel collocation (liquid/series.hpp) when it resolves the meniscus, else the
/// finest P2 mesh refined once more (named in *reference). `levels_p1`, `levels_p2` count the
/// levels.
std::vector<ConvergeRow> converge_study(const Column& col, const MeshParams& base,
                                        const SolverOptions& so, int levels_p1, int levels_p2,
                                        double* f_reference, std::string* reference = nullptr);

}  // namespace fj::liquid
