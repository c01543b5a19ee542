// Tests of the granular jet protocol on tiny beds: stage checkpoints restart bitwise, the lab frame
// (walls moving at +U0) agrees with the tube frame (grains given -U0), stage bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "granular/protocol/jet.hpp"
#include "granular/protocol/lattice_fill.hpp"

using namespace fj::granular;
using namespace fj::granular::protocol;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(FOCUSJET_BINARY_DIR) / "test-scratch" / "granular_jet" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// The matched window (the paper's t U0 / R_T) set to the measurement time.
void match_window_to_measurement(JetConfig& c) {
  c.paper_window_s = c.measurement_time_s * c.paper_tube_diameter_m / c.tube_diameter_m;
}

JetConfig tiny() {
  JetConfig c;
  c.n_particles = 200;
  c.tube_diameter_m = 8 * 45e-6;
  c.settle_youngs_modulus_Pa = 1e6;
  c.settle_min_time_s = 1e-3;
  c.settle_max_time_s = 1.5e-3;
  c.relax_min_time_s = 2e-5;
  c.relax_max_time_s = 4e-5;
  c.measurement_time_s = 5e-5;
  c.vjet_window_s = 5e-5;
  c.sample_interval_s = 5e-6;
  c.check_every_steps = 50;
  match_window_to_measurement(c);
  return c;
}

struct Snap {
  std::vector<std::uint64_t> id;
  std::vector<Vec3> x, v;
  std::int64_t steps;
};
Snap snap(const System& s) {
  Snap o;
  std::vector<std::size_t> ord(s.p.size());
  for (std::size_t i = 0; i < ord.size(); ++i) ord[i] = i;
  std::sort(ord.begin(), ord.end(), [&](auto a, auto b) { return s.p.id[a] < s.p.id[b]; });
  for (auto i : ord) {
    o.id.push_back(s.p.id[i]);
    o.x.push_back(s.p.x_m[i]);
    o.v.push_back(s.p.v_m_per_s[i]);
  }
  o.steps = s.steps();
  return o;
}
bool bitwise_equal(const Snap& a, const Snap& b) {
  if (a.id != b.id || a.steps != b.steps) return false;
  for (std::size_t i = 0; i < a.x.size(); ++i)
    if (a.x[i].x != b.x[i].x || a.x[i].y != b.x[i].y || a.x[i].z != b.x[i].z ||
        a.v[i].x != b.v[i].x || a.v[i].y != b.v[i].y || a.v[i].z != b.v[i].z)
      return false;
  return true;
}

}  // namespace

TEST(JetProtocol, EveryStageCheckpointRestartsBitwise) {
  const fs::path out = scratch("restart_full");
  JetConfig c = tiny();
  c.meniscus = "hemisphere";
  c.cap_release = "withdraw";  // every stage does something
  c.withdraw_speed_m_per_s = 2.0;
  c.stabilise_time_s = 1e-5;
  JetProtocol full(c, out);
  const JetResults rf = full.run();
  const Snap ref = snap(full.system());
  ASSERT_EQ(rf.stages.size(), 5u);
  EXPECT_EQ(rf.stages[0].name, "settle");
  EXPECT_EQ(rf.stages[1].ended_by, "carved");
  EXPECT_GT(rf.carved, 0u);
  for (int k = 1; k <= 4; ++k) {
    const auto& st = rf.stages[static_cast<std::size_t>(k - 1)];
    ASSERT_TRUE(fs::exists(st.checkpoint)) << st.name;
    JetConfig r = c;
    r.from_checkpoint = st.checkpoint.string();
    JetProtocol again(r, scratch("restart_from_" + st.name));
    const JetResults rr = again.run();
    EXPECT_TRUE(bitwise_equal(ref, snap(again.system()))) << "restart after stage " << st.name;
    ASSERT_EQ(rr.tip_z_m.size(), rf.tip_z_m.size());
    for (std::size_t i = 0; i < rr.tip_z_m.size(); ++i) EXPECT_EQ(rr.tip_z_m[i], rf.tip_z_m[i]);
    EXPECT_EQ(rr.vjet_m_per_s, rf.vjet_m_per_s);
  }
}

// Checkpoints are named after their stage ("withdraw.restart"); a run directory written with the
// numbered names ("4_withdraw.restart") is still found and restarts bitwise.
TEST(JetProtocol, CheckpointsAreNamedAfterTheStageAndOldNumberedNamesStillRestart) {
  const fs::path out = scratch("named");
  JetConfig c = tiny();
  c.meniscus = "flat";
  JetProtocol full(c, out);
  const JetResults rf = full.run();
  const Snap ref = snap(full.system());
  for (const auto& st : rf.stages) {
    EXPECT_EQ(st.checkpoint.filename().string(), st.name + ".restart");
    EXPECT_EQ(stage_checkpoint(out, st.name), st.checkpoint);
  }
  EXPECT_EQ(prepared_checkpoint(out).filename().string(), "withdraw.restart");
  // an older run directory: the same files under the numbered names
  const fs::path old = scratch("numbered");
  fs::create_directories(old / "checkpoints");
  for (std::size_t k = 0; k < rf.stages.size(); ++k) {
    const std::string nm = JetProtocol::stage_names()[k];
    const std::string num = std::to_string(k + 1) + "_" + nm;
    EXPECT_EQ(numbered_stage_checkpoint_name(nm), num + ".restart");
    fs::copy_file(out / "checkpoints" / (nm + ".restart"),
                  old / "checkpoints" / (num + ".restart"));
    fs::copy_file(out / "checkpoints" / (nm + ".json"), old / "checkpoints" / (num + ".json"));
  }
  const fs::path ck = prepared_checkpoint(old);
  EXPECT_EQ(ck, old / "checkpoints" / "4_withdraw.restart");
  JetConfig r = c;
  r.from_checkpoint = ck.string();
  JetProtocol again(r, scratch("numbered_again"));
  const JetResults rr = again.run();
  EXPECT_TRUE(bitwise_equal(ref, snap(again.system())));
  EXPECT_EQ(rr.vjet_matched_m_per_s, rf.vjet_matched_m_per_s);
}

TEST(JetProtocol, LabFrameAgreesWithTubeFrame) {
  JetConfig c = tiny();
  c.meniscus = "flat";
  c.measurement_time_s = 1e-4;
  c.vjet_window_s = 1e-4;
  JetProtocol prep(c, scratch("frame_prep"));
  Snap tube_end, lab_end;
  const JetResults rt = prep.run();
  tube_end = snap(prep.system());
  JetConfig l = c;
  l.frame = "lab";
  l.from_checkpoint = rt.stages[3].checkpoint.string();  // after withdraw: before the stop
  JetProtocol lab(l, scratch("frame_lab"));
  const JetResults rl = lab.run();
  lab_end = snap(lab.system());
  // Galilean frames: x_tube = x_lab - U0 t e_z, v_tube = v_lab - U0 e_z. Only roundoff differs
  // (the wall offset U0 t is added and subtracted). Most grains agree to roundoff; a grain at a
  // discontinuity of the contact law (stick/slip at the Coulomb limit, a contact forming within
  // roundoff of touch) may branch differently, and its neighbours follow (measured after 2000
  // steps: median difference 5e-17 m, 90th percentile 1.4e-7 m, max 1.3e-6 m). So: half of the
  // grains agree to 1e-9 d, the mean velocity to 1e-3 U0 and V_jet to 1e-6 U0.
  const double T = static_cast<double>(rl.impact_steps) * prep.system().prm.dt_s;
  const double U0 = c.U0_m_per_s;
  ASSERT_EQ(tube_end.id, lab_end.id);
  std::vector<double> e;
  Vec3 ct{}, cl{};
  for (std::size_t i = 0; i < tube_end.x.size(); ++i) {
    e.push_back(norm(lab_end.x[i] - Vec3{0, 0, U0 * T} - tube_end.x[i]));
    ct += tube_end.v[i];
    cl += lab_end.v[i] - Vec3{0, 0, U0};
  }
  std::sort(e.begin(), e.end());
  const double n = static_cast<double>(e.size());
  EXPECT_LT(e[e.size() / 2], 1e-9 * c.diameter_m);
  EXPECT_NEAR(ct.z / n, cl.z / n, 1e-3 * U0);
  EXPECT_GT(ct.z / n, 0.05 * U0);  // the bed has rebounded: the comparison is not trivial
  EXPECT_NEAR(rl.vjet_m_per_s, rt.vjet_m_per_s, 1e-6 * U0);
  EXPECT_EQ(rl.lost, rt.lost);
  // energy balance (tube frame only): the dissipation buckets against the loss of mechanical
  // energy computed from the state (kinetic, rotational, elastic, gravitational), independently
  // of the buckets. The dashpot buckets are exact for the scheme; what is left is
  // first order: the engine's bound is |gap| < 0.15 dt/T_R of the loss
  // (GranularEnergy.AllBucketsSumToTheLossWithAGapThatShrinksWithDt). The jet_ci bed gives
  // 0.0038 / 0.0022 / 0.0013 at 0.2 / 0.1 / 0.05 T_R (a rate count gamma |v|^2 dt would give
  // 0.042 / 0.020 / 0.010), and the 35k bed at H = 110 mm 0.0019 at 0.2 T_R (rate count: +0.51).
  EXPECT_TRUE(std::isnan(rl.energy_balance_residual));
  ASSERT_TRUE(std::isfinite(rt.energy_balance_residual));
  EXPECT_LT(std::abs(rt.energy_balance_residual), 0.15 * c.dt_rayleigh_fraction);
  EXPECT_GT(rt.energy_balance_until_s, 0.5 * T);
}

TEST(JetProtocol, PressedCapIsReportedAndFallsBackToCarving) {
  JetConfig c = tiny();
  c.meniscus = "hemisphere";
  c.meniscus_method = "press";
  c.press_speed_m_per_s = 1.0;
  c.n_particles = 400;  // a bed deeper than the carved crater (200 grains: it reaches the floor)
  // long enough for the stress wave to reach the bottom of the (robustly placed, deeper) crater
  c.measurement_time_s = 5e-5;
  c.vjet_window_s = 5e-5;
  JetProtocol p(c, scratch("press"));
  const JetResults r = p.run();
  // with a cap-wall gap of 0.02 R_T = 0.08 d the displaced grains cannot escape: the press jams
  // (as in LIGGGHTS) before the equator reaches the surface, and the crater is carved instead
  EXPECT_TRUE(r.press_jammed);
  EXPECT_GT(r.carved, 0u);
  EXPECT_NE(r.stages[1].ended_by.find("carved"), std::string::npos);
}

TEST(JetProtocol, RunTooShortForTheFrontIsMeasuredNotRefused) {
  // a window far shorter than the stress wave's transit (3 steps): the run is not refused; what
  // it measured (the tip trajectory, V_jet, the dissipation) is written
  JetConfig c = tiny();
  c.meniscus = "flat";
  c.measurement_time_s = 1.5e-7;
  c.vjet_window_s = 1.5e-7;
  c.sample_interval_s = 5e-8;
  match_window_to_measurement(c);
  const fs::path out = scratch("short");
  JetProtocol p(c, out);
  const JetResults r = p.run();
  EXPECT_TRUE(std::isfinite(r.vjet_m_per_s));
  EXPECT_TRUE(std::isfinite(r.vjet_matched_m_per_s));
  EXPECT_EQ(r.dissipated.size(), r.t_s.size());
  EXPECT_EQ(r.missing.count("vjet_over_U0"), 0u);
  std::ifstream f(out / "tip_trajectory.csv");
  ASSERT_TRUE(f.good());
  std::string line;
  int rows = 0;
  while (std::getline(f, line))
    if (!line.empty() && line[0] != '#' && line.rfind("t_s", 0) != 0) ++rows;
  EXPECT_GE(rows, 2);
}

// What cannot be measured is reported missing with its reason; the rest is measured. Synthetic
// series: the tip rises at 0.5 m/s, the front reaches slabs 0 and 1 only, the meniscus is slab 3.
TEST(JetProtocol, UnmeasurableObservablesAreMissingWithTheirReason) {
  JetConfig c = tiny();
  c.vjet_window_s = 4e-6;
  c.measurement_time_s = 4e-6;
  match_window_to_measurement(c);
  c.impulse_window_s = 1e-6;
  JetResults r;
  r.slabs.n = 5;
  r.slabs.dz_m = 2 * c.diameter_m;
  r.meniscus_slab = 3;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 1e-8;
    r.t_s.push_back(t);
    r.tip_z_m.push_back(1e-4 + 0.5 * t);
    std::vector<double> f = {1.0, 0.5, 0.2, 0.1, 0.0};
    f[0] += std::max(0.0, 1 - std::abs(t - 0.5e-6) / 0.3e-6);
    f[1] += 0.3 * std::max(0.0, 1 - std::abs(t - 1.5e-6) / 0.3e-6);
    f[2] -= 1e-3 * t / 4e-6;  // slab 2 unloads slowly: the front stops below it
    r.slab_force_N.push_back(f);
  }
  derive_jet_observables(r, c, 4e-6);
  EXPECT_NEAR(r.vjet_m_per_s, 0.5, 1e-9);
  EXPECT_NEAR(r.vjet_matched_m_per_s, 0.5, 1e-9);
  EXPECT_TRUE(std::isfinite(r.slab_arrival_s[0]));
  EXPECT_TRUE(std::isfinite(r.slab_arrival_s[1]));
  EXPECT_TRUE(std::isnan(r.slab_arrival_s[2]));
  EXPECT_TRUE(std::isnan(r.t_arrival_s));
  for (const char* key :
       {"stress_wave_arrival_s", "stress_wave_speed_m_per_s", "impulse_ratio_meniscus_over_bottom",
        "impulse_ratio_to_arrival_meniscus_over_bottom"}) {
    ASSERT_EQ(r.missing.count(key), 1u) << key;
    EXPECT_FALSE(r.missing.at(key).empty());
  }
  EXPECT_NE(r.missing.at("stress_wave_arrival_s").find("up to slab 2 of 3"), std::string::npos)
      << r.missing.at("stress_wave_arrival_s");
  EXPECT_EQ(r.missing.count("vjet_over_U0"), 0u);
  EXPECT_TRUE(std::isnan(r.impulse_ratio));
  EXPECT_GT(r.impulse_N_s[0], 0);  // the impulse over the front's passage where it passed
  // the tip lost after 2 us: V_jet missing too
  JetResults q = r;
  q.missing.clear();
  for (std::size_t k = 201; k < q.tip_z_m.size(); ++k)
    q.tip_z_m[k] = std::numeric_limits<double>::quiet_NaN();
  derive_jet_observables(q, c, 4e-6);
  ASSERT_EQ(q.missing.count("vjet_over_U0"), 1u);
  EXPECT_TRUE(std::isnan(q.vjet_m_per_s));
}

// A checkpoint restarted at another dt (focusjet converge) keeps its clock running forwards (the
// walls' schedules, e.g. the cap's removal at the stop, follow it): the impact stage ends a
// measurement time after the checkpoint's time. (Before the fix the clock restarted at
// steps x dt_new: 0.00082 s against 0.00159 s here.)
TEST(JetProtocol, CheckpointRestartedAtAnotherDtKeepsTheClock) {
  JetConfig c = tiny();
  const auto dir = scratch("other_dt");
  c.write_checkpoints = true;
  {
    JetProtocol full(c, dir / "full");
    full.run();
  }
  const fs::path ck = stage_checkpoint(dir / "full", "relax");
  ASSERT_TRUE(fs::exists(ck));
  for (double frac : {0.1, 0.05}) {
    JetConfig r = c;
    r.from_checkpoint = ck.string();
    r.dt_rayleigh_fraction = frac;
    r.write_checkpoints = false;
    double t_restored = -1, t_end = -1;
    JetProtocol again(r, dir / ("dt" + std::to_string(frac)));
    again.on_stage = [&](const std::string& stage, const System& s) {
      if (stage == "withdraw") t_restored = s.t_s;  // (skipped: the state of the checkpoint)
      if (stage == "impact") t_end = s.t_s;  // (the impact stage ends after measurement_time_s)
    };
    again.run();
    SCOPED_TRACE(frac);
    EXPECT_GT(t_restored, 0.0);
    EXPECT_GE(t_end, t_restored + c.measurement_time_s * (1 - 1e-9));
  }
}

// The matched window: the impact stage runs at least to the paper's t U0 / R_T (its 10 ms in the
// 14.2 mm tube, scaled by D_T / D), and V_jet over it is Eq. 2's tip displacement / window.
TEST(JetProtocol, MeasuresToTheMatchedWindowAndReportsVjetOverIt) {
  JetConfig c = tiny();
  c.meniscus = "flat";
  c.measurement_time_s = 2e-5;
  c.vjet_window_s = 2e-5;
  c.paper_window_s = 10e-3;
  c.paper_tube_diameter_m = c.tube_diameter_m * 10e-3 / 6e-5;  // matched window 60 us
  ASSERT_NEAR(c.matched_window_s(), 6e-5, 1e-18);
  const fs::path out = scratch("matched");
  JetProtocol p(c, out);
  const JetResults r = p.run();
  const double dt = p.system().prm.dt_s;
  EXPECT_GE(static_cast<double>(r.impact_steps) * dt, 6e-5 * (1 - 1e-9));
  EXPECT_LT(static_cast<double>(r.impact_steps) * dt, 6e-5 + dt * (1 + 1e-9));
  EXPECT_DOUBLE_EQ(r.matched_window_s, 6e-5);
  ASSERT_GE(r.t_s.back(), 6e-5 * (1 - 1e-9));
  const double want = (interpolate(r.t_s, r.tip_z_m, 6e-5) - r.tip_z_m.front()) / 6e-5;
  EXPECT_DOUBLE_EQ(r.vjet_matched_m_per_s, want);
  EXPECT_NE(r.vjet_matched_m_per_s, r.vjet_m_per_s);  // the 20 us window is another number
  // the cost estimate of the impact stage is the stage's own step count
  const auto cost = jet_cost_estimate(c);
  ASSERT_EQ(cost.size(), 5u);
  EXPECT_EQ(cost.back().stage, "impact");
  EXPECT_DOUBLE_EQ(cost.back().steps_min, static_cast<double>(r.impact_steps));
  EXPECT_DOUBLE_EQ(cost.back().particle_steps_max, static_cast<double>(r.impact_steps) * 200);
  EXPECT_DOUBLE_EQ(cost.back().dt_s, dt);
  // the settle stage ended by its criterion or limit within the estimated range
  EXPECT_LE(cost.front().steps_min, static_cast<double>(r.stages[0].steps));
  EXPECT_GE(cost.front().steps_max, static_cast<double>(r.stages[0].steps));
  // the tip history: t U0 / R_T and the tip's velocity / U0 beside the trajectory
  std::ifstream f(out / "tip_trajectory.csv");
  std::string line;
  std::getline(f, line);
  std::getline(f, line);
  EXPECT_EQ(line,
            "t_s,z_tip_m,axial_max_vz_m_per_s,t_U0_over_R,tip_velocity_tube_frame_over_U0,"
            "vjet_to_t_over_U0");
  std::size_t rows = 0;
  double last_tau = -1;
  while (std::getline(f, line)) {
    double t = 0, z = 0, vmax = 0, tau = 0, v = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &z, &vmax, &tau, &v), 5) << line;
    EXPECT_NEAR(tau, t * c.U0_m_per_s / (0.5 * c.tube_diameter_m), 1e-9 * (1 + tau));
    EXPECT_NEAR(v, r.tip_vz_m_per_s[rows] / c.U0_m_per_s, 1e-9);
    EXPECT_TRUE(std::isfinite(v));
    last_tau = tau;
    ++rows;
  }
  EXPECT_EQ(rows, r.t_s.size());
  EXPECT_NEAR(last_tau, r.t_s.back() * c.U0_m_per_s / (0.5 * c.tube_diameter_m), 1e-6);
  // the prepared bed's checkpoint under the exported name
  EXPECT_TRUE(fs::exists(prepared_checkpoint(out)));
  EXPECT_EQ(prepared_checkpoint(out), r.stages[3].checkpoint);
}

// The open top: a lattice fill taller than the tube settles (a sleeve holds it), the rim then
// ends the tube, and the grains thrown above it fly free: none is lost before the window ends.
TEST(JetProtocol, OpenTopLetsGrainsFlyAboveTheRimAndAcceptsATallFill) {
  JetConfig c = tiny();
  c.meniscus = "flat";
  c.tube_length_m = 5.2 * c.diameter_m;  // the lattice stands 5.8 d tall, the bed settles to ~4 d
  c.settle_min_time_s = 6e-3;            // long enough for the square lattice to collapse
  c.settle_max_time_s = 1e-2;
  c.measurement_time_s = 3e-4;
  c.vjet_window_s = 3e-4;
  match_window_to_measurement(c);
  // the premise: the initial lattice stands above the rim
  const double jit = c.lattice_jitter_d * c.diameter_m, r0 = 0.5 * c.diameter_m;
  const LatticeFill fill =
      lattice_fill(c.n_particles, 0.5 * c.tube_diameter_m - r0 - jit - 1e-3 * r0,
                   c.lattice_spacing_d * c.diameter_m, jit, r0 + jit + 1e-3 * r0, c.seed);
  ASSERT_GT(fill.top_centre_m, c.tube_length_m);
  JetProtocol p(c, scratch("open_top"));
  const JetResults r = p.run();
  const System& s = p.system();
  double zmax = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (!s.p.lost[i]) zmax = std::max(zmax, s.p.x_m[i].z);
  EXPECT_EQ(r.lost, 0);
  EXPECT_GT(zmax, c.tube_length_m + c.diameter_m) << "no grain flew above the rim";
}

// A fill that cannot settle below the rim even at random close packing is refused at once.
TEST(JetProtocol, FillThatCannotFitBelowTheRimIsRefused) {
  JetConfig c = tiny();
  c.tube_length_m = 0.9 * densest_bed_height_m(c.n_particles, c.diameter_m, c.tube_diameter_m);
  JetProtocol p(c, scratch("too_tall"));
  try {
    p.run();
    FAIL() << "not refused";
  } catch (const fj::RunRefused& e) {
    EXPECT_NE(std::string(e.what()).find("granular_jet.tube_length_m"), std::string::npos)
        << e.what();
  }
}

namespace {
/// 600 grains settled in a tube 10 d across, flat surface (the fill protocol's tests).
JetConfig flat_bed_of_600() {
  JetConfig c = tiny();
  c.n_particles = 600;
  c.tube_diameter_m = 10 * c.diameter_m;
  c.meniscus = "flat";
  c.settle_min_time_s = 4e-3;
  c.settle_max_time_s = 6e-3;
  return c;
}
}  // namespace

// The fill protocol's friction sets the packing (granular_jet.settle_friction): frictionless
// grains settle towards random close packing, rough ones towards random loose packing (about
// 0.64 against 0.55 in bulk; Silbert, Phys. Rev. E 2010; Song, Wang & Makse, Nature 2008). The
// impact then runs at the case's own friction.
TEST(JetProtocol, SettleFrictionSetsThePackingAndTheImpactKeepsTheCasesFriction) {
  JetConfig c = flat_bed_of_600();
  double phi[2] = {0, 0};
  const double mu[2] = {0.0, 1.0};
  for (int k = 0; k < 2; ++k) {
    JetConfig s = c;
    s.settle_friction = mu[k];
    JetProtocol p(s, scratch("settle_friction_" + std::to_string(k)));
    const JetResults r = p.run();
    phi[k] = r.packing_fraction_global;
    EXPECT_EQ(p.system().materials[0].friction, c.material.friction) << "settle friction " << mu[k];
  }
  std::printf("global packing fraction: frictionless settle %.4f, settle friction 1: %.4f\n",
              phi[0], phi[1]);
  EXPECT_GT(phi[0] - phi[1], 0.02);
}

// The hand-over from the settling modulus: at once, the soft bed's overlaps spring apart and the
// whole bed bounces, so the relax stage waits for it; through intermediate moduli
// (granular_jet.handover_stages) the overlaps relax as the bed stiffens and relax ends at once.
TEST(JetProtocol, HandOverInStagesSparesTheRelaxStageTheBedsBounce) {
  JetConfig c = flat_bed_of_600();
  c.relax_rms_speed_over_U0 = 0.005;
  c.relax_min_time_s = 1e-5;
  c.relax_max_time_s = 2e-2;
  std::int64_t relax_steps[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    JetConfig s = c;
    s.handover_stages = k == 0 ? 1 : 10;
    s.handover_stage_time_s = 2e-4;
    JetProtocol p(s, scratch("handover_" + std::to_string(k)));
    p.on_stage = [&](const std::string& name, const System& sys) {
      if (name == "settle") {
        EXPECT_EQ(sys.materials[0].youngs_modulus_Pa, c.material.youngs_modulus_Pa);
      }
    };
    const JetResults r = p.run();
    for (const auto& st : r.stages)
      if (st.name == "relax") {
        relax_steps[k] = st.steps;
        EXPECT_EQ(st.ended_by, "criterion") << "hand-over in " << s.handover_stages;
      }
  }
  std::printf("relax steps: hand-over at once %lld, in 10 stages %lld\n",
              static_cast<long long>(relax_steps[0]), static_cast<long long>(relax_steps[1]));
  EXPECT_LT(3 * relax_steps[1], relax_steps[0]);
}
