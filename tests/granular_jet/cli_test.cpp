// The granular.jet run kind through the focusjet binary on a tiny bed: the summary's matched-window
// and missing-observable keys, the refusals of a DEM step above the stable limit, of a second
// impact from an impact-stage checkpoint and of a fill that cannot fit below the rim.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_binary.hpp"

using fj::test::run_focusjet;
using fj::test::scratch_dir;
using fj::test::source_path;
namespace fs = std::filesystem;

namespace {

/// cases/granular/jet_ci.toml shrunk: 300 grains in an 8 d tube, 60 us after the stop (the
/// matched window of this tube is 0.25 ms; paper_window_s makes it 60 us).
std::string tiny_sets() {
  return " --set granular.n_particles=300 --set granular_jet.tube_diameter_m=0.36e-3"
         " --set granular_jet.settle_min_time_s=1e-3 --set granular_jet.settle_max_time_s=2e-3"
         " --set granular_jet.relax_min_time_s=2e-5 --set granular_jet.relax_max_time_s=4e-5"
         " --set granular_jet.measurement_time_s=6e-5 --set granular_jet.vjet_window_s=6e-5"
         " --set granular_jet.paper_window_s=2.3667e-3 --set granular_jet.slice_times_s=[]"
         " --set granular_jet.sample_interval_s=5e-6";
}

std::string jet_ci() {
  return source_path("cases/granular/jet_ci.toml");
}

nlohmann::json summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(JetCli, SummaryHasTheMatchedWindowAndARefusedSecondImpact) {
  const auto dir = scratch_dir("jet_cli");
  const auto r = run_focusjet("-q --threads 1 run " + jet_ci() + tiny_sets() + " -o " +
                              (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = summary(dir / "run");
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_NEAR(j.at("matched_window_s").get<double>(), 2.3667e-3 * 0.36e-3 / 14.2e-3, 1e-12);
  EXPECT_TRUE(j.at("vjet_over_U0_matched").is_number());
  EXPECT_TRUE(j.at("prestop_rms_speed_over_U0").is_number());
  EXPECT_TRUE(j.at("dissipated_total_normal_damping_J").is_number());
  EXPECT_GE(j.at("impact_time_s").get<double>(), 6e-5);
  EXPECT_EQ(j.at("lost_particles").get<int>(), 0);
  // a second impact from the impact stage's checkpoint: refused (exit 2) naming the key and
  // what is allowed; from the prepared bed it runs
  const fs::path imp = dir / "run" / "checkpoints" / "impact.restart";
  ASSERT_TRUE(fs::exists(imp));
  const auto again = run_focusjet("-q --threads 1 run " + jet_ci() + tiny_sets() +
                                  " --set granular_jet.from_checkpoint=" + imp.string() + " -o " +
                                  (dir / "again").string());
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_NE(again.err.find("granular_jet.from_checkpoint"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("after the impact stage"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("withdraw"), std::string::npos) << again.err;
  const auto check = run_focusjet("check " + jet_ci() + tiny_sets() +
                                  " --set granular_jet.from_checkpoint=" + imp.string());
  EXPECT_EQ(check.code, 2) << check.out << check.err;
  const auto prep = run_focusjet("-q --threads 1 run " + jet_ci() + tiny_sets() +
                                 " --set granular_jet.from_checkpoint=" +
                                 (dir / "run" / "checkpoints" / "withdraw.restart").string() +
                                 " -o " + (dir / "prep").string());
  EXPECT_EQ(prep.code, 0) << prep.err;
  EXPECT_EQ(summary(dir / "prep").at("vjet_over_U0_matched"), j.at("vjet_over_U0_matched"));
}

TEST(JetCli, DemStepAboveTheStableLimitIsRefused) {
  for (const std::string cmd : {"check", "-q --threads 1 run"}) {
    const auto dir = scratch_dir("jet_cli_dt");
    const auto r = run_focusjet(cmd + " " + jet_ci() + tiny_sets() +
                                " --set granular_jet.dt_rayleigh_fraction=1.0 -o " + dir.string());
    SCOPED_TRACE(cmd);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("granular_jet.dt_rayleigh_fraction"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("allowed (0, 0.3]"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "checkpoints"));
  }
  // within the limit it runs (the default 0.2 T_R is the tiny run above)
}

TEST(JetCli, FillThatCannotFitBelowTheRimIsRefusedByCheck) {
  const auto r =
      run_focusjet("check " + jet_ci() + tiny_sets() + " --set granular_jet.tube_length_m=2e-4");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("granular_jet.tube_length_m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("random close packing"), std::string::npos) << r.err;
  // a lattice taller than the tube that fits once settled passes
  const auto ok =
      run_focusjet("check " + jet_ci() + tiny_sets() + " --set granular_jet.tube_length_m=4e-4");
  EXPECT_EQ(ok.code, 0) << ok.out << ok.err;
}
