// focusjet cavitation: the impact of the tube itself, i.e. the contact force of the floor acting
// through the rounded glass bottom on the tube wall, two-way coupled to the 1-D liquid column.
//
// The floor pushes on the hemispherical bottom through two springs in series:
//  * the Hertz contact of the bottom's outer surface (radius R_c) on the floor,
//    F = K_H x_H^(3/2), K_H = (4/3) E* sqrt(R_c) (Hertz 1882; Johnson, "Contact Mechanics", 1985,
//    sec. 4.2 and 11.1);
//  * the bottom shell's point-load stiffness, F = k_s x_s, k_s = 4 E h^2 / (R_m sqrt(3 (1 -
//    nu^2))) for a concentrated load at the apex of a spherical shell of mid-surface radius R_m and
//    thickness h (Reissner 1946, J. Math. Phys. 25, 80 and 279: shallow spherical shells;
//    as used by Vella, Ajdari, Vaziri & Boudaoud 2012, Phys. Rev. Lett. 109, 144302).
// The approach x = x_H + x_s grows at the tube's speed. The force drives the tube wall (mass m_t,
// the empty tube), and the tube bottom drives the liquid column: the column of liquid/cavitation
// /acoustics.hpp (method of characteristics, Korteweg speed, free surface p' = 0) with the bottom
// moving with the tube, u'(0) = dv(t), and pushing back on it with p'(0) A, so that
// m_t ddv/dt = F - p'(0) A; column separation at p_cav (the gap grows with the relative velocity
// and the tube then feels p_cav). The contents are not a rigid mass on the bottom: at St = L/(c
// tau) ~ 1 the column's response is wave-like and is resolved.
#pragma once

#include "liquid/cavitation/impact.hpp"

namespace fj::liquid::cavitation {

/// Reissner's point-load stiffness of a spherical shell, 4 E h^2 / (R_m sqrt(3 (1 - nu^2))) [N/m].
double reissner_point_stiffness(double E_Pa, double nu, double thickness_m, double mid_radius_m);

/// Force F >= 0 of a Hertz contact K_H x_H^(3/2) in series with a linear spring k_s at the total
/// approach x [m] (x = (F/K_H)^(2/3) + F/k_s; 0 for x <= 0); k_s = infinity is Hertz alone.
double series_contact_force(double x_m, double K_H, double k_s);

struct TubeImpactParams {
  double tube_mass_kg = 14e-3;        ///< the empty tube
  double impact_speed_m_per_s = 1.0;  ///< sqrt(2 g H)
  double hertz_K = 1e10;              ///< K_H = (4/3) E* sqrt(R_c) [N/m^(3/2)]
  double shell_stiffness_N_per_m = 3e7;
  double fill_height_m = 0.06;  ///< 0 = empty tube (no column)
  double rho_kg_per_m3 = 820, c_m_per_s = 900, area_m2 = 1.58e-4;
  double p_ref_Pa = 101325, p_cav_Pa = 100;
  int cells = 200;
};

struct TubeImpactResult {
  ImpactLoading loading;  ///< the tube's acceleration during the contact (unscaled)
  double contact_duration_s = 0;
  double rebound_m_per_s = 0;  ///< the tube's upward speed when the contact ends
  double peak_force_N = 0;
  double max_shell_deflection_m = 0, max_hertz_approach_m = 0;
  bool column_separated = false;
  double floor_impulse_N_s = 0;            ///< int F dt
  double bottom_pressure_impulse_N_s = 0;  ///< int A p'(0) dt (the liquid's push on the tube)
  double liquid_momentum_N_s = 0;          ///< rho A int u' dz at the end of the contact
};

/// Integrates contact, tube and column from first contact to the end of the contact (x back to 0)
/// with one step dt = dz/c (the column refined to >= 4000 steps per contact-duration bound); the
/// loading is the tube's acceleration over the contact (it may be negative where the liquid pushes
/// harder than the floor). Throws std::runtime_error if the contact does not end within 100 times
/// that bound.
TubeImpactResult tube_impact(const TubeImpactParams& p);

}  // namespace fj::liquid::cavitation
