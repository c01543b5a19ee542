// focusjet: the scene both media share: a test tube of inner diameter D partly filled to L_G,
// dropped from H onto a steel floor (Kobayashi, Pradipto & Tagawa, "Granular focused jet").
//
// U0 = sqrt(2 g H) + V' (the paper's Eq. 1), V' the rebound speed of the tube.
#pragma once

#include "common/registry.hpp"

namespace fj {

struct Scene {
  double tube_inner_diameter_m = 14.2e-3;
  double fill_height_m = 40e-3;           ///< L_G, measured at the wall (contact line)
  double drop_height_m = 30e-3;           ///< H
  double rebound_velocity_m_per_s = 0.0;  ///< V'
  double gravity_m_per_s2 = 9.81;

  double tube_radius_m() const { return 0.5 * tube_inner_diameter_m; }
  /// Impact speed sqrt(2 g H) [m/s].
  double impact_speed_m_per_s() const;
  /// U0 = sqrt(2 g H) + V' [m/s] (paper Eq. 1).
  double U0_m_per_s() const { return impact_speed_m_per_s() + rebound_velocity_m_per_s; }
};

/// The paper's tube: inner diameter of the experiment's test tube [m] (Kobayashi, Pradipto &
/// Tagawa, "Granular focused jet": 14.2 mm).
inline constexpr double kPaperTubeDiameter_m = 14.2e-3;
/// The paper's Eq. 2 window: V_jet = (L_jet - dH) / dt at dt = 10 ms after the stop [s].
inline constexpr double kPaperWindow_s = 10e-3;

/// The window that keeps the paper's dimensionless time t U0 / R_T in a tube of inner diameter
/// `tube_diameter_m` at the same U0: kPaperWindow_s * D / kPaperTubeDiameter_m [s] (10 ms in the
/// paper's tube; 0.634 ms in a 0.9 mm DEM tube 20 grains of 45 um across).
inline double matched_window_s(double tube_diameter_m) {
  return kPaperWindow_s * tube_diameter_m / kPaperTubeDiameter_m;
}

/// Declares the scene.* keys (fixed names, see README) in the schema.
void register_scene_keys(Schema& s);
Scene scene_from(const Case& c);

/// The `demo.scene` run kind: derived scene numbers, and a sample HDF5/XDMF output.
void register_demo(Registry& r);

}  // namespace fj
