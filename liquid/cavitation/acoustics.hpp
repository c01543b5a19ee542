// focusjet cavitation: 1-D acoustics of the liquid column in the falling tube (method of
// characteristics), after Kiyama, Tagawa, Ando & Kameda 2016 (J. Fluid Mech. 787, 224-236) and the
// water-hammer literature (Wylie & Streeter, "Fluid Transients"; Bergant, Simpson & Tijsseling
// 2006, J. Fluids Struct. 22, 135: column separation).
//
// Linear acoustics p_t + rho c^2 u_z = 0, rho u_t + p_z = 0 on 0 <= z <= L (z up from the bottom),
// in perturbation variables (p' = p - p_ref, u' = liquid velocity minus the pre-impact velocity).
// Characteristics C+: p' + Z u' constant along dz/dt = +c, C-: p' - Z u' along dz/dt = -c, Z = rho
// c; on a uniform grid with dt = dz/c they are followed exactly (no numerical dispersion).
//  * Bottom, attached: the liquid moves with the wall, u'(0) = dv(t) - p'(0)/Z_b, dv(t) the tube's
//    velocity change and Z_b the impedance of the glass bottom and floor (infinite = rigid);
//    a velocity step U0 gives p' = Z U0 / (1 + Z/Z_b), i.e. the water hammer rho c U0 when rigid
//    (Joukowsky).
//  * Free surface: p' = 0 (pressure release, reflection coefficient -1), so the tension returns to
//    the bottom after 2 L / c and the rigid, cavitation-free column rings with period 4 L / c.
//  * Column separation: when the bottom pressure would fall below p_cav (the vapour pressure or the
//    nuclei's Blake threshold) the bottom becomes a cavity at p = p_cav whose thickness grows with
//    the relative velocity of liquid and wall; when it closes the column rejoins the wall and the
//    impact makes the second pressure pulse (Kiyama et al. 2016, section 4).
//  * Sound speed with the tube wall's compliance (Korteweg 1878; Wylie & Streeter eq. 1.16, thin
//    wall, no axial constraint): c_eff = c / sqrt(1 + K D / (E e)), K = rho c^2.
#pragma once

#include <functional>
#include <limits>
#include <vector>

namespace fj::liquid::cavitation {

/// Korteweg sound speed of a liquid (bulk speed c, density rho) in an elastic tube of inner
/// diameter D, wall thickness e, Young's modulus E [m/s].
double korteweg_speed(double c_m_per_s, double rho, double D_m, double e_m, double E_Pa);
/// Piecewise-linear interpolation of y(x) at t (x increasing), constant beyond the ends.
double interp_linear(const std::vector<double>& x, const std::vector<double>& y, double t);

struct ColumnParams {
  double length_m = 0.06;
  double rho_kg_per_m3 = 820.0;
  double c_m_per_s = 900.0;  ///< effective (Korteweg) speed
  double p_ref_Pa = 101325.0;
  /// Threshold of column separation (absolute); -infinity turns separation off.
  double p_cav_Pa = -std::numeric_limits<double>::infinity();
  /// Impedance of the glass bottom + floor [Pa s/m]; infinity = rigid.
  double bottom_impedance = std::numeric_limits<double>::infinity();
  int cells = 200;
  double t_end_s = 1e-3;
  int max_snapshots = 200;
};

struct ColumnResult {
  double dt_s = 0, dz_m = 0;
  std::vector<double> t_s;                 ///< every step
  std::vector<double> p_bottom_Pa;         ///< absolute pressure at the bottom
  std::vector<double> cavity_thickness_m;  ///< column-separation gap at the bottom
  std::vector<double> u_surface_m_per_s;   ///< velocity change of the free surface (z = L)
  std::vector<double> snapshot_t_s, z_m;
  std::vector<double> p_field_Pa;  ///< snapshots x nodes, absolute
  double peak_pressure_Pa = 0;     ///< max over space and time (absolute)
  double min_pressure_Pa = 0;      ///< min over space and time (absolute)
  bool separated = false;
  int separations = 0;
  double first_separation_s = -1, first_rejoin_s = -1;
  double max_cavity_thickness_m = 0;
  double second_pulse_peak_Pa = 0;  ///< max bottom pressure after the first rejoining (absolute)

  /// Pressure impulse at the bottom, integral of p' = p - p_ref from 0 to t [Pa s].
  double impulse_Pa_s(double t, double p_ref_Pa) const;
  double p_bottom_at(double t) const;  ///< linear interpolation (p at the ends outside)
  double cavity_thickness_at(double t) const;
};

/// Runs the column from rest in the tube frame; `dv(t)` is the tube's velocity change since contact
/// (0 at t = 0, U0 after the impact).
ColumnResult simulate_column(const ColumnParams& p, const std::function<double(double)>& dv);

}  // namespace fj::liquid::cavitation
