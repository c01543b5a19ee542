// focusjet granular gas: the gas-grain momentum exchange and the permeability it implies.
//
// Drag law: Gidaspow (Multiphase Flow and Fluidization, Academic Press, 1994, ch. 5) -- Ergun
// (Chem. Eng. Prog. 48, 89, 1952) in the dense bed, Wen & Yu (Chem. Eng. Prog. Symp. Ser. 62, 100,
// 1966) in the dilute suspension -- joined by the smooth switch of Lu Huilin & Gidaspow (Ind. Eng.
// Chem. Res. 42, 2390, 2003) instead of Gidaspow's jump at porosity 0.8:
//   beta_Ergun  = 150 (1 - eps)^2 mu / (eps d^2) + 1.75 (1 - eps) rho_g |w| / d,
//   beta_WenYu  = 3/4 C_D eps (1 - eps) rho_g |w| eps^-2.65 / d,
//   C_D = 24 / Re (1 + 0.15 Re^0.687) for Re = eps rho_g d |w| / mu < 1000, else 0.44,
//   phi = 1/2 + arctan(262.5 (eps - 0.8)) / pi,  beta = (1 - phi) beta_Ergun + phi beta_WenYu,
// with w = u_g - u_s the interstitial slip. Why this one: the pore-pressure diffusion of a packed
// bed (the drainage of the tube) is set by the packed bed's permeability, and Ergun's is the
// Carman-Kozeny one that fits packed beds (Di Felice's voidage function, fitted to expanded beds,
// gives about three times Ergun's permeability at eps = 0.45); Wen & Yu tend to the single-sphere
// drag (Schiller & Naumann) as eps -> 1, so a grain thrown out of the bed into the dilute jet
// feels the drag of an isolated sphere.
//
// Consistency with the pressure force (Zhou, Kuang, Chu & Yu, J. Fluid Mech. 661, 482, 2010, "set
// I", their model A): beta is the exchange coefficient of the two-fluid form in which the gas
// momentum carries -eps grad p and the grains -(1 - eps) grad p, i.e. a grain of volume V_p feels
//   f = -V_p grad p + f_d,   f_d = beta V_p / (1 - eps) w.
// Gidaspow's beta is defined in that form (its dilute limit is the isolated sphere's drag: f_d ->
// 1/8 C_D pi d^2 rho_g |w| w). Without gas inertia (Darcy: the gas relaxes in ~ rho_g d^2 / mu,
// microseconds) the gas momentum is 0 = -eps grad p - beta w, so the superficial slip is
//   q = eps w = -(k / mu) grad p,  k = eps^2 mu / beta,
// the permeability of the pressure equation (Ergun's k = eps^3 d^2 / (150 (1 - eps)^2) in the
// creeping packed bed), and the force on a grain is f = -V_p grad p / (1 - eps): the drag part is
// eps / (1 - eps) of it and is not added again elsewhere. Nothing is counted twice.
#pragma once

namespace fj::granular::gas {

struct GasProps {
  double viscosity_Pa_s = 1.81e-5;        ///< mu
  double ambient_pressure_Pa = 101325.0;  ///< p0
  double density_kg_per_m3 = 1.204;       ///< rho_g at p0 (isothermal: rho_g = rho0 p / p0)
};

/// The exchange coefficient beta [kg/(m^3 s)] at porosity eps in (0, 1), grain diameter d_m, gas
/// density rho_g and slip speed |w| [m/s] (the Gidaspow / Huilin-Gidaspow law above).
double exchange_coefficient(double eps, double d_m, double rho_g, double mu, double slip_m_per_s);
/// The drag on one grain per unit slip, beta V_p / (1 - eps) [kg/s] (finite as eps -> 1: the
/// isolated sphere's 3 pi mu d (1 + 0.15 Re^0.687) there).
double grain_drag_coefficient(double eps, double d_m, double rho_g, double mu, double slip_m_per_s);
/// The permeability k = eps^2 mu / beta [m^2] at slip speed |w|.
double permeability_m2(double eps, double d_m, double rho_g, double mu, double slip_m_per_s);
/// Ergun's creeping-flow (Carman-Kozeny) permeability eps^3 d^2 / (150 (1 - eps)^2) [m^2].
double ergun_permeability_m2(double eps, double d_m);

}  // namespace fj::granular::gas
