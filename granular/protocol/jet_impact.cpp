// focusjet granular/protocol: the jet protocol's impact stage (the pre-impact geometry, the
// impulsive stop, the samples of the tip, the slab forces and the dissipation, the snapshots and
// slices) and its results; see jet_impl.hpp and jet.hpp.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "granular/protocol/jet_impl.hpp"
#include "granular/protocol/util.hpp"

namespace fj::granular::protocol {

namespace {

/// tip_trajectory.csv: the tip history relative to the tube (the figures read it): t, z_tip, the
/// fastest axial grain, t U0 / R_T, the tip's velocity / U0 and Eq. 2's V_jet over [0, t] / U0.
void write_tip_history(const std::filesystem::path& file, const JetResults& res, double R_T,
                       double U0) {
  atomic_write(file, [&](std::ostream& os) {
    os << std::setprecision(10)
       << "# jet tip relative to the tube (see docs/granular_jet.md), t from the stop; "
          "tip_velocity_tube_frame_over_U0: mean v_z of the tip's grains / U0; "
          "vjet_to_t_over_U0: (z_tip(t) - z_tip(0)) / t / U0 (Eq. 2 over [0, t])\n"
          "t_s,z_tip_m,axial_max_vz_m_per_s,t_U0_over_R,tip_velocity_tube_frame_over_U0,"
          "vjet_to_t_over_U0\n";
    for (std::size_t k = 0; k < res.t_s.size(); ++k) {
      os << res.t_s[k] << ',' << res.tip_z_m[k] << ',' << res.tip_vz_max_m_per_s[k] << ','
         << res.t_s[k] * U0 / R_T << ',' << res.tip_vz_m_per_s[k] / U0 << ',';
      if (res.t_s[k] > 0) os << (res.tip_z_m[k] - res.tip_z_m[0]) / res.t_s[k] / U0;
      os << '\n';
    }
  });
}

}  // namespace

/// What the impact stage records at its steps: the samples (tip, slab forces, dissipation), the
/// energy balance, the grain snapshots and the velocity slices, all relative to the tube.
struct JetProtocol::Impl::ImpactSampler {
  Impl& M;
  const JetConfig& C;
  System& S;
  JetResults& res;
  const Dissipation d0;  ///< the buckets at the stop
  const bool check_energy;
  const double e_mech0_J;
  const double w_ext0_J;  ///< the external work at the stop
  const std::int64_t lost0;
  std::int64_t every = 1, every_early = 1, n_early = 0, snap_every = 0;
  std::vector<std::int64_t> slice_steps;
  XdmfIndex xdmf;
  int n_snap = 0;
  std::vector<Vec3> xrel;
  std::vector<double> fmag;

  /// Constructed just after the stop. Energy balance in the tube frame only (there the walls
  /// are at rest and do no work).
  ImpactSampler(Impl& m, JetResults& r)
      : M(m),
        C(m.cfg),
        S(*m.sys),
        res(r),
        d0(S.dissipated()),
        check_energy(C.frame == "tube"),
        e_mech0_J(check_energy ? S.energies().mechanical() : 0.0),
        w_ext0_J(M.external_work_J ? M.external_work_J() : 0.0),
        lost0(S.lost_count()) {
    every = std::max<std::int64_t>(1, std::llround(C.sample_interval_s / S.prm.dt_s));
    every_early = std::max<std::int64_t>(1, std::llround(C.early_sample_interval_s / S.prm.dt_s));
    n_early = static_cast<std::int64_t>(std::floor(C.early_sampling_time_s / S.prm.dt_s));
    snap_every = C.snapshot_interval_s > 0
                     ? std::max<std::int64_t>(1, std::llround(C.snapshot_interval_s / S.prm.dt_s))
                     : 0;
    for (double ts : C.slice_times_s) slice_steps.push_back(std::llround(ts / S.prm.dt_s));
    xdmf.temporal = true;
  }

  /// Everything due at step k (counted from the stop) of an impact of n_imp steps.
  void at(std::int64_t k, std::int64_t n_imp) {
    if (k % every == 0 || k == n_imp || (k <= n_early && k % every_early == 0)) sample(k);
    if (check_energy && (k % every == 0 || k == n_imp) && S.lost_count() == lost0) balance(k);
    if (snap_every && k % snap_every == 0) snapshot(k);
    for (auto ks : slice_steps)
      if (ks == k) slice(k);
  }

  void relative(double t_abs) {
    const Vec3 off = M.tube_sched->offset(t_abs);
    xrel.resize(S.p.size());
    for (std::size_t i = 0; i < S.p.size(); ++i) xrel[i] = S.p.x_m[i] - off;
    fmag.resize(S.p.size());
    for (std::size_t i = 0; i < S.p.size(); ++i)
      fmag[i] = S.p.lost[i] ? 0.0 : norm(S.p.f_N[i] - S.p.m_kg[i] * S.prm.gravity_m_per_s2);
  }

  void balance(std::int64_t k) {
    ScopedTimerOpt t(M.timers, "observables");
    const double loss_J = e_mech0_J - S.energies().mechanical();
    const double r =
        ((S.dissipated() - d0).total() - external_work_J() - loss_J) / res.impact_kinetic_J;
    if (!(std::abs(r) <= std::abs(res.energy_balance_residual))) res.energy_balance_residual = r;
    res.energy_balance_until_s = static_cast<double>(k) * S.prm.dt_s;
  }

  /// The work of the external forces on the grains since the stop [J].
  double external_work_J() const {
    return M.external_work_J ? M.external_work_J() - w_ext0_J : 0.0;
  }

  void sample(std::int64_t k) {
    ScopedTimerOpt t(M.timers, "observables");
    relative(S.t_s);
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    const TipResult tip = jet_tip(xrel, S.p.lost, C.tip, &S.p.v_m_per_s);
    res.t_s.push_back(static_cast<double>(k) * S.prm.dt_s);
    res.tip_z_m.push_back(tip.found ? tip.z_m : std::numeric_limits<double>::quiet_NaN());
    res.tip_vz_m_per_s.push_back(tip.found ? tip.vz_m_per_s - vw.z
                                           : std::numeric_limits<double>::quiet_NaN());
    double vmax = -1e300;
    const double ra2 = C.tip.axis_radius_m * C.tip.axis_radius_m;
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i] && xrel[i].x * xrel[i].x + xrel[i].y * xrel[i].y < ra2)
        vmax = std::max(vmax, S.p.v_m_per_s[i].z - vw.z);
    res.tip_vz_max_m_per_s.push_back(vmax > -1e300 ? vmax : 0.0);
    res.slab_force_N.push_back(slab_mean(xrel, fmag, S.p.lost, res.slabs));
    res.dissipated.push_back(S.dissipated() - d0);  // every bucket, relative to the impact
  }

  void snapshot(std::int64_t k) {
    ScopedTimerOpt t(M.timers, "snapshots");
    relative(S.t_s);
    const std::size_t n = S.p.size();
    std::vector<double> X(3 * n), V(3 * n), F(3 * n), FM(n), RAD(n);
    std::vector<std::int64_t> ID(n);
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 f = S.p.f_N[i] - S.p.m_kg[i] * S.prm.gravity_m_per_s2;
      const Vec3 v = S.p.v_m_per_s[i] - vw;
      X[3 * i] = xrel[i].x, X[3 * i + 1] = xrel[i].y, X[3 * i + 2] = xrel[i].z;
      V[3 * i] = v.x, V[3 * i + 1] = v.y, V[3 * i + 2] = v.z;
      F[3 * i] = f.x, F[3 * i + 1] = f.y, F[3 * i + 2] = f.z;
      FM[i] = fmag[i];
      RAD[i] = S.p.r_m[i];
      ID[i] = static_cast<std::int64_t>(S.p.id[i]);
    }
    std::ostringstream nm;
    nm << "grains_" << std::setw(5) << std::setfill('0') << n_snap++ << ".h5";
    H5Writer h5(M.outdir / nm.str());
    h5.write("/position_m", X, 3);
    h5.write("/velocity_m_per_s", V, 3);
    h5.write("/contact_force_N", F, 3);
    h5.write("/contact_force_magnitude_N", FM, 1);
    h5.write("/radius_m", RAD, 1);
    h5.write("/id", ID, 1);
    h5.attribute("time_s", static_cast<double>(k) * S.prm.dt_s);
    h5.commit();
    XdmfIndex::Grid g;
    g.name = "grains";
    g.time = static_cast<double>(k) * S.prm.dt_s;
    g.topology = "Polyvertex";
    g.geometry_h5 = nm.str() + ":/position_m";
    g.n_points = n;
    g.attributes = {
        {"velocity_m_per_s", nm.str() + ":/velocity_m_per_s", n, 3, false},
        {"contact_force_N", nm.str() + ":/contact_force_N", n, 3, false},
        {"contact_force_magnitude_N", nm.str() + ":/contact_force_magnitude_N", n, 1, false},
        {"radius_m", nm.str() + ":/radius_m", n, 1, false},
        {"id", nm.str() + ":/id", n, 1, false, true}};
    xdmf.add(g);
    xdmf.write(M.outdir / "grains.xdmf");
  }

  void slice(std::int64_t k) {
    relative(S.t_s);
    std::vector<Vec3> vrel(S.p.size());
    const Vec3 vw = M.tube_sched->velocity(S.t_s);
    for (std::size_t i = 0; i < S.p.size(); ++i) vrel[i] = S.p.v_m_per_s[i] - vw;
    const auto rows = velocity_slice(S.p.id, xrel, vrel, S.p.lost, M.r);
    std::ostringstream nm;
    nm << "velocity_slice_t" << std::setw(8) << std::setfill('0')
       << std::llround(static_cast<double>(k) * S.prm.dt_s * 1e9) << "ns.csv";
    atomic_write(M.outdir / nm.str(), [&](std::ostream& os) {
      os << "# grains with |y| < d/2 at t = " << static_cast<double>(k) * S.prm.dt_s
         << " s after impact, tube frame\nid,x_m,z_m,vx_m_per_s,vz_m_per_s\n";
      os << std::setprecision(9);
      for (const auto& row : rows)
        os << row.id << ',' << row.x_m << ',' << row.z_m << ',' << row.vx_m_per_s << ','
           << row.vz_m_per_s << '\n';
    });
  }
};

/// Pre-impact geometry: surface profile, meniscus fit, fill height, packing fractions.
void JetProtocol::Impl::measure_pre_impact_geometry() {
  const System& S = *sys;
  const JetConfig& C = cfg;
  auto prof = surface_profile_cells(S.p.x_m, S.p.r_m, S.p.lost, C.diameter_m, R_T);
  if (prof.size() < 3) {
    // a bed so small that fewer than three radial bins hold a grain under the crater: the
    // annulus maxima (biased, see observables.hpp) are the only profile left
    info(
        "surface profile: fewer than 3 radial bins of cells hold grains; using the annulus "
        "maxima for the contact angle");
    prof = surface_profile(S.p.x_m, S.p.r_m, S.p.lost, C.diameter_m, R_T);
  }
  res.profile_bins = static_cast<int>(prof.size());
  if (prof.size() >= 3) {
    res.meniscus = fit_meniscus(prof, R_T);
  } else {
    // the crater reaches the floor (tiny beds): no surface to fit; its flank meets the wall
    // vertically (0 deg), as a hemisphere narrower than the tube
    info("surface profile: " + std::to_string(prof.size()) +
         " radial bins hold grains: the crater reaches the floor; contact angle set to 0");
    res.meniscus.contact_angle_deg = 0;
    res.meniscus.sphere_radius_m = Rc;
    res.meniscus.axis_height_m = prof.empty() ? 0.0 : prof.front().second;
    res.meniscus.wall_height_m = prof.empty() ? z_top_m + r : prof.back().second;
  }
  res.surface_axis_m = res.meniscus.axis_height_m;
  res.surface_wall_m = res.meniscus.wall_height_m;
  res.fill_height_m = res.surface_wall_m;
  res.packing_fraction =
      packing_fraction_core(S.p.x_m, S.p.r_m, R_T, 2 * C.diameter_m, 0.25 * res.surface_axis_m,
                            0.75 * res.surface_axis_m);
  double vg = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < S.p.size(); ++i)
    if (!S.p.lost[i]) {
      vg += 4.0 / 3.0 * kPi * std::pow(S.p.r_m[i], 3);
      ++n;
    }
  res.n_particles = n;
  res.packing_fraction_global = vg / (kPi * R_T * R_T * res.fill_height_m);
}

/// The impulsive stop at t_imp: the cap released (at_impact), the preparation's motion reset if
/// asked, then every grain given -U0 (tube frame) or the tube set moving at +U0 (lab frame).
void JetProtocol::Impl::apply_stop(double t_imp) {
  System& S = *sys;
  const JetConfig& C = cfg;
  res.prestop_rms_speed_m_per_s = rms_speed(S);
  if (C.cap_release == "at_impact" && C.meniscus != "flat") cap_sched->change(t_imp, {}, false);
  const Vec3 U{0, 0, C.U0_m_per_s};
  if (C.reset_velocities_at_stop) {
    const Vec3 vw = tube_sched->velocity(S.t_s);
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i]) {
        S.p.v_m_per_s[i] = vw;
        S.p.w_rad_s[i] = Vec3{};
      }
  }
  if (C.frame == "tube") {
    for (std::size_t i = 0; i < S.p.size(); ++i)
      if (!S.p.lost[i]) S.p.v_m_per_s[i] -= U;
  } else {
    tube_sched->change(t_imp, U, true);
  }
  res.impact_kinetic_J = 0;
  for (std::size_t i = 0; i < S.p.size(); ++i)
    if (!S.p.lost[i]) res.impact_kinetic_J += 0.5 * S.p.m_kg[i] * C.U0_m_per_s * C.U0_m_per_s;
}

/// The stop and the measurement: runs impact_time_s() (at least the matched window) after it.
StageRecord JetProtocol::Impl::impact() {
  System& S = *sys;
  const JetConfig& C = cfg;
  const double t_imp = S.t_s;
  t_stop_s = t_imp;
  measure_pre_impact_geometry();
  apply_stop(t_imp);
  ImpactSampler smp(*this, res);
  res.slabs.z_lo_m = 0;
  res.slabs.dz_m = C.slab_thickness_d * C.diameter_m;
  res.slabs.n =
      std::max(1, static_cast<int>(std::ceil((res.fill_height_m + C.diameter_m) / res.slabs.dz_m)));
  res.meniscus_slab = std::max(0, res.slabs.index(res.surface_axis_m - C.diameter_m));
  // the measurement runs at least to the matched window (the paper's t U0 / R_T)
  const double t_meas = C.impact_time_s();
  if (t_meas > C.measurement_time_s)
    info("impact: measuring to the matched window " + format_number(t_meas) + " s (the paper's " +
         format_number(C.paper_window_s) + " s in its " + format_number(C.paper_tube_diameter_m) +
         " m tube), past granular_jet.measurement_time_s = " + format_number(C.measurement_time_s) +
         " s");
  const auto n_imp = static_cast<std::int64_t>(std::ceil(t_meas / S.prm.dt_s - 1e-9));
  StageRecord rec;
  rec.name = "impact";
  const auto w0 = std::chrono::steady_clock::now();
  std::unique_ptr<Progress> prog;
  if (log) prog = std::make_unique<Progress>(*log, "impact", t_meas, n_imp);
  ScopedTimerOpt timer(timers, "stage impact");
  for (std::int64_t k = 0; k <= n_imp; ++k) {
    smp.at(k, n_imp);
    if (k == n_imp) break;
    S.step();
    after_step(S);
    if (prog) prog->update(k + 1, static_cast<double>(k + 1) * S.prm.dt_s);
  }
  if (prog) prog->finish(n_imp, t_meas);
  res.external_work_J = smp.external_work_J();
  rec.ended_by = "time";
  rec.steps = n_imp;
  rec.time_s = static_cast<double>(n_imp) * S.prm.dt_s;
  rec.rms_speed_m_per_s = rms_speed(S);
  rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  info("stage impact: " + std::to_string(n_imp) + " steps, " + format_number(rec.time_s * 1e3) +
       " ms after the stop, " + format_number(rec.wall_s, 3) + " s wall");
  res.impact_steps = n_imp;
  return rec;
}

/// The jet's width at the end of the window (observables.hpp, jet_width_half_max), relative to
/// the tube, half-way between the crater's pole at the stop and the tip.
void JetProtocol::Impl::measure_jet_width() {
  const System& S = *sys;
  res.crater_radius_m = cfg.meniscus == "flat" ? 0.0 : Rc;
  if (res.tip_z_m.empty() || cfg.meniscus == "flat") {
    res.missing["jet_width_over_d"] = res.missing["jet_width_over_tube_diameter"] =
        cfg.meniscus == "flat" ? "a flat surface: no crater to focus a jet" : "no tip history";
    return;
  }
  const Vec3 off = tube_sched->offset(S.t_s), vw = tube_sched->velocity(S.t_s);
  std::vector<Vec3> xrel(S.p.size()), vrel(S.p.size());
  for (std::size_t i = 0; i < S.p.size(); ++i) {
    xrel[i] = S.p.x_m[i] - off;
    vrel[i] = S.p.v_m_per_s[i] - vw;
  }
  const double z_mid = 0.5 * (res.surface_axis_m + res.tip_z_m.back());
  const JetWidth w = jet_width_half_max(xrel, vrel, S.p.lost, z_mid, cfg.diameter_m, R_T);
  res.jet_width_m = w.full_width_m;
  res.jet_width_slab_grains = w.slab_grains;
  if (!std::isfinite(w.full_width_m))
    res.missing["jet_width_over_d"] = res.missing["jet_width_over_tube_diameter"] =
        "no grain rises on the axis half-way between the crater's pole and the tip at the end of "
        "the window (" +
        std::to_string(w.slab_grains) + " grains in the slab)";
}

JetResults JetProtocol::Impl::results() {
  const System& S = *sys;
  write_tip_history(outdir / "tip_trajectory.csv", res, R_T, cfg.U0_m_per_s);
  double mv = 0, mm = 0;
  const Vec3 vw = tube_sched->velocity(S.t_s);
  for (std::size_t i = 0; i < S.p.size(); ++i)
    if (!S.p.lost[i]) {
      mv += S.p.m_kg[i] * (S.p.v_m_per_s[i].z - vw.z);
      mm += S.p.m_kg[i];
    }
  res.bed_mean_vz_end_m_per_s = mm > 0 ? mv / mm : 0.0;
  measure_jet_width();
  derive_jet_observables(res, cfg, cfg.impact_time_s(), log);
  res.lost = S.lost_count();
  // the steps of the stages this run ran (a run from a checkpoint leaves out the stages the
  // checkpoint had done, `restored:...`); S.steps is the clock, restarted at each change of dt
  res.steps_total = 0;
  for (const StageRecord& rec : records)
    if (rec.ended_by.rfind("restored:", 0) != 0) res.steps_total += rec.steps;
  res.carved = carved;
  res.press_jammed = press_jammed;
  res.stages = records;
  return res;
}

}  // namespace fj::granular::protocol
