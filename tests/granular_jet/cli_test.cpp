// The granular.jet run kind through the focusjet binary on a tiny bed: the summary's matched-window
// and missing-observable keys, the refusals of a DEM step above the stable limit, of a second
// impact from an impact-stage checkpoint and of a fill that cannot fit below the rim (by check
// and run alike), time_steps against the stage steps, the radius in the grain snapshots.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/h5read.hpp"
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

/// The sum of a summary's stage_<name>_steps: of every stage, or (skip_restored) of the stages
/// this run ran, leaving out those a checkpoint had done (ended_by "restored:...").
std::int64_t stage_steps(const nlohmann::json& j, bool skip_restored) {
  std::int64_t n = 0;
  for (const char* st : {"settle", "meniscus", "relax", "withdraw", "impact"}) {
    const std::string by = j.at(std::string("stage_") + st + "_ended_by");
    if (skip_restored && by.rfind("restored:", 0) == 0) continue;
    n += j.at(std::string("stage_") + st + "_steps").get<std::int64_t>();
  }
  return n;
}

}  // namespace

TEST(JetCli, SummaryHasTheMatchedWindowAndARefusedSecondImpact) {
  const auto dir = scratch_dir("jet_cli");
  const auto r =
      run_focusjet("-q --threads 1 run " + jet_ci() + tiny_sets() +
                   " --set granular_jet.snapshot_interval_s=3e-5 -o " + (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = summary(dir / "run");
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("time_steps").get<std::int64_t>(), stage_steps(j, false));
  // the grain snapshots carry the radius, declared in grains.xdmf
  const auto rad = fj::analysis::h5_read(dir / "run" / "grains_00000.h5", "/radius_m");
  EXPECT_EQ(rad.rows, j.at("n_particles").get<std::size_t>());
  for (double v : rad.data) EXPECT_DOUBLE_EQ(v, 22.5e-6);
  std::ifstream xin(dir / "run" / "grains.xdmf");
  const std::string xdmf{std::istreambuf_iterator<char>(xin), {}};
  EXPECT_NE(xdmf.find("Name=\"radius_m\""), std::string::npos) << xdmf;
  EXPECT_NE(xdmf.find("grains_00000.h5:/radius_m"), std::string::npos) << xdmf;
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
  const auto p = summary(dir / "prep");
  EXPECT_EQ(p.at("vjet_over_U0_matched"), j.at("vjet_over_U0_matched"));
  // from the prepared bed this run ran the impact only: time_steps counts that stage alone
  EXPECT_EQ(p.at("stage_relax_ended_by").get<std::string>().rfind("restored:", 0), 0u);
  EXPECT_EQ(p.at("time_steps").get<std::int64_t>(), stage_steps(p, true));
  EXPECT_EQ(p.at("time_steps"), p.at("stage_impact_steps"));
}

TEST(JetCli, CheckRefusesWhatRunRefusesWithTheSameMessage) {
  // a million grains in the CI tube, and a lattice taller than the tube that cannot fit below its
  // rim even at random close packing: check and run give the same exit code and message
  for (const std::string& sets : {std::string(" --set granular.n_particles=1000000"),
                                  tiny_sets() + " --set granular_jet.tube_length_m=2e-4"}) {
    SCOPED_TRACE(sets);
    const auto dir = scratch_dir("jet_cli_same");
    const auto c = run_focusjet("check " + jet_ci() + sets);
    const auto r = run_focusjet("-q --threads 1 run " + jet_ci() + sets + " -o " + dir.string());
    EXPECT_NE(c.code, 0) << c.out << c.err;
    EXPECT_EQ(c.code, r.code) << c.err << r.err;
    EXPECT_EQ(c.err, r.err);
    EXPECT_NE(r.err.find("random close packing"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "checkpoints"));
  }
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
