// focusjet granular gas: the pore gas coupled to a DEM system (see coupling.hpp).
#include "granular/gas/coupling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "granular/system.hpp"

namespace fj::granular::gas {

GasCoupling::GasCoupling(CouplingParams prm)
    : prm_(prm), kernel_(prm.grid), gas_(prm.grid, prm.pressure) {
  slip_.assign(prm.grid.cells(), 0.0);
  p_max_ = p_min_ = prm.pressure.top_pressure_Pa;
}

// ---- the System adapter: the only code of the gas that touches System's state (read_grains,
// engine_clock, apply_impulse)

GasCoupling::EngineClock GasCoupling::engine_clock(const System& s) {
  return {s.steps(), s.rebuilds(), s.prm.dt_s, s.t_s, s.p.size(), s.timers, &s};
}

// Serial, in slot order (the same bits at any thread count): a few flops per grain, while a
// parallel region of its own costs the force threads a barrier per DEM step, which on a machine
// with more threads than free cores costs more than the DEM step's own regions (docs/gas.md,
// "Cost").
void GasCoupling::apply_impulse(System& s) {
  const double dt = s.prm.dt_s;
  const std::size_t n = s.p.size();
  double work_J = 0, fz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (skip_[i] || s.p.lost[i]) continue;
    const Vec3 f{f_[3 * i], f_[3 * i + 1], f_[3 * i + 2]};
    Vec3& v = s.p.v_m_per_s[i];
    v += (dt / m_[i]) * f;
    work_J += dt * dot(f, v);
    fz += f.z;
  }
  work_J_ += work_J;
  imp_.grains_z_N_s += dt * fz;
  imp_.bottom_z_N_s += dt * held_.bottom_z_N_s;
  imp_.top_z_N_s += dt * held_.top_z_N_s;
  imp_.tube_z_N_s += dt * held_.tube_z_N_s;
}

void GasCoupling::read_grains(const System& s) {
  const std::size_t n = s.p.size();
  x_.resize(3 * n);
  v_.resize(3 * n);
  r_.resize(n);
  m_.resize(n);
  skip_.assign(n, 0);
  std::int64_t outside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 &x = s.p.x_m[i], &v = s.p.v_m_per_s[i];
    x_[3 * i] = x.x;
    x_[3 * i + 1] = x.y;
    x_[3 * i + 2] = x.z;
    v_[3 * i] = v.x;
    v_[3 * i + 1] = v.y;
    v_[3 * i + 2] = v.z;
    r_[i] = s.p.r_m[i];
    m_[i] = s.p.m_kg[i];
    const double rc = std::hypot(x.x - prm_.axis_x_m, x.y - prm_.axis_y_m);
    if (s.p.lost[i]) {
      skip_[i] = 1;
    } else if (!prm_.grid.covers(rc, x.z)) {
      skip_[i] = 1;
      ++outside;
    }
  }
  outside_max_ = std::max(outside_max_, outside);
  view_.x = x_.data();
  view_.v = v_.data();
  view_.r = r_.data();
  view_.skip = skip_.data();
  view_.n = n;
  view_.axis_x_m = prm_.axis_x_m;
  view_.axis_y_m = prm_.axis_y_m;
}

void GasCoupling::interpolate_forces() {
  grain_gas_forces(kernel_, view_, gas_, cc_, prm_.exchange, f_, cell_fr_, cell_fz_);
}

// ---- the gas's own state

void GasCoupling::tube_forces() {
  const AxiGrid& g = prm_.grid;
  const double p0 = prm_.exchange.gas.ambient_pressure_Pa, pt = gas_.params().top_pressure_Pa;
  const double bf = free_gas_resistance(g, prm_.exchange.gas.viscosity_Pa_s);
  std::vector<double> gr, gz;
  gas_.gradient(gr, gz);
  double bottom = 0, top = 0, tube = 0, sum_gz = 0, scale = 0;
  for (int i = 0; i < g.nr; ++i) {
    bottom += g.axial_face_area(i) * (gas_.bottom_face_pressure_Pa(i) - p0);
    top -= g.axial_face_area(i) * (pt - p0);
  }
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i) {
      const std::size_t c = g.index(i, j);
      tube -= bf * g.volume(i) * cc_.ug_z[c];
      sum_gz += g.volume(i) * gz[c];
      scale += g.volume(i) * std::abs(gz[c]);
    }
  held_.bottom_z_N_s = bottom;
  held_.top_z_N_s = top;
  held_.tube_z_N_s = tube;
  if (scale > 0) identity_max_ = std::max(identity_max_, std::abs(sum_gz + bottom + top) / scale);
}

void GasCoupling::exchange(const System& s, double t_s, double dt_gas_s) {
  read_grains(s);
  eps_old_ = gas_.porosity();
  const int floored = deposit_grains(kernel_, view_, prm_.exchange, gas_.porosity(), us_r_, us_z_);
  floored_max_ = std::max<std::int64_t>(floored_max_, floored);
  if (!started_) eps_old_ = gas_.porosity();  // (the gas starts at rest in the bed it finds)
  cell_coefficients(prm_.exchange, prm_.grid, gas_.porosity(), slip_, gas_.pressure_Pa(), cc_,
                    gas_.permeability_m2());
  for (std::size_t c = 0; c < us_r_.size(); ++c) {  // the gas is carried at chi u_s
    gas_.solid_velocity_r()[c] = cc_.chi[c] * us_r_[c];
    gas_.solid_velocity_z()[c] = cc_.chi[c] * us_z_[c];
  }
  if (started_ && dt_gas_s > 0) {
    solves_ += gas_.step(dt_gas_s, eps_old_);
    cfl_max_ = std::max(cfl_max_, gas_.last_cfl());
    if (gas_.last_cfl() > 1)
      throw RunRefused("gas: the grains cross " + std::to_string(gas_.last_cfl()) +
                       " cells in one gas step (CFL > 1 at t = " + std::to_string(t_s) +
                       " s); lower granular.gas_coupling_steps");
    for (double p : gas_.pressure_Pa()) {
      p_max_ = std::max(p_max_, p);
      p_min_ = std::min(p_min_, p);
    }
  }
  cell_gas_velocity(gas_, us_r_, us_z_, cc_, slip_);
  interpolate_forces();
  tube_forces();
  // action and reaction: the grains' total axial force against the cells'
  double fz = 0, rz = 0, scale = 0;
  for (std::size_t i = 0; i < r_.size(); ++i) {
    fz += f_[3 * i + 2];
    scale += std::abs(f_[3 * i + 2]);
  }
  for (double c : cell_fz_) rz += c;
  if (scale > 0) action_reaction_max_ = std::max(action_reaction_max_, std::abs(fz + rz) / scale);
  ++exchanges_;
  started_ = true;
}

void GasCoupling::after_step(System& s) {
  const EngineClock c = engine_clock(s);
  ScopedTimerOpt timer(c.timers, "gas");
  if (!started_ || c.steps - last_exchange_step_ >= prm_.interval_steps) {
    const double dt_gas =
        started_ ? static_cast<double>(c.steps - last_exchange_step_) * c.dt_s : 0.0;
    exchange(s, c.t_s, dt_gas);
    last_exchange_step_ = c.steps;
    forces_rebuild_ = c.rebuilds;
    sys_ = c.system;
  } else if (c.system != sys_ || c.rebuilds != forces_rebuild_ || 3 * c.grains != f_.size()) {
    read_grains(s);  // (the engine re-sorted its slots, or the protocol made a new system)
    interpolate_forces();
    forces_rebuild_ = c.rebuilds;
    sys_ = c.system;
  }
  apply_impulse(s);  // the impulse of this step, and the work it does
}

double GasCoupling::grain_force_z_N() const {
  double f = 0;
  for (std::size_t i = 0; i < r_.size(); ++i) f += f_[3 * i + 2];
  return f;
}

GasCoupling::Impulses GasCoupling::held_forces_N() const {
  Impulses f = held_;
  f.grains_z_N_s = grain_force_z_N();
  return f;
}

double GasCoupling::cell_reaction_z_N() const {
  double f = 0;
  for (double c : cell_fz_) f += c;
  return f;
}

void GasCoupling::write_field(const std::filesystem::path& file) const {
  const AxiGrid& g = prm_.grid;
  atomic_write(file, [&](std::ostream& os) {
    os << "r_m,z_m,p_Pa,porosity,permeability_m2,gas_velocity_r_m_per_s,gas_velocity_z_m_per_s\n";
    os.precision(12);
    for (int j = 0; j < g.nz; ++j)
      for (int i = 0; i < g.nr; ++i) {
        const std::size_t c = g.index(i, j);
        os << g.r_centre(i) << ',' << g.z_centre(j) << ',' << gas_.pressure_Pa()[c] << ','
           << gas_.porosity()[c] << ',' << gas_.permeability_m2()[c] << ','
           << (c < cc_.ug_r.size() ? cc_.ug_r[c] : 0.0) << ','
           << (c < cc_.ug_z.size() ? cc_.ug_z[c] : 0.0) << '\n';
      }
  });
}

void GasCoupling::summarize(Summary& S) const {
  S.set("gas_model", "darcy");
  S.set("gas_cells_radial", prm_.grid.nr);
  S.set("gas_cells_axial", prm_.grid.nz);
  S.set("gas_grid_height_m", prm_.grid.z_max_m - prm_.grid.z_min_m);
  S.set("gas_coupling_steps", prm_.interval_steps);
  S.set("gas_viscosity_factor", prm_.viscosity_factor);
  S.set("gas_viscosity_effective_Pa_s", prm_.exchange.gas.viscosity_Pa_s);
  S.set("gas_exchanges", exchanges_);
  S.set("gas_solves", solves_);
  S.set("gas_cfl_max", cfl_max_);
  S.set("gas_work_J", work_J_);
  S.set("gas_action_reaction_max_rel", action_reaction_max_);
  S.set("gas_impulse_on_grains_z_N_s", imp_.grains_z_N_s);
  S.set("gas_bottom_pressure_impulse_z_N_s", imp_.bottom_z_N_s);
  S.set("gas_top_pressure_impulse_z_N_s", imp_.top_z_N_s);
  S.set("gas_tube_resistance_impulse_z_N_s", imp_.tube_z_N_s);
  S.set("gas_pressure_identity_max_rel", identity_max_);
  S.set("gas_pressure_max_Pa", p_max_);
  S.set("gas_pressure_min_Pa", p_min_);
  S.set("gas_cells_at_porosity_floor_max", floored_max_);
  S.set("gas_grains_outside_grid_max", outside_max_);
}

}  // namespace fj::granular::gas
