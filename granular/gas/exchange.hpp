// focusjet granular gas: the exchange between grains and gas cells through the kernel of
// grid.hpp -- the porosity and solid velocity deposited from the grains, the coefficients of
// each cell from the drag law (drag.hpp), and the gas force on each grain with the reaction each
// cell receives (the same weights both ways, so the two sum to zero to roundoff).
//
// The gas momentum without inertia, per unit volume of a cell (Zhou, Kuang, Chu & Yu, J. Fluid
// Mech. 661, 482, 2010, set I):
//   0 = -eps grad p + beta (u_s - u_g) - beta_f u_g,
// the drag on the grains (beta, drag.hpp) and the gas's own viscous resistance over a cell,
// beta_f = mu / k_f with k_f = h^2 / 12 (plane Poiseuille flow across the cell's smaller width h:
// the Brinkman scale, where Darcy's law of the grains stops holding). So
//   eps u_g = chi eps u_s - (k / mu) grad p,  chi = beta / (beta + beta_f),
//   k = eps^2 mu / (beta + beta_f),
// which is Ergun's permeability in the packed bed (beta >> beta_f: k -> eps^2 mu / beta, chi -> 1,
// the gas carried with the grains) and a gas at rest in the tube where the grains are sparse
// (beta << beta_f: a grain flying through the still gas of the jet feels the isolated sphere's
// drag). pore_pressure.hpp is the gas mass balance with that flux: its transport velocity is
// chi u_s and its permeability k.
//
// The force on grain p of velocity v_p (set I: the pressure force and the drag; nothing counted
// twice -- see drag.hpp):
//   f_p = V_p [-sum_c W_c(x_p) grad p_c + C_p (u_g,p - v_p)],  u_g,p = sum_c W_c(x_p) u_g,c,
// with C_p = beta / (1 - eps) of the drag law at the grain's interpolated porosity and gas
// density and its own slip |u_g,p - v_p| (finite as eps -> 1: drag.hpp); cell c receives
// -V_p W_c(x_p) [-grad p_c + C_p (u_g,p - v_p)] from each grain. In a packed cell at rest
// this is -V_p grad p / (1 - eps) (to O(beta_f / beta)). The azimuthal component of v_p is dragged
// toward the gas's zero swirl; its reaction, the gas's swirl, is not modelled (axisymmetry).
#pragma once

#include <cstddef>
#include <vector>

#include "granular/gas/drag.hpp"
#include "granular/gas/grid.hpp"
#include "granular/gas/pore_pressure.hpp"

namespace fj::granular::gas {

/// The grains as the gas sees them: centres (x, y, z) [m], velocities [m/s], radii [m]; the tube
/// axis is the line x = axis_x_m, y = axis_y_m. Grains flagged skip[i] != 0 are left out.
struct GrainView {
  const double* x = nullptr;  ///< 3 per grain
  const double* v = nullptr;  ///< 3 per grain
  const double* r = nullptr;  ///< 1 per grain
  const unsigned char* skip = nullptr;
  std::size_t n = 0;
  double axis_x_m = 0, axis_y_m = 0;
};

struct ExchangeParams {
  double grain_diameter_m = 45e-6;  ///< the drag law's diameter
  GasProps gas;
  double min_porosity = 0.2;  ///< porosity floor of a cell (a cell below it is counted)
};

/// The coefficients of each cell (see the file comment).
struct CellCoefficients {
  std::vector<double> beta;        ///< beta [kg/(m^3 s)]
  std::vector<double> chi;         ///< beta / (beta + beta_f) [-]
  std::vector<double> drag;        ///< C = beta / (1 - eps) [kg/(m^3 s)]
  std::vector<double> ug_r, ug_z;  ///< gas velocity [m/s] (from the last pressure)
};

/// The cells' porosity and solid velocity deposited from the grains; returns the number of cells
/// whose porosity fell below the floor (raised to it).
int deposit_grains(const CicKernel& k, const GrainView& g, const ExchangeParams& prm,
                   std::vector<double>& eps, std::vector<double>& ur, std::vector<double>& uz);

/// The free gas's viscous resistance beta_f = 12 mu / h^2 of a cell of the grid [kg/(m^3 s)].
double free_gas_resistance(const AxiGrid& g, double mu);

/// Each cell's beta (at its porosity, pressure and slip |u_g - u_s| [m/s]), chi, C and the
/// permeability k [m^2] of the pressure equation.
void cell_coefficients(const ExchangeParams& prm, const AxiGrid& g, const std::vector<double>& eps,
                       const std::vector<double>& slip_m_per_s, const std::vector<double>& p_Pa,
                       CellCoefficients& cc, std::vector<double>& k_m2);

/// The gas velocity of each cell from the pressure gradient, u_g = chi u_s - k / (mu eps) grad p
/// (into cc.ug_r, cc.ug_z), and the slip speed |u_g - u_s| of each cell [m/s].
void cell_gas_velocity(const PorePressure& gas, const std::vector<double>& us_r,
                       const std::vector<double>& us_z, CellCoefficients& cc,
                       std::vector<double>& slip_m_per_s);

/// The gas force on each grain (3 per grain [N]) and the reaction of each cell (radial, axial
/// [N]): the radial and axial components sum, in total, to minus those of the grains' forces.
void grain_gas_forces(const CicKernel& k, const GrainView& g, const PorePressure& gas,
                      const CellCoefficients& cc, const ExchangeParams& prm,
                      std::vector<double>& f_N, std::vector<double>& cell_fr_N,
                      std::vector<double>& cell_fz_N);

}  // namespace fj::granular::gas
