// Validation of the cavitating jet against the paper (Kobayashi, Pradipto &
// Tagawa): the paper's tube (14.2 mm) and oil (KF-96L-10cs at the paper's 0.82 g/cm^3) dropped from
// H = 110 and 150 mm; V_jet/U0 with the compressible bottom history (the tube's own impact, 1-D
// column with separation, cavity piston; cases/liquid/jet_cavitation.toml) against the
// incompressible impulsive stop, for L_G up to 100 mm, and the cavitation number
// Ca = (p_r - p_v)/(rho a L_G) (Pan et al. 2017, PNAS 114) with a = U0/tau.
//
// Impact duration: the tube's own impact (the Hertz contact of the hemispherical glass bottom on
// the steel floor in series with the bottom shell's stiffness, Reissner 1946, driving the tube
// coupled to the liquid column; liquid/cavitation/tube_impact.hpp), from material data, not
// fitted: ~110-135 us. With it Ca < 1 at every fill of the paper grid, so "Ca crosses 1 between 50
// and 80 mm" cannot hold; the paper's crossing near 60 mm at H = 110 mm would need tau ~ 0.71 ms.
// What is asserted (docs/cavitation.md, "The paper grid"):
// * (test_validation_ca.cpp, default suite) Ca is below 1 at every fill with either impact model;
// * the coupled runs reach the measurement time or stop with a documented reason, never a NaN;
// * V_jet/U0 with cavitation (over the window the run reached; the impulsive run over the same
//   window) is within 5 % of the incompressible value at L_G = 25 mm, and clearly
//   above it (more than 5 %) at L_G >= 80 mm, where the runs give a value (the thresholds of
//   the paper's picture);
// * the excess grows with L_G (Ca falls);
// * the same with the standard PDMS density 0.935 g/cm^3 at H = 110 mm (the paper lists 0.82).
// The measured table is printed. Slow (minutes per run).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "liquid/cavitation/check.hpp"

namespace {

fj::Case jet_case(double H, double L, double rho, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"scene.drop_height_m=" + std::to_string(H),
                                   "scene.fill_height_m=" + std::to_string(L),
                                   "liquid.density_kg_per_m3=" + std::to_string(rho)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return fj::load_case(
      std::filesystem::path(FOCUSJET_SOURCE_DIR) / "cases/liquid/jet_cavitation.toml", sets,
      fj::registry().schema());
}

struct Coupled {
  double ca = 0, tau = 0, v_cav = 0, v_inc = 0, t_end = 0;
  bool reached = false;
  std::string stop;
};

Coupled run_coupled(double H, double L, double rho) {
  const fj::Case c = jet_case(H, L, rho);
  const fj::Runner* r = fj::registry().find("liquid.jet");
  EXPECT_NE(r, nullptr);
  if (!r) return {};
  if (r->validate) r->validate(c);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fj_cav_validation_" + std::to_string(static_cast<int>(H * 1e3)) + "_" +
                    std::to_string(static_cast<int>(L * 1e3)));
  std::filesystem::create_directories(dir);
  fj::RunContext ctx(c, dir, 1, true);
  try {
    r->run(ctx);
  } catch (const fj::RunIncomplete&) {  // an early stop: its summary has the window reached
  }
  const auto& j = ctx.summary.json();
  Coupled o;
  const fj::liquid::cavitation::CavitationCheck k = fj::liquid::cavitation::cavitation_check(c);
  o.ca = k.cavitation_number;
  o.tau = k.impact_duration_s;
  o.v_cav = j.at("vjet_over_U0").get<double>();
  // A run that stopped early is compared with the impulsive run over the same window.
  o.v_inc = j.contains("vjet_over_U0_incompressible_same_window")
                ? j.at("vjet_over_U0_incompressible_same_window").get<double>()
                : j.at("vjet_over_U0_incompressible").get<double>();
  o.t_end = j.at("t_end_s").get<double>();
  o.reached = j.at("reached_measurement_time").get<bool>();
  o.stop = j.at("stop_reason").get<std::string>();
  std::printf(
      "H = %3.0f mm, L_G = %3.0f mm, rho = %.0f: tau = %.1f us, Ca = %.3f, V_jet/U0 cavitation = "
      "%.4f (to %.2f ms, %s), incompressible = %.4f, ratio = %.3f\n",
      H * 1e3, L * 1e3, rho, o.tau * 1e6, o.ca, o.v_cav, o.t_end * 1e3, o.stop.c_str(), o.v_inc,
      o.v_cav / o.v_inc);
  EXPECT_TRUE(std::isfinite(o.v_cav) && std::isfinite(o.v_inc));
  EXPECT_TRUE(o.reached || o.stop.rfind("pinch_off", 0) == 0 ||
              o.stop.rfind("lost_mesh_quality", 0) == 0)
      << o.stop;
  std::filesystem::remove_all(dir);
  return o;
}

}  // namespace

/// V_jet/U0 with cavitation against the incompressible value at L_G = 25, 50, 80, 100 mm.
void fill_sweep(double H, double rho) {
  std::vector<Coupled> v;
  const std::vector<double> fills = {0.025, 0.05, 0.08, 0.1};
  for (double L : fills) v.push_back(run_coupled(H, L, rho));
  EXPECT_LT(std::abs(v[0].v_cav / v[0].v_inc - 1), 0.05) << "L_G = 25 mm, H = " << H;
  for (std::size_t i = 2; i < v.size(); ++i)
    EXPECT_GT(v[i].v_cav / v[i].v_inc, 1.05) << "L_G = " << fills[i] << ", H = " << H;
  for (std::size_t i = 1; i < v.size(); ++i)
    EXPECT_GT(v[i].v_cav / v[i].v_inc, v[i - 1].v_cav / v[i - 1].v_inc)
        << "the excess grows with L_G, H = " << H;
}

TEST(CavitationValidation, H110JetFasterThanIncompressibleAsCaFalls) {
  fill_sweep(0.11, 820);
}

TEST(CavitationValidation, H150JetFasterThanIncompressibleAsCaFalls) {
  fill_sweep(0.15, 820);
}

/// The paper lists the oil at 0.82 g/cm^3; standard 10 cSt PDMS is ~0.935. Ca ~ 1/rho, so the
/// denser oil cavitates a little more readily; the conclusion (faster than incompressible at the
/// long fills) must not change.
TEST(CavitationValidation, H110DensityOfStandardPdms) {
  fill_sweep(0.11, 935);
}
