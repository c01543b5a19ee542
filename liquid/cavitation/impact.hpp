// focusjet cavitation: the impact loading, i.e. the tube's deceleration history a(t) at the stop.
//
// The tube hits the floor at sqrt(2 g H) and leaves it at V' (rebound), so its velocity changes by
// U0 = sqrt(2 g H) + V' (Kobayashi, Pradipto & Tagawa, Eq. 1) over the impact duration tau.
// Three choices:
//  * a pulse of given duration and shape (half-sine, triangle, rectangle), scaled so that the
//    integral of a(t) is U0;
//  * a tabulated (measured) profile t_s, a_m_per_s2 read from a CSV file;
//  * Hertz contact of the rounded (hemispherical) glass bottom with the steel floor, the tube plus
//    its contents as the mass: m x'' = -(4/3) E* sqrt(R) x^(3/2) (Hertz 1882; Johnson, "Contact
//    Mechanics", 1985, section 11.1), whose elastic duration is
//    tau = 2 (2/5) B(2/5, 1/2) x_max / v = 2.9432 x_max / v, x_max = (15 m v^2 / (16 E* sqrt
//    R))^(2/5). The rebound is V' = e v with a restitution coefficient e (Hertz itself is elastic:
//    the force history is scaled by (1 + e)/2 so that it delivers U0 = (1 + e) v; an
//    approximation).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fj::liquid::cavitation {

enum class PulseShape { HalfSine, Triangle, Rectangle };
PulseShape pulse_shape_from(const std::string& name);  ///< "half_sine" | "triangle" | "rectangle"

/// Tabulated upward acceleration of the tube a(t) >= 0 on [0, duration], zero outside.
struct ImpactLoading {
  std::vector<double> t_s, a_m_per_s2;
  std::vector<double> dv_m_per_s;  ///< cumulative velocity change (trapezoid) at t_s
  double duration_s = 0;
  double impact_speed_m_per_s = 0;  ///< sqrt(2 g H)
  double rebound_m_per_s = 0;       ///< V'
  std::string source;               ///< what produced it (for logs and docs)

  double U0_m_per_s() const { return dv_m_per_s.empty() ? 0.0 : dv_m_per_s.back(); }
  /// U0 / tau, the acceleration scale used in the cavitation number.
  double mean_acceleration_m_per_s2() const { return U0_m_per_s() / duration_s; }
  double peak_acceleration_m_per_s2() const;
  double acceleration(double t_s) const;     ///< linear interpolation, 0 outside
  double velocity_change(double t_s) const;  ///< integral of a from 0 to t
};

/// Builds the cumulative velocity change and duration of a table (t strictly increasing from 0).
ImpactLoading make_loading(std::vector<double> t_s, std::vector<double> a, std::string source);

/// A pulse of the given shape and duration whose integral is U0 = impact speed + rebound.
ImpactLoading pulse_loading(PulseShape shape, double duration_s, double impact_speed_m_per_s,
                            double rebound_m_per_s, int samples = 2001);

/// Reads "t_s, a_m_per_s2" rows (comma or blanks; '#' comments; a non-numeric first line is a
/// header). Throws std::runtime_error naming the file and line on bad input.
ImpactLoading table_loading(const std::filesystem::path& file);

struct HertzParams {
  double mass_kg = 0.02;            ///< tube plus contents
  double radius_m = 8.1e-3;         ///< radius of curvature of the rounded bottom (outer radius)
  double E1_Pa = 63e9, nu1 = 0.2;   ///< glass
  double E2_Pa = 200e9, nu2 = 0.3;  ///< steel
  double impact_speed_m_per_s = 1.0;
  double restitution = 0.0;  ///< V' = e v
};

/// E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2).
double hertz_effective_modulus(double E1, double nu1, double E2, double nu2);
/// Maximum approach x_max = (15 m v^2 / (16 E* sqrt(R)))^(2/5) [m].
double hertz_max_overlap(const HertzParams& p);
/// Elastic contact duration 2 (2/5) B(2/5, 1/2) x_max / v [s] (closed form).
double hertz_duration(const HertzParams& p);
/// The force history integrated numerically (RK4, 20000 steps), scaled by (1 + e)/2.
ImpactLoading hertz_loading(const HertzParams& p);

}  // namespace fj::liquid::cavitation
