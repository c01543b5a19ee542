// focusjet cavitation: the cavitation check every liquid case can call.
//
// Cavitation number of an accelerated liquid column (Pan, Kiyama, Tagawa, Daily, Thomson, Hurd &
// Truscott 2017, PNAS 114, 8470): Ca = (p_r - p_v) / (rho a L_G), cavitation expected for Ca < 1,
// with a ~ U0 / tau the mean deceleration of the tube over the impact duration tau (U0 = sqrt(2 g
// H)
// + V'). Strouhal number of the impact (Kurihara, Kiyama & Tagawa 2024, J. Fluid Mech.; arXiv
// 2403.09929): St = L_G / (c tau) with c the effective (Korteweg) sound speed; the column behaves
// incompressibly up to St ~ 0.2 and cavitation starts from about there.
#pragma once

#include <string>
#include <vector>

#include "common/registry.hpp"
#include "liquid/cavitation/impact.hpp"
#include "liquid/cavitation/params.hpp"

namespace fj::liquid::cavitation {

/// Ca = (p_r - p_v) / (rho a L).
double cavitation_number(double p_r_Pa, double p_v_Pa, double rho, double a_m_per_s2, double L_m);
/// St = L / (c tau).
double strouhal_number(double L_m, double c_m_per_s, double tau_s);

struct CavitationCheck {
  double U0_m_per_s = 0;
  double impact_duration_s = 0;
  double impact_acceleration_m_per_s2 = 0;   ///< U0 / tau (used in Ca)
  double peak_acceleration_m_per_s2 = 0;     ///< of the a(t) profile
  double sound_speed_liquid_m_per_s = 0;     ///< bulk
  double sound_speed_effective_m_per_s = 0;  ///< Korteweg (or bulk if compliance is off)
  double fill_height_m = 0, density_kg_per_m3 = 0;
  double reference_pressure_Pa = 0, vapour_pressure_Pa = 0;
  double cavitation_number = 0, strouhal_number = 0;
  double water_hammer_pressure_Pa = 0;  ///< rho c_eff U0
  bool cavitation_expected = false;     ///< Ca < 1
  std::string impact_source;
};

/// Declares the cavitation.*, impact.* and bubble.* keys.
void register_keys(Schema& s);

/// The impact loading of the parameters (impact.model); throws RunRefused when the tube model
/// cannot be integrated.
ImpactLoading impact_from(const CavitationParams& p);
/// Korteweg-corrected sound speed [m/s] (the bulk speed if cavitation.wall_compliance is off).
double effective_sound_speed(const CavitationParams& p);
/// Ca, St and the flag for the impact loading L of the parameters p.
CavitationCheck cavitation_check(const CavitationParams& p, const ImpactLoading& L);
/// Ca, St and the flag (the impact loading of p).
CavitationCheck cavitation_check(const CavitationParams& p);
/// Whether the nuclei are integrated: bubble.include = on, or auto and Ca < 1.
bool bubbles_included(const BubbleKeys& b, const CavitationCheck& k);
/// Tait B [Pa]: bubble.tait_B_Pa, or rho c^2 / n - p_r from the bulk sound speed when it is 0.
double tait_B_Pa(const CavitationParams& p);
/// Writes cavitation_number, strouhal_number, cavitation_expected, impact_acceleration_m_per_s2,
/// impact_duration_s (and U0, c_eff, rho c U0) into a run's summary.json.
void write_summary(const CavitationCheck& k, Summary& s);
/// The `focusjet check` lines: cavitation check, whether the bubble model is needed.
std::vector<PhysicsItem> cavitation_physics(const CavitationParams& p);

// --- from a case (cavitation_params_from, then the above): the entry points of the run kinds
/// Case errors of the bubble.* keys (Tait keys only with bubble.model = gilmore, B > 0).
void validate_bubble_keys(const Case& c);
ImpactLoading impact_from(const Case& c);
CavitationCheck cavitation_check(const Case& c);
std::vector<PhysicsItem> cavitation_physics(const Case& c);
/// For the incompressible liquid run kinds (pressure impulse, jet): appends the cavitation check
/// and whether the compressible physics they leave out would matter (Ca < 1).
void append_incompressible_check(const Case& c, std::vector<PhysicsItem>& items);
/// Writes the cavitation check of ctx.cfg into the run's summary.json.
void write_check(RunContext& ctx);

}  // namespace fj::liquid::cavitation
