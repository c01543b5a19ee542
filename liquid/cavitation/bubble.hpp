// focusjet cavitation: spherical bubble dynamics driven by the local liquid pressure.
//
// Models (R the radius, V = dR/dt, p_inf(t) the liquid pressure far from the bubble):
//  * Rayleigh-Plesset (Brennen, "Cavitation and Bubble Dynamics", 1995, eq. 2.12):
//      rho (R R'' + 3/2 R'^2) = p_B - p_inf(t),
//      p_B = p_g0 (R0/R)^(3 kappa) + p_v - 2 sigma / R - 4 mu R' / R   (polytropic gas, vapour,
//      surface tension, viscosity).
//  * Keller-Miksis (Keller & Miksis 1980, J. Acoust. Soc. Am. 68, 628; the form of Prosperetti &
//    Lezzi 1986 with p_inf taken at the bubble's time):
//      (1 - R'/c) R R'' + 3/2 (1 - R'/(3c)) R'^2
//          = (1 + R'/c) (p_B - p_inf)/rho + R/(rho c) dp_B/dt,
//    which tends to Rayleigh-Plesset as c -> infinity.
//  * Gilmore (Gilmore 1952, Caltech Hydrodynamics Lab. report 26-4; the Kirkwood-Bethe hypothesis;
//    in the form of Lauterborn & Kurz 2010, Rep. Prog. Phys. 73, 106501, eqs. 12-16), for wall
//    speeds comparable to the sound speed:
//      (1 - R'/C) R R'' + 3/2 (1 - R'/(3C)) R'^2 = (1 + R'/C) H + (1 - R'/C) (R/C) dH/dt,
//    H = int_{p_inf}^{p_B} dp/rho(p) the enthalpy difference between the wall and infinity and
//    C = c(p_B) the sound speed at the wall, with the liquid following the Tait equation of state
//      p + B = (p_0 + B) (rho/rho_0)^n   (Tait 1888 in the modified form of Cole, "Underwater
//      explosions", 1948, sec. 2.4),
//    so that H = n (p_0+B)/((n-1) rho_0) [((p_B+B)/(p_0+B))^((n-1)/n) -
//    ((p_inf+B)/(p_0+B))^((n-1)/n)] and C^2 = c(p_inf)^2 + (n-1) H, c(p)^2 = n (p+B)/rho(p). As in
//    our Keller-Miksis form, the driving pressure is taken at the bubble's retarded time, which to
//    first order removes its time derivative from dH/dt: dH/dt = (dp_B/dt)/rho(p_B). At small wall
//    Mach number Gilmore agrees with Keller-Miksis to O((R'/c)^2). The Kirkwood-Bethe approximation
//    itself loses accuracy once |R'| exceeds ~c (Krimans, Ruuth & Putterman 2024, arXiv
//    2410.05244): reported, not hidden.
// Static equilibrium, Minnaert frequency (Minnaert 1933; Brennen eq. 4.10 with sigma) and the Blake
// threshold (Blake 1949; Brennen eqs. 2.14-2.15) are given in closed form for verification.
//
// Integration: GSL odeiv2 with a stiff implicit stepper (msbdf, rk4imp, bsimp; analytic Jacobian
// for Rayleigh-Plesset, finite-difference Jacobian for Keller-Miksis) or an explicit one (rkf45,
// rkck, rk8pd); absolute tolerances are scaled by R0 and R0/t_ref. Minima of R (R' from - to +)
// and the optional stop radius are located on the bracketing step, which is re-integrated in 32
// rk8pd sub-intervals and searched with a quintic Hermite interpolant (R, R', R''), so the event
// accuracy does not depend on the main stepper's step size.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fj::liquid::cavitation {

enum class BubbleModel { RayleighPlesset, KellerMiksis, Gilmore };
enum class Stepper { msbdf, rk4imp, bsimp, rkf45, rkck, rk8pd };

BubbleModel bubble_model_from(const std::string& name);  ///< "rayleigh_plesset" | "keller_miksis"
                                                         ///< | "gilmore"
const char* to_string(BubbleModel m);
Stepper stepper_from(const std::string& name);  ///< "msbdf" | "rk4imp" | ... (see enum)
const char* to_string(Stepper s);
bool is_implicit(Stepper s);

/// Properties of the liquid and the bubble contents. The gas follows p_g = p_g0 (R0/R)^(3 kappa).
struct BubbleParams {
  double R0_m = 10e-6;           ///< reference (equilibrium) radius
  double rho_kg_per_m3 = 820.0;  ///< liquid density
  double mu_Pa_s = 0.0;          ///< dynamic viscosity
  double sigma_N_per_m = 0.0;    ///< surface tension
  double p_v_Pa = 0.0;           ///< vapour pressure
  double c_m_per_s = 1500.0;     ///< sound speed at p_ref (Keller-Miksis, Gilmore)
  double p_ref_Pa = 101325.0;    ///< pressure at which rho and c hold (Gilmore's Tait p_0)
  double tait_n = 7.15;          ///< Tait exponent n (Gilmore only; 7.15 water, Cole 1948)
  double tait_B_Pa = 0.0;        ///< Tait B (Gilmore only); 0 = from c: B = rho c^2/n - p_ref
  double kappa = 1.0;            ///< polytropic exponent (1 isothermal, 1.4 adiabatic air)
  double p_g0_Pa = 101325.0;     ///< gas pressure at R = R0

  /// Gas pressure making R0 a static equilibrium in a liquid at p0: p0 - p_v + 2 sigma / R0.
  static double equilibrium_gas_pressure(double p0_Pa, double p_v_Pa, double sigma, double R0_m) {
    return p0_Pa - p_v_Pa + 2.0 * sigma / R0_m;
  }
  /// Pressure inside the bubble wall on the liquid side (p_B, without the viscous term).
  double wall_pressure_static(double R_m) const;
};

/// Tait equation of state p + B = (p0 + B) (rho/rho0)^n and the relations Gilmore's equation uses.
/// Valid for p > -B.
struct Tait {
  double rho0_kg_per_m3, p0_Pa, B_Pa, n;
  /// B from the sound speed c0 at p0: c0^2 = n (p0 + B)/rho0.
  static Tait from_sound_speed(double rho0, double c0, double p0, double n) {
    return {rho0, p0, rho0 * c0 * c0 / n - p0, n};
  }
  double density(double p_Pa) const;      ///< rho(p) [kg/m^3]
  double sound_speed(double p_Pa) const;  ///< c(p) = sqrt(dp/drho) [m/s]
  /// Enthalpy difference int_{p_from}^{p_to} dp/rho(p) [J/kg] (accurate for p_to -> p_from).
  double enthalpy(double p_from_Pa, double p_to_Pa) const;
};
/// The Tait liquid of a bubble's parameters (tait_B_Pa = 0: B from c_m_per_s at p_ref_Pa).
Tait tait_of(const BubbleParams& b);

/// Minnaert angular frequency of small oscillations about R0 in a liquid at p0 (no viscosity):
/// omega0^2 = (3 kappa p_g0 - 2 sigma / R0) / (rho R0^2) [rad/s].
double minnaert_omega(const BubbleParams& b);

/// Blake threshold for a nucleus of radius R0 in equilibrium at p0 (isothermal gas, kappa = 1):
/// critical radius R_c = R0 sqrt(3 p_g0 R0 / (2 sigma)), critical pressure p_c = p_v - 4 sigma/(3
/// R_c).
struct Blake {
  double critical_radius_m;
  double critical_pressure_Pa;
};
Blake blake_threshold(double R0_m, double p0_Pa, double p_v_Pa, double sigma_N_per_m);

/// Rayleigh collapse time of an empty cavity: R0 sqrt(rho/(6 dp)) B(5/6, 1/2) [s] (~0.91468...).
double rayleigh_collapse_time(double R0_m, double rho, double dp_Pa);
/// The constant B(5/6, 1/2)/sqrt(6) = 0.914680...
double rayleigh_constant();

/// Liquid pressure far from the bubble [Pa] as a function of time [s].
using Drive = std::function<double(double)>;

struct IntegrateOptions {
  BubbleModel model = BubbleModel::RayleighPlesset;
  Stepper stepper = Stepper::msbdf;
  double rtol = 1e-8;
  double atol = 1e-10;  ///< absolute, relative to R0 (and R0/t_ref for the velocity)
  double t_end_s = 1e-3;
  double h0_s = 0.0;  ///< first step (0 = t_ref * 1e-6)
  std::int64_t max_steps = 2000000;
  double stop_radius_m = 0;  ///< stop when R falls to this (0 = never)
  bool stop_at_first_minimum = false;
  bool record = false;            ///< keep (t, R, V) of every accepted step
  std::size_t max_minima = 1000;  ///< minima kept
};

struct BubbleResult {
  bool completed = false;  ///< reached t_end (or the requested stop) without a failure
  std::string message;     ///< why it stopped when not completed (or which stop triggered)
  double t_final_s = 0, R_final_m = 0, V_final_m_per_s = 0;
  double R_max_m = 0, R_min_m = 0, t_R_min_s = 0;
  double max_wall_speed_m_per_s = 0;           ///< max |R'|
  std::vector<double> minima_t_s, minima_R_m;  ///< every local minimum of R (R' from - to +)
  std::int64_t steps = 0, failed_steps = 0, rhs_evaluations = 0;
  double wall_time_s = 0;
  std::vector<double> t_s, R_m, V_m_per_s;  ///< when record = true
};

/// Integrates one bubble from R(0) = R_init, R'(0) = V_init under p_inf(t).
BubbleResult integrate_bubble(const BubbleParams& b, const Drive& p_inf, double R_init_m,
                              double V_init_m_per_s, const IntegrateOptions& opt);

/// Right-hand side R'' of the chosen model at radius R, wall speed V and liquid pressure p_inf.
double bubble_acceleration(BubbleModel m, const BubbleParams& b, double R, double V, double p_inf);

}  // namespace fj::liquid::cavitation
