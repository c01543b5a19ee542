// focusjet coupling: one comparison scene mapped onto both solvers.
//
// The scene is the paper's (Kobayashi, Pradipto & Tagawa, "Granular focused jet"): a tube of
// inner diameter D_T filled to L_G and stopped from U0 = sqrt(2 g H) + V'. The liquid solvers
// take it as it is. The DEM cannot hold the real tube (14.2 mm of 45 um grains is ~10^9 grains),
// so, like the paper's LIGGGHTS runs, it uses a scaled tube of D_dem = n_d d (the paper and the
// anchor scene: n_d = 20) with the same aspect ratio L_G / D_T (geometric similarity) and the
// same U0:
//   L_G,dem = L_G D_dem / D_T,   N = phi (pi D_dem^2 / 4) L_G,dem / (pi d^3 / 6).
// With n_d = 20, d = 45 um and phi = 0.574 this gives the paper's N = 10k / 20k / 35k at
// L_G,dem = 0.22 / 0.43 / 0.75 L_T,dem (anchors/dem-baseline), i.e. L_G = 21 / 41 / 72 mm in the
// real tube. The granular run measures its own fill height; the comparison reports
// L_G,equivalent = fill_height_dem D_T / D_dem next to the requested L_G.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fj::coupling {

/// One case-key override of a run: `key = value`, the value as it would be written after
/// `--set key=` (a number, a string, a TOML array). The comparison study builds its runs from
/// these and renders them as `--set` arguments only where it starts a child run.
struct Override {
  std::string key;
  std::string value;
  bool operator==(const Override&) const = default;
};
using Overrides = std::vector<Override>;

/// An override of a real-valued key, written with 15 significant digits.
Override set_real(const std::string& key, double v);
/// An override of an integer key.
Override set_integer(const std::string& key, std::int64_t v);
/// The `key=value` arguments of `--set` for these overrides.
std::vector<std::string> to_set_arguments(const Overrides& o);

/// The real scene of one comparison point.
struct ScenePoint {
  double tube_inner_diameter_m = 14.2e-3;
  double fill_height_m = 40e-3;  ///< L_G at the wall [m]
  double drop_height_m = 30e-3;  ///< H [m]
  double rebound_velocity_m_per_s = 0.0;
  double particle_diameter_m = 45e-6;  ///< d (granular only) [m]
};

/// The scaled DEM tube of one point (see the header comment).
struct DemMapping {
  double tube_diameter_m = 0;  ///< D_dem = n_d d [m]
  double fill_height_m = 0;    ///< L_G,dem [m]
  double tube_length_m = 0;    ///< L_T,dem: room above the fill for the jet [m]
  double scale = 0;            ///< D_dem / D_T [-]
  std::int64_t n_particles = 0;
};

/// Maps a point onto the DEM tube of `tube_diameter_grains` grain diameters filled at packing
/// fraction `packing_fraction`. Throws std::invalid_argument on non-positive input.
DemMapping map_to_dem(const ScenePoint& p, double tube_diameter_grains, double packing_fraction);

/// `--set` overrides that give a liquid case (liquid.jet, liquid.pressure_impulse,
/// liquid.cavitation) this point's scene.
Overrides liquid_sets(const ScenePoint& p);

/// `--set` overrides that give a granular.jet case this point's scaled scene and random packing.
Overrides granular_sets(const ScenePoint& p, const DemMapping& m, std::int64_t seed);

}  // namespace fj::coupling
