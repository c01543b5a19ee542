// focusjet cavitation: the whole compressible impact of one case (impact loading -> 1-D column
// acoustics with column separation -> nuclei cloud at the bottom), and the interface the liquid
// jet solver can use to couple to it (BottomHistory).
//
// Coupling contract: the jet solver gets, as functions of time after contact,
// the bottom pressure p(0, t), the pressure impulse at the bottom, its excess over the
// incompressible rigid-column impulse rho L_G dv(t), and the cavity volume (column-separation gap
// times the tube cross-section, plus the nuclei cloud volume). The cavity acts as a moving bottom
// boundary of volume flux dV/dt / A.
#pragma once

#include <vector>

#include "common/registry.hpp"
#include "liquid/cavitation/acoustics.hpp"
#include "liquid/cavitation/bubble.hpp"
#include "liquid/cavitation/check.hpp"

namespace fj::liquid::cavitation {

struct BottomHistory {
  std::vector<double> t_s;
  std::vector<double> p_bottom_Pa;        ///< absolute
  std::vector<double> dv_m_per_s;         ///< tube velocity change since contact
  std::vector<double> u_surface_m_per_s;  ///< 1-D velocity change of the free surface
  std::vector<double> gap_volume_m3;      ///< column-separation cavity (1-D gap x area)
  std::vector<double> cloud_volume_m3;    ///< sum of the nuclei volumes (one-way coupled)
  double p_ref_Pa = 0, rho_kg_per_m3 = 0, fill_height_m = 0, area_m2 = 0;

  double p_bottom_at(double t) const;
  double cavity_volume_at(double t) const;  ///< gap + cloud [m^3]
  /// Integral of p - p_ref at the bottom from 0 to t [Pa s].
  double impulse_Pa_s(double t) const;
  /// rho L_G dv(t): the impulse of an incompressible rigid column with the same deceleration.
  double incompressible_impulse_Pa_s(double t) const;
  double extra_impulse_Pa_s(double t) const {
    return impulse_Pa_s(t) - incompressible_impulse_Pa_s(t);
  }
};

struct NucleusResult {
  double R0_m = 0;
  BubbleResult r;
};

struct CavitationRun {
  CavitationCheck check;
  ImpactLoading impact;
  ColumnParams column_params;
  ColumnResult column;
  bool bubbles_included = false;
  double blake_pressure_Pa = 0;  ///< of the median nucleus (0 when sigma = 0)
  std::vector<NucleusResult> nuclei;
  BottomHistory bottom;
};

/// Log-normal size classes: R_i = median exp(s Phi^-1((i + 1/2)/N)), i = 0..N-1.
std::vector<double> nucleus_radii(int n, double median_m, double log_std);

/// Runs everything for the parameters; `log` (optional) gets progress lines. Throws RunRefused
/// when a nucleus cannot be integrated within bubble.max_steps (the message names it), and the
/// blake refusal of the parameters (CavitationParams::blake_refusal).
CavitationRun simulate_cavitation(const CavitationParams& p, Log* log = nullptr);
/// The same from a case (cavitation_params_from).
CavitationRun simulate_cavitation(const Case& c, Log* log = nullptr);

/// The coupling interface: simulate_cavitation(c).bottom.
BottomHistory bottom_history(const Case& c);

}  // namespace fj::liquid::cavitation
