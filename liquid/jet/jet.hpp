// focusjet: the focused liquid jet in the stopped tube, time-dependent free-surface potential
// flow by the axisymmetric boundary-integral method (bem.hpp), in the tube frame after the stop.
//
// At t = 0+ the pressure impulse (Cooker & Peregrine 1995; Antkowiak et al. 2007, JFM 577) gives,
// in the tube frame, phi = -U0 z on the free surface with no flux on bottom and wall (the
// impulse potential is zero on the free surface and the pre-impact velocity is -U0 e_z). After it
// the markers move with the fluid (Lagrangian), phi follows the unsteady Bernoulli equation
// D phi / Dt = |u|^2 / 2 - sigma div(n) / rho - g z (gravity acts in the tube frame once the tube
// rests on the floor), RK4 in time; Peters et al. (2013, JFM 719), Gordillo, Onuki & Tagawa
// (2020, JFM 894). Observables as the paper defines them (Kobayashi, Pradipto & Tagawa, Eq. 2):
// z_tip(t) on the axis relative to the initial interface, V_jet = L_jet / dt at dt = 10 ms.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "liquid/jet/surface.hpp"

namespace fj::liquid::jet {

struct JetParams {
  double R_m = 7.1e-3;             ///< tube radius
  double fill_height_m = 40e-3;    ///< L_G: contact line height
  double U0_m_per_s = 0.767;       ///< velocity change of the tube at the stop
  double gravity_m_per_s2 = 9.81;  ///< gravity in the tube frame after the stop
  double sigma_N_per_m = 20.1e-3;
  double rho_kg_per_m3 = 820;
  /// Viscous normal stress 2 mu du_n/dn of the irrotational flow in the dynamic boundary
  /// condition (viscous potential flow: Lundgren & Mansour 1988, JFM 194; Joseph & Liao 1994,
  /// JFM 265; Joseph, Funada & Wang 2007). It damps a capillary wave of wavenumber k at the rate
  /// nu k^2 (Lamb's exact small-viscosity rate is 2 nu k^2), so marker-scale waves (k ~ 1e5 1/m)
  /// decay in ~0.01 ms while the jet scale (k ~ 1/R) is untouched over 10 ms. 0 = inviscid [m^2/s].
  double kinematic_viscosity_m2_per_s = 0;
  double theta_rad = 0;  ///< contact angle (spherical cap / Young-Laplace meniscus)
  std::string meniscus = "spherical_cap";  ///< spherical_cap | flat | young_laplace
  double meniscus_gravity_m_per_s2 = 0;    ///< effective gravity of a young_laplace meniscus
  /// pinned | free_slip | cox_voinov. cox_voinov: the line moves along the wall at the
  /// Cox-Voinov speed of the contact-line element's angle (cox_voinov_speed_m_per_s) plus the
  /// liquid's wall velocity where that is downward (receding, the perfectly wetting liquid leaves
  /// its film on the wall, cut by the wall merge as for free_slip).
  std::string contact_line = "free_slip";
  /// Dynamic viscosity mu of the liquid for the Cox-Voinov contact line [Pa s].
  double dynamic_viscosity_Pa_s = 0;
  /// Microscopic (slip) length lambda of the Cox-Voinov law [m].
  double slip_length_m = 1e-9;
  int surface_elements = 60;     ///< initial elements on the meniscus
  double points_per_radian = 8;  ///< redistribution: spacing <= 1/(ppr |kappa|)
  double h_min_over_R = 0.004;   ///< smallest marker spacing / R
  double wall_h_over_R = 0.25;   ///< largest wall element / R
  /// Largest wall element / R deeper than wall_far_depth_over_R R below the contact line
  /// (wall_nodes_z; <= wall_h_over_R: uniform cap, the former discretisation).
  double wall_far_h_over_R = 0;
  double wall_far_depth_over_R = 2;
  double cfl = 0.25;              ///< dt <= cfl h_min / |u|_max
  double capillary_factor = 0.5;  ///< dt <= f sqrt(rho h_min^3 / (pi sigma))
  double t_end_s = 10e-3;         ///< measurement time dt of Eq. 2
  double pinch_over_R = 0.01;     ///< neck radius / R that counts as pinch-off
  int max_markers = 1500;
  long max_steps = 200000;
  bool image_bottom = true;
  /// Markers move with the fluid velocity (true) or with its normal component only (false, ALE:
  /// the tangential placement is left to the redistribution; D phi/Dt uses the marker velocity).
  bool lagrangian = false;
  /// Verification: adds eta = a J0(k r) (k R = first root of J1) to the initial meniscus and
  /// starts from rest instead of the impulse when U0_m_per_s = 0 [m].
  double initial_mode_amplitude_m = 0;
  /// Time-dependent forcing. If `tube_acceleration` is set the run starts at
  /// contact (t = 0) from the liquid at rest in the tube frame (phi = 0) instead of the impulsive
  /// phi = -U0 z: the tube's upward acceleration a(t) [m/s^2] (its integral is U0) enters the
  /// tube-frame Bernoulli equation as the effective gravity a(t) + g. `bottom_velocity` w_b(t)
  /// [m/s] is a uniform upward velocity of the liquid at the bottom relative to the tube (the
  /// cavity at the bottom growing, w_b > 0, or collapsing): phi = w_b z + phi', phi' with no flux
  /// on bottom and wall (exact for a uniform piston; the bottom stays at z = 0, i.e. the cavity's
  /// thickness is neglected against L_G). The time step is kept <= forcing_dt_max_s while
  /// t < forcing_end_s.
  std::function<double(double)> tube_acceleration;
  std::function<double(double)> bottom_velocity;
  double forcing_end_s = 0;
  double forcing_dt_max_s = 1e300;
  double piston_end_s = 0;  ///< dt <= piston_dt_max_s while t < piston_end_s
  double piston_dt_max_s = 1e300;
  /// Keeps the contact-line corner angle in the liquid <= 90 deg (see jet.cpp, limit_corner).
  bool limit_corner_angle = true;
  /// Experimental, default off (docs/jet.md): u_r = 0 at the contact-line marker (the wall is
  /// impermeable) instead of the one-sided corner estimate, in its velocity and Bernoulli update.
  bool wall_tangential_contact_line = false;
  /// With wall_tangential_contact_line: u_z at the contact-line marker from the wall side, the
  /// one-sided difference of the solved wall potential along the wall at the contact line
  /// (wall_derivative_at_contact_line, bem.hpp), instead of the surface-side flux of the corner
  /// node (jet.contact_line_velocity = "wall_side").
  bool wall_side_contact_line_velocity = false;
  /// Experimental (0 = off): the wetting film next to the wall thinner than this fraction of R is
  /// taken as stuck to the wall and cut off, the contact line moving to the film's foot
  /// (docs/cavitation.md, "Runs that stop early"). A viscous film of thickness below sqrt(nu t)
  /// moves with the wall, not with the inviscid flow.
  double wall_film_cutoff_over_R = 0.0;
};

struct JetSample {
  double t_s, z_tip_m, u_tip_m_per_s;  ///< z_tip relative to the initial apex
};

struct JetResult {
  double apex_velocity_tube_over_U0 = 0;  ///< u_z(apex, 0+) / U0 in the tube frame
  double apex_jump_over_U0 = 0;           ///< f = du_z(apex) / U0 (pre-impact frame)
  double z_apex0_m = 0, z_cl_m = 0;       ///< initial apex and contact line heights
  double t_end_s = 0;
  double L_jet_m = 0;  ///< z_tip(t_end) - z_apex0
  double tip_velocity_max_m_per_s = 0;
  bool reached = false;
  std::string stop_reason;
  long steps = 0;
  std::size_t markers_final = 0;
  double z_cl_final_m = 0;
  long contact_line_moves = 0;     ///< times the interface met the wall below the CL
  long contact_angle_limited = 0;  ///< steps where the corner-angle limiter raised the CL
  long step_retries = 0;           ///< steps repeated with dt / 2 (a marker left the tube)
  std::vector<JetSample> history;
};

/// Speed of an advancing contact line by the Cox-Voinov law (Voinov 1976, Fluid Dyn. 11; Cox
/// 1986, JFM 168), theta^3 - theta_e^3 = 9 Ca ln(L / lambda), Ca = mu U / sigma, solved for U:
/// U = sigma (theta^3 - theta_e^3) / (9 mu ln(L / lambda)) [m/s], 0 for theta <= theta_e. theta
/// is the apparent angle in the liquid at the distance L from the line; with the angle of the
/// contact-line element of length h, L = h / 2 (the mesh-dependent form of Afkhami, Zaleski &
/// Bussmann 2009, J. Comput. Phys. 228). Angles in radians.
double cox_voinov_speed_m_per_s(double theta_rad, double theta_e_rad, double sigma_N_per_m,
                                double mu_Pa_s, double L_m, double lambda_m);

/// Snapshot callback: time, markers, potential, velocity (ur, uz), curvature.
using Snapshot = std::function<void(double t, const Curve& c, const std::vector<double>& phi,
                                    const std::vector<double>& ur, const std::vector<double>& uz,
                                    const std::vector<double>& kappa)>;

Curve initial_meniscus(const JetParams& p, int n);

/// The tube-frame apex velocity u_z / U0 at t = 0+ for a meniscus (pressure-impulse problem).
double apex_velocity_tube_over_U0(const JetParams& p, const Curve& c);

/// The velocity field inside the liquid on a regular cell-centred (r, z) grid in the meridian
/// plane, tube frame (= lab frame once the tube rests on the floor): u = grad(phi) by central
/// differences (step delta_over_R R) of the Green's representation formula of the boundary
/// solution. r_i = (i + 1/2) R / nr_cells, z_j = (j + 1/2) R / nr_cells up to the highest surface
/// marker; index j * nr + i. `inside` = 1 where the point and its four stencil points lie in the
/// liquid (else phi = u = 0 there: gas, or within delta of the free surface).
struct VelocityGrid {
  int nr = 0, nz = 0;
  std::vector<double> r_m, z_m;  ///< cell centres
  std::vector<double> phi;       ///< [m^2/s], tube frame
  std::vector<double> ur, uz;    ///< [m/s], tube frame
  std::vector<std::int8_t> inside;
};
VelocityGrid velocity_grid(const JetParams& p, const Curve& c, const std::vector<double>& phi,
                           int nr_cells, double delta_over_R = 1e-3,
                           double bottom_velocity_m_per_s = 0);

/// Runs to p.t_end_s or stops with a reason. `snapshot_dt_s` > 0 calls `snap` at that interval;
/// `progress(t)` is called every step.
JetResult run_jet(const JetParams& p, double snapshot_dt_s = 0, const Snapshot& snap = {},
                  const std::function<void(long, double)>& progress = {});

}  // namespace fj::liquid::jet
