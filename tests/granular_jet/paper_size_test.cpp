// Comparison of the granular jet protocol with the LIGGGHTS baseline at the paper's size (label
// validation+anchor, outside the default suite; FOCUSJET_DEM_BASELINE names the baseline folder,
// tests/support/dem_baseline.hpp): Kobayashi, Pradipto & Tagawa, "Granular focused jet" (Eq. 2,
// Figs. 3 and 8), on the committed cases cases/granular/jet_N{10000,20000,35000}_H30.toml started
// from the baseline's settled packings (data/settled_N*.data.gz, in the 6.533 mm tube of the
// circumscribed cylinder 0.90109 mm of its 64-gon mesh), hemispherical crater of 0.98 R_T carved
// and held by the cap for 4000 steps, tube frame, H = 30 mm, so U0 = 0.767 m/s is the same for
// every N. Run it with `FOCUSJET_DEM_BASELINE=/path/to/dem-baseline ctest --preset anchor`.
//
// What it asserts and what it only documents (docs/granular_jet.md, "Verification" and "Results"):
//  * asserted, because the physics gives it: every bed is settled (core packing fraction of the
//    baseline, 0.568-0.575), the stress wave reaches the meniscus within the first 10 % of the
//    window, I_m/I_b < 2 for the impulse over the front's passage (2 is the lossless value: the
//    grains stop at the bottom, dv = U0, and reverse at the free surface, dv = 2 U0) and < 1 for
//    the older impulse to the arrival at the meniscus (Fig. 8), and the tip rises relative to the
//    tube over the window (V_jet > 0); at N = 20000 the curved surface's tip rises faster than the
//    flat surface's over the same windows (the focusing the paper reports).
//  * asserted, because the paper reports it and the measurement shows it: V_jet/U0 over the 1 ms
//    and 3 ms windows falls from N = 10000 to 20000 to 35000 at fixed U0 (Fig. 3), and so does
//    I_m/I_b over the front's passage (Fig. 8; 0.875 / 0.592 / 0.506). Measured (one thread):
//    1.030 / 0.661 / 0.541 over 1 ms and 0.980 / 0.663 / 0.639 over 3 ms; the 3 ms fall from 20k
//    to 35k is small (0.024 U0).
//  * documented only (printed): V_jet/U0 in both frames, the late slopes, I_m/I_b to the arrival
//    (0.093 / 0.237 / 0.131 at 0.1 us sampling: not monotonic), the contact angle, the wave speed,
//    the grains that left the open tube top (the 35k jet reaches the top of the 6.53 mm tube within
//    3 ms) and the wall time per run. The paper's V_jet/U0 ~ 2 relative to the tube is not reached
//    (1.0 at 10k; 2.0 in the pre-impact frame), so nothing is asserted about the magnitude.
//
// Cost: ~5e9 particle-steps (10-40 min on one core, depending on the engine and the load). Fails,
// saying what to set, when FOCUSJET_DEM_BASELINE is unset or lacks a packing.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "common/schema.hpp"
#include "granular/protocol/jet.hpp"
#include "granular/protocol/observables.hpp"
#include "tests/support/dem_baseline.hpp"

using namespace fj::granular;
using namespace fj::granular::protocol;
namespace fs = std::filesystem;

namespace {

fs::path case_file(int n) {
  return fs::path(FOCUSJET_SOURCE_DIR) / "cases" / "granular" /
         ("jet_N" + std::to_string(n) + "_H30.toml");
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(FOCUSJET_BINARY_DIR) / "test-scratch" / "granular_jet_paper" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string packing_name(int n) {
  return "data/settled_N" + std::to_string(n) + ".data.gz";
}

/// The committed paper-size case for N grains (3 ms window) from the baseline's packing, with
/// overrides.
JetConfig paper_case(const fs::path& baseline, int n, std::vector<std::string> sets = {}) {
  sets.push_back("granular_jet.packing_file=" + (baseline / packing_name(n)).string());
  sets.push_back("granular_jet.tube_diameter_m=0.90109e-3");
  sets.push_back("granular_jet.tube_length_m=6.533e-3");
  const fj::Case c = fj::load_case(case_file(n), sets, fj::registry().schema());
  JetConfig j = jet_config_from(c);
  j.snapshot_interval_s = 0;
  j.slice_times_s.clear();
  return j;
}

struct Measured {
  JetResults r;
  double U0 = 0, v1 = 0, v3 = 0, slope1 = 0, slope3 = 0, wall_s = 0;
};

Measured run(JetConfig c, const std::string& name) {
  Measured m;
  m.U0 = c.U0_m_per_s;
  const auto w0 = std::chrono::steady_clock::now();
  JetProtocol p(c, scratch(name));
  m.r = p.run();
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const auto& t = m.r.t_s;
  const auto& z = m.r.tip_z_m;
  m.v1 = vjet_displacement(t, z, 0, 1e-3) / m.U0;
  m.v3 = vjet_displacement(t, z, 0, 3e-3) / m.U0;
  m.slope1 = slope_fit(t, z, 0.5e-3, 1e-3) / m.U0;
  m.slope3 = slope_fit(t, z, 1.5e-3, 3e-3) / m.U0;
  std::printf(
      "%s: N %zu (carved %zu), phi %.4f, contact angle %.1f deg, V_jet/U0 (tube) 1 ms %.3f, 3 ms "
      "%.3f (pre-impact frame %.3f / %.3f), late slope 0.5-1 ms %.3f, 1.5-3 ms %.3f, fastest "
      "axial grain at the end %.3f U0, bed mean %.3f U0, I_m/I_b %.4f (to the arrival %.4f), "
      "arrival %.2e s, wave %.1f m/s, lost %lld, %.0f s wall\n",
      name.c_str(), m.r.n_particles, m.r.carved, m.r.packing_fraction,
      m.r.meniscus.contact_angle_deg, m.v1, m.v3, 1 + m.v1, 1 + m.v3, m.slope1, m.slope3,
      m.r.tip_vz_max_m_per_s.back() / m.U0, m.r.bed_mean_vz_end_m_per_s / m.U0, m.r.impulse_ratio,
      m.r.impulse_ratio_to_arrival, m.r.t_arrival_s, m.r.wave_speed_m_per_s,
      static_cast<long long>(m.r.lost), m.wall_s);
  return m;
}

/// What every paper-size run must satisfy.
void expect_sound(const Measured& m, double window_s) {
  EXPECT_NEAR(m.r.packing_fraction, 0.572, 0.01);  // the baseline's core 0.568-0.575
  EXPECT_LT(m.r.t_arrival_s, 0.1 * window_s);
  EXPECT_GT(m.r.impulse_ratio, 0.0);
  EXPECT_LT(m.r.impulse_ratio, 2.0);  // the lossless bound of the front's impulse (see above)
  EXPECT_GT(m.r.impulse_ratio_to_arrival, 0.0);
  EXPECT_LT(m.r.impulse_ratio_to_arrival, 1.0);
  EXPECT_GT(m.v3, 0.0);  // the tip has risen above its pre-impact height within 3 ms
}

}  // namespace

// One test (one ctest entry, one process) for the four runs, so the 20k curved run serves both
// the N trend and the curved-flat contrast.
TEST(JetPaperSize, VjetFallsWithNAndCurvedBeatsFlat) {
  const fs::path base =
      fj::test::dem_baseline({packing_name(10000), packing_name(20000), packing_name(35000)});
  if (base.empty()) return;
  std::vector<Measured> m;
  for (int n : {10000, 20000, 35000})
    m.push_back(run(paper_case(base, n), "curved_N" + std::to_string(n)));
  JetConfig fc = paper_case(base, 20000, {"granular.meniscus=flat"});
  fc.from_checkpoint = m[1].r.stages[0].checkpoint.string();  // the same loaded packing
  const Measured f = run(fc, "flat_N20000");
  for (const auto& x : m) expect_sound(x, 3e-3);
  expect_sound(f, 3e-3);
  // at fixed U0 the tip rises more slowly relative to the tube the deeper the bed (Fig. 3)
  for (std::size_t k = 1; k < m.size(); ++k) {
    EXPECT_LT(m[k].v1, m[k - 1].v1)
        << "V_jet/U0 over 1 ms did not fall from N = " << m[k - 1].r.n_particles << " to "
        << m[k].r.n_particles;
    EXPECT_LT(m[k].v3, m[k - 1].v3)
        << "V_jet/U0 over 3 ms did not fall from N = " << m[k - 1].r.n_particles << " to "
        << m[k].r.n_particles;
    // the front's impulse reaching the meniscus falls with L_G (Fig. 8)
    EXPECT_LT(m[k].r.impulse_ratio, m[k - 1].r.impulse_ratio)
        << "I_m/I_b did not fall from N = " << m[k - 1].r.n_particles << " to "
        << m[k].r.n_particles;
  }
  // focusing at 20k: the flat settled surface (angle near 90 deg) jets more slowly
  EXPECT_GT(f.r.meniscus.contact_angle_deg, 70.0);
  EXPECT_GT(m[1].v1, f.v1);
  EXPECT_GT(m[1].v3, f.v3);
}
