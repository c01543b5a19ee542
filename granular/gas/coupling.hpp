// focusjet granular gas: the pore gas coupled to a DEM system (granular.gas = "darcy").
//
// Every coupling interval (n DEM steps, granular.gas_coupling_steps) the grains are deposited on
// the r-z grid (porosity and solid velocity, exchange.hpp), the permeability of each cell follows
// from the drag law at the last slip (drag.hpp), and the pore pressure takes one backward-Euler
// step of n dt (pore_pressure.hpp); the gas force on each grain (set I: -V_p grad p plus the drag,
// exchange.hpp) is then held over the next interval and added to the grains' velocities after
// every DEM step as the impulse f dt (re-interpolated at the grains' positions when the engine
// re-sorts them). This is a first-order operator splitting of the DEM's velocity Verlet: the gas
// force changes on the drag relaxation time (~0.3 ms for 45 um beads) and the pressure's
// diffusion time over a cell, both far above the interval (the interval's gas CFL number
// |u_s| n dt / h is reported and refused above 1). The work the gas does on the grains is summed
// (gas_work_J); the jet protocol books it in the impact's energy balance
// (JetProtocol::external_work_J).
//
// The grid is fixed to the tube (the protocol's tube frame): r in [0, R_T], z in [0, H_gas]; the
// grains outside it (a jet above H_gas) feel no gas and are counted.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "common/output.hpp"
#include "granular/gas/exchange.hpp"
#include "granular/gas/grid.hpp"
#include "granular/gas/pore_pressure.hpp"

namespace fj::granular {
class System;
}

namespace fj::granular::gas {

struct CouplingParams {
  AxiGrid grid;
  ExchangeParams exchange;
  PorePressureParams pressure;
  int interval_steps = 100;  ///< DEM steps per gas step
  /// the factor the gas viscosity of exchange.gas / pressure was multiplied by (the scaled tube,
  /// granular.gas_viscosity_scale) [-]
  double viscosity_factor = 1;
  double axis_x_m = 0, axis_y_m = 0;
};

class GasCoupling {
 public:
  explicit GasCoupling(CouplingParams prm);
  /// After each DEM step: the gas impulse on the grains, and at the coupling interval the gas
  /// step (the first call deposits the grains and starts the gas at rest at p_top).
  void after_step(System& s);
  const PorePressure& gas() const { return gas_; }
  const CellCoefficients& coefficients() const { return cc_; }
  /// The gas steps (exchanges with the grains) taken so far.
  std::int64_t exchanges() const { return exchanges_; }
  /// The work the gas force has done on the grains so far [J].
  double work_J() const { return work_J_; }
  const CouplingParams& params() const { return prm_; }
  /// The gas's summary entries (gas_*).
  void summarize(Summary& S) const;
  /// The cells' state as CSV (r_m, z_m cell centres, p_Pa, porosity, permeability_m2,
  /// gas_velocity_r_m_per_s, gas_velocity_z_m_per_s), written atomically.
  void write_field(const std::filesystem::path& file) const;
  /// The total gas force on the grains held over the present interval (z component) [N], and
  /// what the cells received in the same exchange (sums to minus it).
  double grain_force_z_N() const;
  double cell_reaction_z_N() const;
  /// The axial momentum booked since the start, each the sum over the DEM steps of dt x the force
  /// held over that step [N s] (docs/gas.md, "Verification"). The gas has no inertia, so what it
  /// gives the grains it takes from the tube: the pressure (above p0) on the bottom wall and on
  /// the open top (the discrete gradient telescopes to these), and the free gas's resistance
  /// beta_f u_g against the tube; what is left is the defect of the grain-level interpolation.
  struct Impulses {
    double grains_z_N_s = 0;  ///< the gas force on the grains, as applied (sum dt f_z)
    double bottom_z_N_s = 0;  ///< int (p_bottom - p0) dA dt on the mixture, +z
    double top_z_N_s = 0;     ///< -int (p_top - p0) dA dt through the open top
    double tube_z_N_s = 0;    ///< -sum_c beta_f V_c u_g,z dt, the tube on the free gas
  };
  const Impulses& impulses() const { return imp_; }
  /// The forces of the same entries held over the present interval [N] (grains_z_N_s: the sum of
  /// the held gas forces on the grains inside the grid).
  Impulses held_forces_N() const;

 private:
  // The System adapter: the only members that touch System's state.
  /// The engine's clock and counters as the coupling reads them.
  struct EngineClock {
    std::int64_t steps = 0, rebuilds = 0;
    double dt_s = 0, t_s = 0;
    std::size_t grains = 0;
    Timers* timers = nullptr;
    const System* system = nullptr;
  };
  static EngineClock engine_clock(const System& s);
  /// Copies the grains' positions, velocities, radii and masses into view_ (grains outside the
  /// grid or lost are skipped).
  void read_grains(const System& s);
  /// Adds the held gas force's impulse f dt to the grains' velocities (and its work).
  void apply_impulse(System& s);

  void exchange(const System& s, double t_s, double dt_gas_s);
  /// The forces the tube holds over the interval (bottom and top pressure, free-gas resistance)
  /// and the check of the telescoping identity sum_c V_c (dp/dz)_c = -(bottom + top force).
  void tube_forces();
  void interpolate_forces();

  CouplingParams prm_;
  CicKernel kernel_;
  PorePressure gas_;
  std::vector<double> x_, v_, r_, m_, f_, cell_fr_, cell_fz_, slip_, eps_old_, us_r_, us_z_;
  CellCoefficients cc_;
  std::vector<unsigned char> skip_;
  GrainView view_;
  const System* sys_ = nullptr;  ///< the system the forces' slots belong to
  bool started_ = false;
  std::int64_t last_exchange_step_ = 0, forces_rebuild_ = -1;
  std::int64_t exchanges_ = 0, solves_ = 0, floored_max_ = 0, outside_max_ = 0;
  double cfl_max_ = 0, work_J_ = 0, p_max_ = 0, p_min_ = 0, action_reaction_max_ = 0;
  Impulses held_, imp_;  ///< held_: the forces of the present interval [N] (grains_z unused)
  double identity_max_ = 0;
};

}  // namespace fj::granular::gas
