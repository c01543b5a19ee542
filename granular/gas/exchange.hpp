// focusjet granular gas: the exchange between grains and gas cells through the kernel of
// grid.hpp -- the porosity and solid velocity deposited from the grains, the permeability of each
// cell from the drag law (drag.hpp), and the gas force on each grain with the reaction each cell
// receives (the same weights both ways, so the two sum to zero to roundoff).
//
// The force on grain p (Zhou, Kuang, Chu & Yu, J. Fluid Mech. 661, 482, 2010, set I):
//   f_p = -V_p grad p + c_d w,  w = q / eps = -(k / (mu eps)) grad p  (the Darcy slip),
// with c_d = beta V_p / (1 - eps) the grain's drag coefficient (drag.hpp), evaluated per cell and
// interpolated: f_p = -V_p sum_c W_c(x_p) a_c grad p_c with a_c = 1 + c_d,c k_c / (mu eps_c V_p,c)
// (= 1 / (1 - eps_c) where k_c = eps_c^2 mu / beta_c; smaller in the cells whose porosity is above
// the permeability cap, where k_c is the cap's). Cell c receives -sum_p W_c(x_p) f_p.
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
  double min_porosity = 0.2;   ///< porosity floor of a cell (a cell below it is counted)
  double porosity_cap = 0.99;  ///< the drag law's porosity is at most this (dilute cells)
};

/// The cells' porosity and solid velocity deposited from the grains; returns the number of cells
/// whose porosity fell below the floor (raised to it).
int deposit_grains(const CicKernel& k, const GrainView& g, const ExchangeParams& prm,
                   std::vector<double>& eps, std::vector<double>& ur, std::vector<double>& uz);

/// The cells' permeability [m^2] from their porosity (capped) and slip speed [m/s], with the
/// coefficient a_c of the force per grain volume (see the file comment).
void cell_permeability(const ExchangeParams& prm, const std::vector<double>& eps,
                       const std::vector<double>& slip_m_per_s, const std::vector<double>& p_Pa,
                       std::vector<double>& k_m2, std::vector<double>& force_factor);

/// The slip speed |q| / eps of each cell from the gas pressure gradient [m/s].
void cell_slip(const PorePressure& gas, std::vector<double>& slip_m_per_s);

/// The gas force on each grain (3 per grain [N]) and the reaction of each cell (radial, axial
/// [N]): cell_fr / cell_fz sum, cell by cell and in total, to minus the grains' forces.
void grain_gas_forces(const CicKernel& k, const GrainView& g, const PorePressure& gas,
                      const std::vector<double>& force_factor, std::vector<double>& f_N,
                      std::vector<double>& cell_fr_N, std::vector<double>& cell_fz_N);

}  // namespace fj::granular::gas
