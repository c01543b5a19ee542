// focusjet granular gas: the pore-pressure equation of an isothermal ideal gas in a moving
// granular bed, on the r-z grid of grid.hpp (McNamara, Flekkoy & Maloy, Phys. Rev. E 61, 4054,
// 2000; Niebling, Flekkoy, Maloy & Toussaint, Phys. Rev. E 82, 011301, 2010):
//   d(eps p)/dt + div(eps p u_s) = div(p k(eps) / mu grad p),
// from the mass balances of gas (density proportional to p) and grains and Darcy's law for the
// superficial slip eps (u_g - u_s) = -(k / mu) grad p (drag.hpp gives k).
//
// Discretisation: cell-centred finite volumes; the diffusive flux through a face is
// lambda_f (p_a - p_b) with lambda_f = A_f / h_f (k / mu)_f p*_f, (k / mu)_f the harmonic mean of
// the two cells and p*_f the mean of their pressures at the last iterate; the transport with the
// grains is explicit, first-order upwind in eps p (its CFL number |u_s| dt / h is reported and
// refused above 1). Backward Euler in time, the face coefficients lagged by Picard iteration (up
// to max_picard solves per step, until the pressure changes by less than picard_tol p0): every
// solve is a symmetric positive definite system (diagonal eps V / dt plus a weighted graph
// Laplacian), factorised by CHOLMOD (its symbolic analysis done once per grid). The gas mass
// sum_c eps_c p_c V_c changes only by the fluxes through the open top (and the inflow through
// the bottom, when one is set): the fluxes are antisymmetric, so the interior sums to roundoff.
// Walls (axis, tube wall r = r_max, bottom) are impermeable; the top face is held at p_top
// (the ambient pressure unless a case changes it). Backward Euler is unconditionally stable for
// the diffusion; its error is first order in the gas step (verified in the Terzaghi test).
#pragma once

#include <memory>
#include <vector>

#include "granular/gas/grid.hpp"

namespace fj::granular::gas {

struct PorePressureParams {
  double viscosity_Pa_s = 1.81e-5;
  double top_pressure_Pa = 101325.0;  ///< p at the open top face
  /// gas blown in through the bottom face: its superficial velocity at top_pressure_Pa [m/s]
  /// (a mass flux rho_g(p_top) u; at the bottom cells' pressure p it is u p_top / p; 0: closed)
  double bottom_inflow_m_per_s = 0;
  int max_picard = 3;
  double picard_tol = 1e-9;  ///< relative to top_pressure_Pa
};

/// The pore gas of an AxiGrid: pressure, porosity, permeability and solid velocity per cell.
class PorePressure {
 public:
  PorePressure(const AxiGrid& g, PorePressureParams prm);
  ~PorePressure();
  PorePressure(const PorePressure&) = delete;
  PorePressure& operator=(const PorePressure&) = delete;

  const AxiGrid& grid() const { return g_; }
  const PorePressureParams& params() const { return prm_; }
  PorePressureParams& params() { return prm_; }
  /// Sets a uniform pressure (the initial state) [Pa].
  void fill(double p_Pa);
  /// The state of the last step: porosity eps (in (0, 1]) and permeability k [m^2] per cell, and
  /// the velocity (u_r, u_z) [m/s] the gas is carried at without a pressure gradient, per cell
  /// (the solid velocity where the grains' drag dominates; chi u_s in exchange.hpp).
  std::vector<double>& porosity() { return eps_; }
  std::vector<double>& permeability_m2() { return k_; }
  std::vector<double>& solid_velocity_r() { return ur_; }
  std::vector<double>& solid_velocity_z() { return uz_; }
  const std::vector<double>& porosity() const { return eps_; }
  const std::vector<double>& solid_velocity_r() const { return ur_; }
  const std::vector<double>& solid_velocity_z() const { return uz_; }
  const std::vector<double>& permeability_m2() const { return k_; }
  const std::vector<double>& pressure_Pa() const { return p_; }
  std::vector<double>& pressure_Pa() { return p_; }
  /// One backward-Euler step of dt_s from porosity eps_old (the last step's, which the caller
  /// keeps) to the current porosity(), with the current permeability and solid velocity.
  /// Returns the number of Picard solves taken.
  int step(double dt_s, const std::vector<double>& eps_old);
  /// Gas mass in units of pressure x volume: sum_c eps_c p_c V_c [Pa m^3].
  double gas_content_Pa_m3() const;
  /// The net flux of eps p out of the grid over the last step (top face minus bottom inflow)
  /// [Pa m^3]; gas_content before minus after equals it to roundoff.
  double last_outflow_Pa_m3() const { return outflow_; }
  /// The largest |u_s| dt / h of the last step's transport [-].
  double last_cfl() const { return cfl_; }
  /// The cell-centred pressure gradient (d p / d r, d p / d z) [Pa/m]: the mean of the two face
  /// gradients of each direction (zero at an impermeable face, (p_top - p) / (dz / 2) at the top).
  void gradient(std::vector<double>& gr, std::vector<double>& gz) const;
  /// The pressure on the bottom face of ring i [Pa]: the bottom cell's, less half a cell times the
  /// face's gradient (zero when closed, Darcy's of the inflow). With it the cell-centred gradient
  /// telescopes over each column: sum_j dz (dp/dz)_ij = p_top - (the bottom face's pressure).
  double bottom_face_pressure_Pa(int i) const;

 private:
  struct Solver;
  void add_transport(double dt_s, std::vector<double>& rhs);
  /// dp/dz on the bottom face of ring i [Pa/m] (zero when closed; Darcy's of the inflow).
  double bottom_face_gradient(int i) const;
  AxiGrid g_;
  PorePressureParams prm_;
  std::vector<double> p_, eps_, k_, ur_, uz_;
  double outflow_ = 0, cfl_ = 0;
  std::unique_ptr<Solver> solver_;
};

}  // namespace fj::granular::gas
