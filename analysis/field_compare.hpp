// focusjet analysis: the paper's Fig. 5 made quantitative. The potential-flow velocity jump right
// after the stop (pressure impulse, liquid/; Cooker & Peregrine 1995, Antkowiak et al. 2007)
// against the coarse-grained DEM grain velocity shortly after impact (coarse_grain.hpp), both in
// the pre-impact frame and scaled by U0, on one grid of points in tube units near the meniscus.
//
// Both columns are put on the same normalised grid: xi = r / R and zeta = (L_wall - z) / R, the
// depth below the contact-line height in tube radii (R and L_wall are each medium's own tube
// radius and fill height at the wall; the DEM tube is the scaled one of coupling/mapping.hpp).
// A point enters the comparison when it lies in the liquid, within `band_over_R` tube radii below
// the liquid's free surface, and has enough grains under the DEM kernel.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "analysis/coarse_grain.hpp"

namespace fj::analysis {

/// The pressure-impulse solution as liquid.pressure_impulse writes it (fields.h5).
struct ImpulseField {
  std::vector<std::array<double, 2>> node_rz_m;      ///< mesh nodes (r, z)
  std::vector<std::array<double, 2>> du_m_per_s;     ///< velocity jump (r, z) at the nodes
  std::vector<std::array<std::int64_t, 3>> corners;  ///< triangle corner nodes
  std::vector<double> surface_r_m, surface_z_m;      ///< free-surface nodes
  double U0_m_per_s = 0;
};
/// Reads RUNDIR/fields.h5 of a liquid.pressure_impulse run.
ImpulseField read_impulse_field(const std::filesystem::path& fields_h5);

/// Grains of a granular.jet snapshot (grains_NNNNN.h5, tube frame) with equal masses.
std::vector<Grain> read_grain_snapshot(const std::filesystem::path& h5, double* time_s = nullptr);

struct FieldCompareParams {
  double liquid_radius_m = 7.1e-3, liquid_fill_m = 40e-3;  ///< R and L_G at the wall
  double dem_radius_m = 0.45e-3, dem_fill_m = 2.5e-3;      ///< the DEM tube's R and fill height
  double U0_m_per_s = 1.0;
  double kernel_width_m = 67.5e-6;  ///< DEM coarse-graining width w (1.5 d)
  double band_over_R = 1.0;         ///< depth band below the free surface [tube radii]
  int n_r = 24, n_z = 40;           ///< grid over xi in (0, 1), zeta in (0, zeta_max)
  /// Grains are in the tube frame; adding U0 e_z puts them in the pre-impact frame of du.
  bool grains_in_tube_frame = true;
};

struct FieldRow {
  double xi, zeta;       ///< r / R, depth below the contact-line height / R
  double liq_r, liq_z;   ///< du / U0
  double dem_r, dem_z;   ///< coarse-grained v / U0 (pre-impact frame)
  bool in_band = false;  ///< entered the comparison
};

struct FieldCompareResult {
  FieldComparison cmp;  ///< over the rows in the band
  std::vector<FieldRow> rows;
};

/// Liquid du at (r, z) by linear interpolation in the mesh triangle that contains it; false when
/// outside the liquid.
bool interpolate_impulse(const ImpulseField& f, double r_m, double z_m, std::array<double, 2>& du);

FieldCompareResult compare_impulse_with_dem(const ImpulseField& liquid,
                                            const std::vector<Grain>& grains,
                                            const FieldCompareParams& p);

}  // namespace fj::analysis
