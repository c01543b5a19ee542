// focusjet granular gas: the axisymmetric r-z grid of the pore gas and the grain <-> cell kernel.
//
// Why r-z: the tube is a cylinder and the jet is axisymmetric on average, so an r-z grid fits the
// tube wall exactly (no staircase: the wall is the grid's outer face, impermeable by construction)
// and needs nr x nz cells where a Cartesian grid of the same spacing needs ~ nr^2 x nz; the price
// is that non-axisymmetric fluctuations of the packing are averaged over the azimuth, and that the
// cells near the axis hold few grains (the porosity there is the noisiest).
//
// The kernel (cloud-in-cell, Birdsall & Fuss, J. Comput. Phys. 3, 494, 1969): a grain at (r, z)
// gives each of the (up to) four cells whose centres surround it the bilinear hat weight of its
// distance to their centres (clamped to the first / last centre at the axis, the wall, the bottom
// and the top, so the weights of a grain always sum to 1: the deposit is conservative). A field
// deposited per unit volume divides by the kernel's own volume V_k(c) = int W_c dV (exact for a
// uniform field, so a uniform packing gives a uniform porosity also at the axis, where the plain
// geometric volume would overestimate the solid fraction of the first ring by 13/12: the volume
// weighting of Verboncoeur, J. Comput. Phys. 174, 421, 2001, in its simplest form). The same
// weights interpolate a cell field back to a grain (the transpose), so what the grains receive
// from the cells is, term by term, minus what the cells receive from the grains.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace fj::granular::gas {

/// A cell-centred r-z grid: r in [0, r_max_m], z in [z_min_m, z_max_m], nr x nz cells; cell
/// index c = j * nr + i (i radial, j axial).
struct AxiGrid {
  int nr = 1, nz = 1;
  double r_max_m = 1, z_min_m = 0, z_max_m = 1;

  AxiGrid() = default;
  AxiGrid(int nr_cells, int nz_cells, double r_max, double z_min, double z_max);
  double dr() const { return r_max_m / nr; }
  double dz() const { return (z_max_m - z_min_m) / nz; }
  std::size_t cells() const { return static_cast<std::size_t>(nr) * static_cast<std::size_t>(nz); }
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nr) + static_cast<std::size_t>(i);
  }
  double r_centre(int i) const { return (i + 0.5) * dr(); }
  double z_centre(int j) const { return z_min_m + (j + 0.5) * dz(); }
  /// Geometric volume of ring cell (i, j) [m^3].
  double volume(int i) const;
  /// Area of the radial face between cells i and i + 1 (at r = (i + 1) dr) [m^2].
  double radial_face_area(int i) const;
  /// Area of an axial face of ring i [m^2].
  double axial_face_area(int i) const;
  /// True if (r, z) lies in the grid (closed box).
  bool covers(double r, double z) const;
};

/// The kernel weights of one point: up to four cells and their weights (sum 1).
struct Stencil {
  std::array<std::size_t, 4> cell{};
  std::array<double, 4> w{};
  std::size_t n = 0;
};

/// The cloud-in-cell kernel of an AxiGrid (see the file comment).
class CicKernel {
 public:
  explicit CicKernel(const AxiGrid& g);
  const AxiGrid& grid() const { return g_; }
  /// The weights of the point at radius r and height z (clamped into the grid).
  Stencil weights(double r, double z) const;
  /// The kernel's own volume of each cell, int W_c dV [m^3] (sums to the grid's volume).
  const std::vector<double>& kernel_volume() const { return vk_; }
  /// Adds value x w_c to out[c] for the stencil's cells (the deposit of one grain).
  static void deposit(const Stencil& s, double value, std::vector<double>& out) {
    for (std::size_t k = 0; k < s.n; ++k) out[s.cell[k]] += s.w[k] * value;
  }
  /// The interpolation of a cell field at the stencil's point: sum_c w_c field[c] (the transpose).
  static double interpolate(const Stencil& s, const std::vector<double>& field) {
    double v = 0;
    for (std::size_t k = 0; k < s.n; ++k) v += s.w[k] * field[s.cell[k]];
    return v;
  }

 private:
  AxiGrid g_;
  std::vector<double> vk_;
};

}  // namespace fj::granular::gas
