// Verification of the 1-D column (water hammer rho c U0, period 4 L / c, impedance of the bottom,
// column separation), the impact loadings (Hertz duration, pulse integrals) and the cavitation
// check (Ca, St with the Korteweg speed) against closed forms.
#include <gsl/gsl_sf_gamma.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "liquid/cavitation/acoustics.hpp"
#include "liquid/cavitation/check.hpp"
#include "liquid/cavitation/impact.hpp"
#include "liquid/cavitation/simulate.hpp"

using namespace fj::liquid::cavitation;

namespace {
const auto step = [](double t) { return t > 0 ? 1.0 : 0.0; };  // U0 = 1 m/s at contact
}

TEST(WaterHammer, RigidBottomAmplitudeAndPeriod) {
  ColumnParams p;
  p.length_m = 0.1;
  p.rho_kg_per_m3 = 1000;
  p.c_m_per_s = 1000;
  p.cells = 200;
  p.t_end_s = 3 * 4 * p.length_m / p.c_m_per_s;
  const ColumnResult r = simulate_column(p, step);
  const double ZU = p.rho_kg_per_m3 * p.c_m_per_s * 1.0;
  const double T = 4 * p.length_m / p.c_m_per_s;
  // p' at the bottom: +ZU0 for 0 < t < 2L/c, -ZU0 for 2L/c < t < 4L/c, periodic.
  std::vector<double> flips;
  for (std::size_t i = 1; i < r.t_s.size(); ++i) {
    const double dp = r.p_bottom_Pa[i] - p.p_ref_Pa;
    const double phase = std::fmod(r.t_s[i], T) / T;
    if (phase > 0.01 && phase < 0.49) {
      EXPECT_NEAR(dp, ZU, 1e-9 * ZU) << r.t_s[i];
    }
    if (phase > 0.51 && phase < 0.99) {
      EXPECT_NEAR(dp, -ZU, 1e-9 * ZU) << r.t_s[i];
    }
    const double dp0 = r.p_bottom_Pa[i - 1] - p.p_ref_Pa;
    if (dp0 > 0 && dp < 0) flips.push_back(r.t_s[i]);
  }
  ASSERT_GE(flips.size(), 3u);
  EXPECT_NEAR((flips.back() - flips.front()) / static_cast<double>(flips.size() - 1), T, 1e-9 * T);
  EXPECT_NEAR(r.peak_pressure_Pa, p.p_ref_Pa + ZU, 1e-9 * ZU);
  EXPECT_NEAR(r.min_pressure_Pa, p.p_ref_Pa - ZU, 1e-9 * ZU);
}

TEST(WaterHammer, ImpedanceOfTheBottomReducesTheRise) {
  ColumnParams p;
  p.length_m = 0.05;
  p.rho_kg_per_m3 = 820;
  p.c_m_per_s = 900;
  p.bottom_impedance = 1.2e7;
  p.t_end_s = 1.5 * p.length_m / p.c_m_per_s;
  const ColumnResult r = simulate_column(p, step);
  const double Z = p.rho_kg_per_m3 * p.c_m_per_s;
  EXPECT_NEAR(r.p_bottom_Pa.back() - p.p_ref_Pa, Z / (1 + Z / p.bottom_impedance), 1e-6);
}

TEST(WaterHammer, ColumnSeparatesAtVapourPressureAndRejoinsWithASecondPulse) {
  ColumnParams p;
  p.length_m = 0.06;
  p.rho_kg_per_m3 = 820;
  p.c_m_per_s = 900;
  p.p_cav_Pa = 100;
  p.t_end_s = 2e-3;
  const ColumnResult r = simulate_column(p, step);  // Z U0 = 7.4e5 Pa > p_ref: tension
  ASSERT_TRUE(r.separated);
  // The tension first reaches the bottom after 2 L / c.
  EXPECT_NEAR(r.first_separation_s, 2 * p.length_m / p.c_m_per_s, 1.01 * r.dt_s);
  double pmin = 1e300;
  for (double x : r.p_bottom_Pa) pmin = std::min(pmin, x);
  EXPECT_NEAR(pmin, p.p_cav_Pa, 1e-9);  // the bottom never goes below the threshold
  ASSERT_GT(r.first_rejoin_s, r.first_separation_s);
  EXPECT_GT(r.second_pulse_peak_Pa, p.p_ref_Pa);
  EXPECT_GT(r.max_cavity_thickness_m, 0.0);
}

TEST(Korteweg, ThinWallFormula) {
  const double c = 968, rho = 820, D = 14.2e-3, e = 1e-3, E = 63e9;
  const double K = rho * c * c;
  EXPECT_NEAR(korteweg_speed(c, rho, D, e, E), std::sqrt(K / rho / (1 + K * D / (E * e))), 1e-9);
  EXPECT_NEAR(korteweg_speed(c, rho, D, e, 1e30), c, 1e-9);
}

TEST(Impact, PulsesDeliverU0) {
  for (auto s : {PulseShape::HalfSine, PulseShape::Triangle, PulseShape::Rectangle}) {
    const ImpactLoading L = pulse_loading(s, 2e-4, 1.4, 0.1);
    EXPECT_NEAR(L.U0_m_per_s(), 1.5, 1e-12);
    EXPECT_NEAR(L.duration_s, 2e-4, 1e-15);
    EXPECT_NEAR(L.mean_acceleration_m_per_s2(), 1.5 / 2e-4, 1e-6);
  }
  const ImpactLoading h = pulse_loading(PulseShape::HalfSine, 2e-4, 1.5, 0.0);
  // The sampled pulse is rescaled by its trapezoid integral, error pi^2/(12 n^2) = 2.1e-7 (n =
  // 2000).
  EXPECT_NEAR(h.peak_acceleration_m_per_s2() / (std::numbers::pi * 1.5 / (2 * 2e-4)), 1.0, 3e-7);
  EXPECT_NEAR(h.velocity_change(1e-4), 0.75, 1e-6);  // symmetric pulse: half at mid-time
}

TEST(Impact, HertzDurationAndPeakForce) {
  HertzParams p;
  p.mass_kg = 0.022;
  p.radius_m = 8.1e-3;
  p.impact_speed_m_per_s = 1.469;
  const ImpactLoading L = hertz_loading(p);
  const double Es = hertz_effective_modulus(p.E1_Pa, p.nu1, p.E2_Pa, p.nu2);
  const double xm = std::pow(
      15 * p.mass_kg * std::pow(p.impact_speed_m_per_s, 2) / (16 * Es * std::sqrt(p.radius_m)),
      0.4);
  EXPECT_NEAR(hertz_max_overlap(p), xm, 1e-15);
  EXPECT_NEAR(L.duration_s / (2.9432 * xm / p.impact_speed_m_per_s), 1.0, 1e-4);
  EXPECT_NEAR(L.duration_s / hertz_duration(p), 1.0, 1e-5);
  EXPECT_NEAR(L.U0_m_per_s() / p.impact_speed_m_per_s, 1.0, 1e-5);  // elastic: U0 = v (e = 0 ...)
  const double Fmax = 4.0 / 3.0 * Es * std::sqrt(p.radius_m) * std::pow(xm, 1.5);
  EXPECT_NEAR(L.peak_acceleration_m_per_s2() / (0.5 * Fmax / p.mass_kg), 1.0, 1e-5);
  p.restitution = 0.5;
  EXPECT_NEAR(hertz_loading(p).U0_m_per_s() / (1.5 * p.impact_speed_m_per_s), 1.0, 1e-5);
}

TEST(Impact, TableFromFile) {
  const auto f = std::filesystem::temp_directory_path() / "fj_cav_table.csv";
  {
    std::ofstream o(f);
    o << "t_s,a_m_per_s2\n0,0\n1e-4,2e4\n2e-4,0\n";
  }
  const ImpactLoading L = table_loading(f);
  EXPECT_NEAR(L.U0_m_per_s(), 2.0, 1e-12);
  EXPECT_NEAR(L.duration_s, 2e-4, 1e-18);
  std::filesystem::remove(f);
}

namespace {
fj::Case paper_case(const std::vector<std::string>& sets) {
  const std::string toml = "[run]\nkind = \"liquid.cavitation\"\n";
  return fj::load_case_string(toml, "test.toml", sets, fj::registry().schema());
}
}  // namespace

TEST(CavitationCheck, NumbersFromTheirDefinitions) {
  const fj::Case c =
      paper_case({"scene.drop_height_m=0.11", "scene.fill_height_m=0.06", "impact.model=pulse",
                  "impact.duration_s=5e-4", "scene.rebound_velocity_m_per_s=0.2"});
  const CavitationCheck k = cavitation_check(c);
  const double U0 = std::sqrt(2 * 9.81 * 0.11) + 0.2, a = U0 / 5e-4;
  const double rho = 820, L = 0.06;
  EXPECT_NEAR(k.U0_m_per_s, U0, 1e-9);
  EXPECT_NEAR(k.impact_acceleration_m_per_s2, a, 1e-6 * a);
  EXPECT_NEAR(k.cavitation_number, (101325.0 - 100.0) / (rho * a * L), 1e-6);
  const double ce = korteweg_speed(968, rho, 14.2e-3, 1e-3, 63e9);
  EXPECT_NEAR(k.strouhal_number, L / (ce * 5e-4), 1e-9);
  EXPECT_EQ(k.cavitation_expected, k.cavitation_number < 1);
  // The physics line leaves the bubble model out when Ca >= 1.
  const fj::Case soft =
      paper_case({"scene.fill_height_m=0.01", "impact.model=pulse", "impact.duration_s=5e-3"});
  const auto items = cavitation_physics(soft);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_FALSE(cavitation_check(soft).cavitation_expected);
  EXPECT_FALSE(items[1].included);
  EXPECT_NE(items[1].why.find("left out"), std::string::npos);
}

TEST(CavitationCheck, ConflictingReboundIsACaseError) {
  EXPECT_THROW(cavitation_check(paper_case(
                   {"impact.restitution_coefficient=0.3", "scene.rebound_velocity_m_per_s=0.2"})),
               fj::CaseError);
  EXPECT_THROW(
      cavitation_check(paper_case({"impact.model=pulse", "impact.restitution_coefficient=0.3"})),
      fj::CaseError);
}

// The parameters carry every key the physics uses: a change of a key reaches the physics through
// them (the column's threshold and cells, the nuclei), and the Blake threshold without a surface
// tension is refused by the run of the column (naming the key), not by the check the
// incompressible run kinds write.
TEST(CavitationParams, KeysReachThePhysicsAndTheBlakeRefusalWaitsForTheColumn) {
  const CavitationParams p = cavitation_params_from(
      paper_case({"cavitation.grid_cells=50", "cavitation.end_time_s=2e-4", "bubble.include=on",
                  "bubble.nuclei_count=2", "scene.fill_height_m=0.05"}));
  EXPECT_EQ(p.column.grid_cells, 50);
  EXPECT_DOUBLE_EQ(p.scene.fill_height_m, 0.05);
  const CavitationRun run = simulate_cavitation(p);
  EXPECT_EQ(run.column_params.cells, 50);
  EXPECT_DOUBLE_EQ(run.column_params.length_m, 0.05);
  EXPECT_DOUBLE_EQ(run.column_params.p_cav_Pa, p.column.vapour_pressure_Pa);
  EXPECT_EQ(run.nuclei.size(), 2u);

  const CavitationParams q = cavitation_params_from(
      paper_case({"cavitation.separation_threshold=blake", "liquid.surface_tension_N_per_m=0"}));
  EXPECT_NO_THROW((void)cavitation_check(q));
  try {
    (void)simulate_cavitation(q);
    ADD_FAILURE() << "the Blake threshold without surface tension ran";
  } catch (const fj::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("cavitation.separation_threshold"), std::string::npos)
        << e.what();
  }
}

TEST(CavitationRun, SummaryHasTheKeysAndNoJetPlaceholders) {
  const fj::Runner* r = fj::registry().find("liquid.cavitation");
  ASSERT_NE(r, nullptr);
  const fj::Case c = paper_case({"cavitation.end_time_s=3e-4", "bubble.nuclei_count=2",
                                 "scene.fill_height_m=0.08", "scene.drop_height_m=0.11"});
  r->validate(c);
  const auto dir = std::filesystem::temp_directory_path() / "fj_cav_run_test";
  std::filesystem::create_directories(dir);
  fj::RunContext ctx(c, dir, 1, true);
  r->run(ctx);
  const auto& j = ctx.summary.json();
  for (const char* key : {"cavitation_number", "strouhal_number", "cavitation_expected",
                          "impact_acceleration_m_per_s2", "impact_duration_s", "peak_pressure_Pa",
                          "min_pressure_Pa", "bubble_max_radius_m"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.contains("vjet_over_U0"));
  EXPECT_FALSE(j.contains("vjet_over_U0_incompressible"));
  // The extra impulse interface: with U0 reached, impulse = incompressible + extra.
  const BottomHistory B = bottom_history(c);
  const double t = 2e-4;
  EXPECT_NEAR(B.impulse_Pa_s(t) - B.incompressible_impulse_Pa_s(t), B.extra_impulse_Pa_s(t), 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(CavitationRun, JetRunHasAllPart8Keys) {
  // The coupled run (liquid.jet with jet.bottom_forcing = cavitation), shrunk like its smoke test:
  // the ten summary keys of the coupled run in one summary.json; peak_pressure_Pa and
  // bubble_max_radius_m equal the 1-D column's and the nuclei's own values.
  const std::vector<std::string> sets = {
      "jet.measurement_time_s=5e-4",   "jet.surface_elements=24",  "jet.wall_spacing_over_R=0.2",
      "cavitation.end_time_s=3e-4",    "jet.piston_max_dt_s=2e-5", "bubble.nuclei_count=3",
      "jet.forcing_steps_per_impact=8"};
  const fj::Case c =
      fj::load_case(std::filesystem::path(FOCUSJET_SOURCE_DIR) / "cases/liquid/jet_cavitation.toml",
                    sets, fj::registry().schema());
  const fj::Runner* r = fj::registry().find("liquid.jet");
  ASSERT_NE(r, nullptr);
  r->validate(c);
  const auto dir = std::filesystem::temp_directory_path() / "fj_cav_jet_keys_test";
  std::filesystem::create_directories(dir);
  fj::RunContext ctx(c, dir, 1, true);
  r->run(ctx);
  const auto& j = ctx.summary.json();
  for (const char* key :
       {"cavitation_number", "strouhal_number", "cavitation_expected",
        "impact_acceleration_m_per_s2", "impact_duration_s", "peak_pressure_Pa", "min_pressure_Pa",
        "bubble_max_radius_m", "vjet_over_U0", "vjet_over_U0_incompressible"})
    EXPECT_TRUE(j.contains(key)) << key;
  const CavitationRun run = simulate_cavitation(c);
  double rmax = 0;
  for (const auto& n : run.nuclei) rmax = std::max(rmax, n.r.R_max_m);
  EXPECT_DOUBLE_EQ(j.at("peak_pressure_Pa").get<double>(), run.column.peak_pressure_Pa);
  EXPECT_DOUBLE_EQ(j.at("bubble_max_radius_m").get<double>(), rmax);
  std::filesystem::remove_all(dir);
}
