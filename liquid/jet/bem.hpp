// focusjet: axisymmetric boundary-integral (BEM) Laplace solver in the tube.
//
// Ring-source Green's function of the axisymmetric Laplace equation, G = rho K(m) / (pi sqrt(A)),
// and its normal derivative with the complete elliptic integrals K, E (Abramowitz & Stegun
// 17.3.34/36 polynomials, checked against GSL in the tests), as in the boundary-integral jet
// codes of Oguz & Prosperetti (1993, JFM 257), Peters et al. (2013, JFM 719) and Gordillo,
// Onuki & Tagawa (2020, JFM 894). Linear elements on straight segments, collocation at the nodes;
// the free-term coefficient c(x) and the principal value are taken from the rigid-mode identity
// (phi = 1 gives zero flux), so corners (contact line) need no special formula.
//
// The boundary is a chain of nodes in the meridian plane: the free surface from the axis to the
// contact line (Dirichlet: phi given, dphi/dn unknown), then the tube wall r = R down to z = 0
// (Neumann: dphi/dn given), and optionally the bottom z = 0 back to the axis. Without the bottom
// (`image_bottom`), the no-flux bottom is exact through the mirror image z -> -z of the Green's
// function (only fields even in z, i.e. dphi/dz = 0 at z = 0, are represented).
#pragma once

#include <functional>
#include <vector>

namespace fj::liquid::jet {

/// Complete elliptic integrals of the first and second kind, parameter m = k^2 in [0, 1).
double ellip_K(double m);
double ellip_E(double m);
/// The same as functions of the complementary parameter m1 = 1 - m (accurate as m -> 1).
double ellip_K1(double m1);
double ellip_E1(double m1);

/// Ring kernels at field point (r, z) [m] of a source ring (rho, zeta) with meridian normal
/// (n_rho, n_zeta): G [m] (already integrated over the azimuth, per unit meridian length) and
/// dG/dn_source [-].
struct RingKernel {
  double G, dGdn;
};
RingKernel ring_kernel(double r, double z, double rho, double zeta, double nrho, double nzeta);

struct Node {
  double r, z;
};

/// The tube boundary problem. Surface nodes run from the axis (r = 0) to the contact line
/// (r = R); wall nodes are generated from the contact line down to z = 0 and, without
/// `image_bottom`, bottom nodes from (R, 0) back to the axis.
struct BemProblem {
  std::vector<Node> surface;   ///< axis -> contact line [m]
  std::vector<double> phi_s;   ///< potential at the surface nodes [m^2/s]
  double R = 7.1e-3;           ///< tube radius [m]
  int wall_nodes = 40;         ///< uniform wall nodes below the contact line if wall_z empty
  std::vector<double> wall_z;  ///< explicit wall node heights below the contact line,
                               ///< descending, last = 0 [m] (see wall_nodes_z)
  int bottom_nodes = 20;       ///< nodes on the bottom without image (>= 2)
  bool image_bottom = true;    ///< no-flux bottom by images (else discretised)
  /// Neumann data dphi/dn on wall/bottom at a point with outward normal (nr, nz) (null = 0).
  std::function<double(double r, double z, double nr, double nz)> flux;
};

struct BemSolution {
  std::vector<Node> nodes;  ///< all nodes: surface, wall, bottom
  std::vector<double> phi;  ///< potential at every node
  std::vector<double> q_s;  ///< dphi/dn (outward) at the surface nodes
  std::size_t n_surface = 0;
  double residual = 0;  ///< relative residual of the dense LU solve
};

BemSolution solve(const BemProblem& p);

/// dphi/dz along the wall at the contact line (the last surface node) from the wall side: the
/// one-sided second-order difference of the solved potential at the contact line and the two
/// wall nodes below it [m/s]; it uses the solved wall potential instead of the surface-side flux
/// q_s of the corner node (both converge at first order at the corner, tests/jet). 0 with fewer
/// than two wall nodes.
double wall_derivative_at_contact_line(const BemSolution& s);

/// Potential at an interior point from the boundary solution (Green's representation formula).
double interior_phi(const BemProblem& p, const BemSolution& s, double r, double z);

/// The same at many points (the boundary chain is built once) [m^2/s].
std::vector<double> interior_phi(const BemProblem& p, const BemSolution& s,
                                 const std::vector<Node>& points);

/// Wall node z-coordinates from the contact line z_cl [m] down to 0, graded so that the first
/// spacing matches `h_cl` [m] and growing by at most 15 % per node to `h_max`. Deeper than
/// `depth_far` [m] below the contact line the spacing keeps growing (15 % per node) to `h_far`
/// [m] when h_far > h_max: there the disturbance of the free surface has decayed like
/// exp(-j'_1 depth / R) (j'_1 = 3.83, the first tube mode), phi is nearly constant along the wall
/// and linear elements carry it with few nodes.
std::vector<double> wall_nodes_z(double z_cl, double h_cl, double h_max, double h_far = 0,
                                 double depth_far = 0);

}  // namespace fj::liquid::jet
