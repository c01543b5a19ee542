// Golden trajectory hashes of the granular jet protocol: a small run through every stage (fill and
// soft settle, carved crater held by the cap, relax, withdraw, impact in the tube frame; and a
// pressed cap that jams, then the stop in the lab frame with the velocities reset) hashed at 1 and
// 2 threads. The constants were recorded once; the protocol's code may be reorganised only if the
// trajectories stay bitwise the same (a change of the physics or of the engine's arithmetic must
// record new constants, saying why, in its commit).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "granular/protocol/jet.hpp"

using namespace fj::granular;
using namespace fj::granular::protocol;
namespace fs = std::filesystem;

namespace {

/// FNV-1a over raw bytes.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 1099511628211ull;
    }
  }
  void d(double x) { bytes(&x, sizeof x); }
  void i(std::int64_t x) { bytes(&x, sizeof x); }
  void v(const Vec3& x) {
    d(x.x);
    d(x.y);
    d(x.z);
  }
  void s(const std::string& x) { bytes(x.data(), x.size()); }
  void series(const std::vector<double>& y) {
    i(static_cast<std::int64_t>(y.size()));
    for (double x : y) d(x);
  }
};

/// The final state (grains by id: position, velocity, spin; the clock) and every series and
/// number of the results.
std::uint64_t hash_run(const System& s, const JetResults& r) {
  Hash h;
  std::vector<std::size_t> ord(s.p.size());
  for (std::size_t i = 0; i < ord.size(); ++i) ord[i] = i;
  std::sort(ord.begin(), ord.end(), [&](auto a, auto b) { return s.p.id[a] < s.p.id[b]; });
  for (auto i : ord) {
    h.i(static_cast<std::int64_t>(s.p.id[i]));
    h.i(s.p.lost[i]);
    h.v(s.p.x_m[i]);
    h.v(s.p.v_m_per_s[i]);
    h.v(s.p.w_rad_s[i]);
  }
  h.i(s.steps());
  h.d(s.t_s);
  h.series(r.t_s);
  h.series(r.tip_z_m);
  h.series(r.tip_vz_m_per_s);
  h.series(r.tip_vz_max_m_per_s);
  for (const auto& f : r.slab_force_N) h.series(f);
  for (const auto& dd : r.dissipated) h.d(dd.total());
  h.series(r.slab_arrival_s);
  h.series(r.impulse_N_s);
  for (double x : {r.vjet_m_per_s, r.vjet_matched_m_per_s, r.t_arrival_s, r.impulse_ratio,
                   r.energy_balance_residual, r.packing_fraction, r.surface_axis_m,
                   r.prestop_rms_speed_m_per_s, r.bed_mean_vz_end_m_per_s})
    h.d(x);
  h.i(static_cast<std::int64_t>(r.carved));
  h.i(r.lost);
  for (const auto& st : r.stages) {
    h.s(st.name);
    h.s(st.ended_by);
    h.i(st.steps);
    h.d(st.time_s);
  }
  return h.h;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(FOCUSJET_BINARY_DIR) / "test-scratch" / "granular_jet_golden" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// cases/granular/jet_ci.toml shrunk to 1400 grains (above the engine's 1024-grain threshold for
/// threads) and a short schedule; every stage does something.
JetConfig carved_withdrawn() {
  JetConfig c;
  c.n_particles = 1400;
  c.tube_diameter_m = 10 * 45e-6;
  c.settle_youngs_modulus_Pa = 1e6;
  c.settle_rms_speed_m_per_s = 5e-3;
  c.settle_min_time_s = 1e-3;
  c.settle_max_time_s = 2e-3;
  c.cap_release = "withdraw";
  c.withdraw_speed_m_per_s = 2.0;
  c.stabilise_time_s = 1e-5;
  c.relax_min_time_s = 2e-5;
  c.relax_max_time_s = 4e-5;
  c.measurement_time_s = 4e-5;
  c.vjet_window_s = 4e-5;
  c.paper_window_s = 4e-5 * c.paper_tube_diameter_m / c.tube_diameter_m;
  c.sample_interval_s = 5e-6;
  c.early_sample_interval_s = 5e-7;
  c.early_sampling_time_s = 1e-5;
  c.check_every_steps = 50;
  return c;
}

/// 300 grains: the pressed cap jams and the crater is carved; the stop in the lab frame with the
/// preparation's motion reset.
JetConfig pressed_lab() {
  JetConfig c = carved_withdrawn();
  c.n_particles = 300;
  c.tube_diameter_m = 8 * 45e-6;
  c.meniscus_method = "press";
  c.press_speed_m_per_s = 1.0;
  c.cap_release = "at_impact";
  c.frame = "lab";
  c.reset_velocities_at_stop = true;
  c.paper_window_s = 4e-5 * c.paper_tube_diameter_m / c.tube_diameter_m;
  return c;
}

std::uint64_t run_hash(const JetConfig& c, int threads, const std::string& name,
                       std::size_t* grains = nullptr) {
  const int nmax = omp_get_max_threads();
  omp_set_num_threads(threads);
  JetProtocol p(c, scratch(name + "_t" + std::to_string(threads)));
  const JetResults r = p.run();
  omp_set_num_threads(nmax);
  if (grains) *grains = r.n_particles;
  const std::uint64_t h = hash_run(p.system(), r);
  std::printf("golden %s at %d thread(s): 0x%016llx\n", name.c_str(), threads,
              static_cast<unsigned long long>(h));
  return h;
}

}  // namespace

TEST(JetGolden, CarvedWithdrawnTubeFrameAtOneAndTwoThreads) {
  std::size_t grains = 0;
  EXPECT_EQ(run_hash(carved_withdrawn(), 1, "carved"), 0xe190845ffaa0cdcfull);
  EXPECT_EQ(run_hash(carved_withdrawn(), 2, "carved", &grains), 0xe190845ffaa0cdcfull);
  EXPECT_GE(grains, System::kMinParallel);  // the impact itself runs on the threads
}

TEST(JetGolden, PressedCapLabFrame) {
  EXPECT_EQ(run_hash(pressed_lab(), 1, "pressed_lab"), 0x19b6ace235a4f046ull);
}
