// focusjet analysis: coarse-graining of DEM grain velocities onto an axisymmetric (r, z) field,
// and a quantitative comparison of two velocity fields.
//
// Coarse-graining after Goldhirsch (2010, Granular Matter 12, 239) and Weinhart, Thornton, Luding
// & Bokhove (2012, Granular Matter 14, 289; the MercuryDPM coarse-graining tools): with a kernel
// phi of width w, the mass density rho(x) = sum_i m_i phi(x - x_i) and the momentum density
// p(x) = sum_i m_i v_i phi(x - x_i) give the velocity V = p / rho. Here the kernel is a Gaussian
// phi(x) = exp(-|x|^2 / (2 w^2)) / ((2 pi)^(3/2) w^3), cut off at 3 w (the cut mass is
// renormalised away because V is a ratio). Axisymmetric fields: every grain is rotated about the
// tube axis into the half-plane theta = 0 (position (r_i, 0, z_i), velocity (v_r, v_theta, v_z)),
// which is the azimuthal average of the 3-D field. The kernel is then a 2-D Gaussian in (r, z);
// the number density used to mask points with too few grains is that weight divided by the ring
// length 2 pi max(r, w) (approximate within w of the axis).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace fj::analysis {

struct Grain {
  double x_m, y_m, z_m;  ///< position, tube axis along z through x = y = 0
  double vx, vy, vz;     ///< velocity [m/s]
  double mass_kg;
};

struct AxiPoint {
  double r_m, z_m;
};

struct AxiVelocity {
  double v_r = 0, v_z = 0;  ///< coarse-grained velocity [m/s]
  double weight = 0;        ///< approximate number density of grains [1/m^3] (for the mask)
  bool valid = false;       ///< weight above the threshold
};

/// Coarse-grains the grains onto the points with a Gaussian of width `w_m`. Points whose kernel
/// weight is below `min_weight_fraction` times the median weight of all points are marked
/// invalid (outside the packing, or at its ragged edge).
std::vector<AxiVelocity> coarse_grain_axisymmetric(const std::vector<Grain>& grains,
                                                   const std::vector<AxiPoint>& points, double w_m,
                                                   double min_weight_fraction = 0.3);

struct FieldComparison {
  double correlation = 0;  ///< Pearson correlation of (v_r, v_z) stacked over the points
  /// Pearson correlation of each component over the points (0 when either field is constant).
  /// The stacked value is dominated by the offset between the mean v_z and the mean v_r (two
  /// fields that are both ~uniform upward correlate near 1 stacked); these are not.
  double correlation_r = 0, correlation_z = 0;
  double relative_l2 = 0;  ///< ||a - b|| / ||b|| over the points
  std::size_t n_points = 0;
};

/// Compares field a against reference b on the points where mask is true (both given as
/// (v_r, v_z) pairs, typically scaled by U0).
FieldComparison compare_fields(const std::vector<std::array<double, 2>>& a,
                               const std::vector<std::array<double, 2>>& b,
                               const std::vector<bool>& mask);

}  // namespace fj::analysis
