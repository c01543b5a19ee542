// Validation of the granular jet protocol on small settled beds (the paper's trends, Kobayashi,
// Pradipto & Tagawa, "Granular focused jet"): a concave meniscus focuses the jet (V_jet/U0 clearly
// above the flat surface's); I_m/I_b falling with the bed height L_G (Fig. 8), below 2 for the
// impulse over the front's passage (|F| is the net contact force on a grain, so its impulse is the
// grain's momentum change: a lossless bed stops at the rigid bottom, dv = U0, and the reflection
// at the free surface doubles the particle velocity there, dv = 2 U0, so I_m/I_b = 2 without
// dissipation) and below 1 for the older impulse to the arrival at the meniscus.
//
// Beds: prepared by the protocol as cases/granular/jet_cut16d.toml (20 d tube, 45 um): a jittered
// lattice fill of N grains poured soft (E = 5 MPa during the settle), so a bed of any L_G needs
// only its grain count (N = 5145 is a 16 d bed at packing fraction 0.57). The window (0.4 ms) is
// many stress-wave transit times (measured wave speed ~50-60 m/s: ~12 us through a 16 d bed), so
// the wave has reached the meniscus and the tip has reached its rise speed. The numbers are
// printed for docs/granular_jet.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "common/registry.hpp"
#include "common/schema.hpp"
#include "granular/protocol/jet.hpp"

using namespace fj::granular;
using namespace fj::granular::protocol;
namespace fs = std::filesystem;

namespace {

const fs::path kCase = fs::path(FOCUSJET_SOURCE_DIR) / "cases" / "granular" / "jet_cut16d.toml";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(FOCUSJET_BINARY_DIR) / "test-scratch" / "granular_jet_val" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// The bed of cases/granular/jet_cut16d.toml with n grains (fill and soft settle), H = 30 mm.
JetConfig own_bed(int n) {
  JetConfig c = jet_config_from(fj::load_case(kCase, {}, fj::registry().schema()));
  c.n_particles = n;
  c.snapshot_interval_s = 0;
  c.slice_times_s.clear();
  return c;
}

JetResults run(JetConfig c, const std::string& name) {
  JetProtocol p(std::move(c), scratch(name));
  return p.run();
}

}  // namespace

TEST(JetValidation, ConcaveMeniscusJetsFasterThanFlat) {
  JetConfig c = own_bed(5145);
  c.meniscus = "hemisphere";
  c.crater_contact_angle_deg = 30;  // the paper's meniscus: meets the wall at ~30 deg
  const JetResults h = run(c, "curved");
  JetConfig f = c;
  f.meniscus = "flat";
  f.from_checkpoint = h.stages[0].checkpoint.string();  // the same settled bed
  const JetResults fl = run(f, "flat");
  const double U0 = c.U0_m_per_s;
  std::printf(
      "L_G 16 d (N %zu/%zu): V_jet/U0 curved %.3f flat %.3f (window %.1e s; pre-impact frame "
      "%.3f / %.3f); bed mean v_z at the end %.3f / %.3f U0; contact angle %.1f / %.1f deg; "
      "wave speed %.1f / %.1f m/s (chain estimate %.1f), arrival %.2e / %.2e s; phi %.3f\n",
      h.n_particles, fl.n_particles, h.vjet_m_per_s / U0, fl.vjet_m_per_s / U0, c.vjet_window_s,
      1 + h.vjet_m_per_s / U0, 1 + fl.vjet_m_per_s / U0, h.bed_mean_vz_end_m_per_s / U0,
      fl.bed_mean_vz_end_m_per_s / U0, h.meniscus.contact_angle_deg, fl.meniscus.contact_angle_deg,
      h.wave_speed_m_per_s, fl.wave_speed_m_per_s, h.wave_speed_estimate_m_per_s, h.t_arrival_s,
      fl.t_arrival_s, fl.packing_fraction);
  // the prepared surfaces: the crater meets the wall near its imposed 30 deg, the settled bed is
  // flat (90 deg for a smooth plane; a rough surface of 20 d scatters by ~10 deg)
  EXPECT_NEAR(h.meniscus.contact_angle_deg, 30.0, 10.0);
  EXPECT_GT(fl.meniscus.contact_angle_deg, 70.0);
  // a settled bed (the baseline's core packing fraction 0.568-0.572)
  EXPECT_NEAR(fl.packing_fraction, 0.57, 0.02);
  // the stress wave crossed the bed early in the window: V_jet measures the developed jet
  EXPECT_LT(h.t_arrival_s, 0.1 * c.vjet_window_s);
  EXPECT_LT(fl.t_arrival_s, 0.1 * c.vjet_window_s);
  // its speed is of the order of the Hertzian-chain estimate (a 3D packing is slower)
  EXPECT_GT(fl.wave_speed_m_per_s, 0.3 * fl.wave_speed_estimate_m_per_s);
  EXPECT_LT(fl.wave_speed_m_per_s, 1.5 * fl.wave_speed_estimate_m_per_s);
  // focusing: the curved surface's tip rises clearly faster than the flat surface's, and faster
  // than its own bed (the flat tip rises with the rebounding bed plus the top layer's spall)
  EXPECT_GT(h.vjet_m_per_s / U0, fl.vjet_m_per_s / U0 + 0.05);
  EXPECT_GT((h.vjet_m_per_s - h.bed_mean_vz_end_m_per_s) / U0,
            (fl.vjet_m_per_s - fl.bed_mean_vz_end_m_per_s) / U0 + 0.05);
  EXPECT_EQ(h.lost, 0);
  EXPECT_EQ(fl.lost, 0);
}

TEST(JetValidation, ImpulseRatioBelowTheLosslessBoundAndFallingWithFillHeight) {
  // flat beds of 2572, 5145 and 10000 grains, each filled and settled (10.3, 15.9, 30.5 d);
  // the front reaches the surface within 25 us even at 31 d and the impulse window is 20 us, so
  // 0.1 ms suffice. The older impulse to the arrival at the meniscus is only checked to lie in
  // (0, 1): its trend with L_G is a sampling artefact (falling at 2 us samples, 0.024 / 0.019 /
  // 0.012; rising at 0.1 us, 0.037 / 0.072 / 0.096; docs/granular_jet.md, "Impulse")
  std::vector<double> LG, ratio, ratio_old;
  for (int n : {2572, 5145, 10000}) {
    JetConfig c = own_bed(n);
    c.meniscus = "flat";
    c.relax_min_time_s = c.relax_max_time_s = 5e-5;
    c.measurement_time_s = c.vjet_window_s = 1e-4;
    c.write_checkpoints = false;
    const JetResults r = run(c, "flat_N" + std::to_string(n));
    std::printf(
        "flat bed L_G %.3e m (%.1f d, N %zu): I_m/I_b %.4f over the front's passage (%.0f us), "
        "%.4f to the arrival at the meniscus; arrival %.2e s, wave %.1f m/s\n",
        r.fill_height_m, r.fill_height_m / c.diameter_m, r.n_particles, r.impulse_ratio,
        c.impulse_window_s * 1e6, r.impulse_ratio_to_arrival, r.t_arrival_s, r.wave_speed_m_per_s);
    LG.push_back(r.fill_height_m);
    ratio.push_back(r.impulse_ratio);
    ratio_old.push_back(r.impulse_ratio_to_arrival);
  }
  for (std::size_t k = 0; k < LG.size(); ++k) {
    EXPECT_GT(ratio[k], 0.0);
    EXPECT_LT(ratio[k], 2.0);  // the lossless bound (see the header comment)
    EXPECT_GT(ratio_old[k], 0.0);
    EXPECT_LT(ratio_old[k], 1.0);
    if (k > 0) {
      EXPECT_GT(LG[k], 1.5 * LG[k - 1]);
      EXPECT_LT(ratio[k], ratio[k - 1])
          << "I_m/I_b did not fall from L_G " << LG[k - 1] << " to " << LG[k];
    }
  }
}
