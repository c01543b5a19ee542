// `focusjet sweep`: killed at random points and started again, a sweep finishes without redoing
// finished runs and gives exactly the table of an uninterrupted sweep.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/batch.hpp"
#include "tests/support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;
using fj::test::read_file;
using fj::test::run_focusjet;
using fj::test::source_path;

/// Starts `focusjet -q sweep CASE -o DIR` and SIGKILLs it after `ms` milliseconds (if still
/// running). Returns true if it was killed.
bool run_and_kill(const fs::path& dir, int ms) {
  return fj::test::run_and_kill(
      {"-q", "sweep", source_path("cases/sweep_demo.toml"), "-o", dir.string()}, ms);
}

TEST(Sweep, ResumesAfterRandomKillsAndMatchesUninterrupted) {
  const auto ref = fj::test::scratch_dir("sweep_ref");
  const auto r =
      run_focusjet("-q sweep " + source_path("cases/sweep_demo.toml") + " -o " + ref.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string ref_table = read_file(ref / "sweep.csv");
  ASSERT_NE(ref_table.find("p0005_r01"), std::string::npos);

  const auto dir = fj::test::scratch_dir("sweep_killed");
  std::mt19937 rng(20261214);
  std::uniform_int_distribution<int> delay(50, 900);
  int kills = 0;
  for (int attempt = 0; attempt < 6; ++attempt) kills += run_and_kill(dir, delay(rng)) ? 1 : 0;
  EXPECT_GE(kills, 1) << "the sweep was never interrupted; the test proves nothing";
  const auto fin =
      run_focusjet("-q sweep " + source_path("cases/sweep_demo.toml") + " -o " + dir.string());
  ASSERT_EQ(fin.code, 0) << fin.err;
  EXPECT_EQ(read_file(dir / "sweep.csv"), ref_table);
  // Nothing finished was redone in the last run, and every run directory is complete.
  const std::string summary = read_file(dir / "summary.json");
  EXPECT_EQ(summary.find("\"sweep_runs_reused\": 0,"), std::string::npos) << summary;
  for (const auto& e : fs::directory_iterator(dir / "points"))
    EXPECT_TRUE(fs::exists(e.path() / "summary.json")) << e.path();
}

TEST(Sweep, BadAxisKeyIsRefusedBeforeAnyRun) {
  const auto dir = fj::test::scratch_dir("sweep_bad");
  {
    std::ofstream out(dir / "bad.toml");
    out << "[run]\nkind = \"sweep\"\n[sweep]\ncase = \"" << source_path("cases/demo.toml")
        << "\"\n[[sweep.axis]]\nkey = \"scene.drop_height_m\"\nvalues = [0.01, -0.03]\n";
  }
  const auto r =
      run_focusjet("-q sweep " + (dir / "bad.toml").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sweep.case"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scene.drop_height_m"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "points"));
}

TEST(Sweep, TheSameAxisKeyTwiceIsRefused) {
  const auto dir = fj::test::scratch_dir("sweep_dup_axis");
  {
    std::ofstream out(dir / "dup.toml");
    out << "[run]\nkind = \"sweep\"\n[sweep]\ncase = \"" << source_path("cases/demo.toml")
        << "\"\n[[sweep.axis]]\nkey = \"scene.drop_height_m\"\nvalues = [0.01, 0.03]\n"
        << "[[sweep.axis]]\nkey = \"scene.drop_height_m\"\nvalues = [0.05]\n";
  }
  const auto r =
      run_focusjet("-q sweep " + (dir / "dup.toml").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("'scene.drop_height_m' given twice"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "points"));
}

TEST(Sweep, SetOnTheSweepAppliesToEveryPoint) {
  const auto dir = fj::test::scratch_dir("sweep_set");
  const auto r = run_focusjet("-q sweep " + source_path("cases/sweep_demo.toml") + " -o " +
                              dir.string() + " --set scene.gravity_m_per_s2=2");
  ASSERT_EQ(r.code, 0) << r.err;
  // U0 = sqrt(2 g H) with g = 2: H = 0.01 gives 0.2 m/s (0.443 with the default 9.81).
  const std::string csv = read_file(dir / "sweep.csv");
  EXPECT_NE(csv.find("p0000_r00,0.01,0.025,0,ok,0.2,"), std::string::npos) << csv;
  const std::string resolved = read_file(dir / "points" / "p0005_r01" / "case.resolved.toml");
  EXPECT_NE(resolved.find("\ngravity_m_per_s2 = 2.0"), std::string::npos) << resolved;
}

TEST(Sweep, AChangedCaseIsRunAgainNotReused) {
  const auto dir = fj::test::scratch_dir("sweep_changed");
  auto write_sweep = [&](const char* heights) {
    std::ofstream out(dir / "s.toml");
    out << "[run]\nkind = \"sweep\"\n[sweep]\ncase = \"" << source_path("cases/demo.toml")
        << "\"\n[[sweep.axis]]\nkey = \"scene.drop_height_m\"\nvalues = " << heights << "\n";
  };
  const std::string cmd = "sweep " + (dir / "s.toml").string() + " -o " + (dir / "out").string();
  write_sweep("[0.01, 0.03]");
  ASSERT_EQ(run_focusjet("-q " + cmd).code, 0);
  write_sweep("[0.02, 0.03]");
  const auto r = run_focusjet(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("p0000_r00 holds the results of a different case"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("(1 reused, 1 run, 0 failed)"), std::string::npos) << r.out;
  // H = 0.02 m with its own U0 = sqrt(2 g H) = 0.6264 m/s, not the 0.4429 of H = 0.01 m.
  const std::string csv = read_file(dir / "out" / "sweep.csv");
  EXPECT_NE(csv.find("p0000_r00,0.02,0,ok,0.626418"), std::string::npos) << csv;
}

// A finished run written by an older focusjet (a case hash of its own, a key missing from its
// case.resolved.toml) is reused when the key it lacks is at its default; one whose written
// default differs from today's is run again.
TEST(Sweep, ARunMadeBeforeAKeyExistedIsReusedAChangedDefaultIsNot) {
  const auto dir = fj::test::scratch_dir("sweep_older_runs");
  {
    std::ofstream out(dir / "s.toml");
    out << "[run]\nkind = \"sweep\"\n[sweep]\ncase = \"" << source_path("cases/demo.toml")
        << "\"\n[[sweep.axis]]\nkey = \"scene.drop_height_m\"\nvalues = [0.01, 0.03]\n";
  }
  const std::string cmd = "sweep " + (dir / "s.toml").string() + " -o " + (dir / "out").string();
  ASSERT_EQ(run_focusjet("-q " + cmd).code, 0);
  // as an older focusjet would have left them: another hash, and for p0000 no rebound key, for
  // p0001 another default of it
  auto age = [&](const std::string& point, const std::string& rebound_line) {
    const fs::path p = dir / "out" / "points" / point;
    std::string resolved = read_file(p / "case.resolved.toml");
    const auto at = resolved.find("# rebound_velocity_m_per_s = 0.0");
    ASSERT_NE(at, std::string::npos) << resolved;
    resolved.replace(at, resolved.find('\n', at) - at, rebound_line);
    std::ofstream(p / "case.resolved.toml") << resolved;
    std::string summary = read_file(p / "summary.json");
    const auto h = summary.find("\"case_hash\": \"");
    ASSERT_NE(h, std::string::npos);
    summary.replace(h + 14, 16, "0123456789abcdef");
    std::ofstream(p / "summary.json") << summary;
  };
  age("p0000_r00", "");
  age("p0001_r00", "# rebound_velocity_m_per_s = 0.1  # [default]");
  const auto r = run_focusjet(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("p0000_r00: reused"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("made before 1 of its keys existed (each at its default here): "
                       "scene.rebound_velocity_m_per_s"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("p0001_r00 holds the results of a different case"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("(1 reused, 1 run, 0 failed)"), std::string::npos) << r.out;
}

}  // namespace

namespace {

/// A liquid jet of the smoke size over 1 ms (cases/liquid/jet.toml shrunk), written to `file`.
void write_small_liquid_jet(const fs::path& file) {
  std::ofstream out(file);
  out << "[run]\nkind = \"liquid.jet\"\n"
         "[scene]\ntube_inner_diameter_m = 14.2e-3\nfill_height_m = 40e-3\ndrop_height_m = 30e-3\n"
         "[liquid]\ncontact_angle_deg = 0.0\ndensity_kg_per_m3 = 820.0\n"
         "surface_tension_N_per_m = 20.1e-3\n"
         "[jet]\nmeasurement_time_s = 1e-3\nsurface_elements = 24\nwall_spacing_over_R = 0.2\n"
         "output_interval_s = 0\nvelocity_grid_r_cells = 0\n";
}

}  // namespace

TEST(BatchResult, AnIncompleteRunWithItsSummaryIsAResultNotAFailure) {
  const nlohmann::json ok = {{"status", "ok"}}, inc = {{"status", "incomplete"}},
                       disk = {{"status", "incomplete"}, {"output_failed", true}},
                       refused = {{"status", "refused"}}, intr = {{"status", "interrupted"}};
  EXPECT_EQ(fj::classify_run(0, ok), "ok");
  EXPECT_EQ(fj::classify_run(3, inc), "incomplete");
  EXPECT_EQ(fj::classify_run(3, disk), "failed (exit 3)");  // a failed write runs again
  EXPECT_EQ(fj::classify_run(3, refused), "failed (exit 3)");
  EXPECT_EQ(fj::classify_run(3, nlohmann::json()), "failed (exit 3)");
  EXPECT_EQ(fj::classify_run(1, inc), "failed (exit 1)");
  EXPECT_EQ(fj::classify_run(2, ok), "failed (exit 2)");
  EXPECT_TRUE(fj::summary_finished(ok));
  EXPECT_TRUE(fj::summary_finished(inc));
  for (const auto& s : {disk, refused, intr, nlohmann::json()})
    EXPECT_FALSE(fj::summary_finished(s)) << s.dump();
  fj::BatchResult r;
  r.status = "incomplete";
  EXPECT_TRUE(r.finished());
  EXPECT_FALSE(r.ok());
}

TEST(Sweep, ALiquidJetThatStopsEarlyIsReportedIncompleteAndReused) {
  const auto dir = fj::test::scratch_dir("sweep_incomplete");
  write_small_liquid_jet(dir / "jet.toml");
  {
    // jet.max_markers = 10: the 25 markers of the initial surface stop the jet at once
    // (lost_mesh_quality); 1500 (the default) reaches the measurement time
    std::ofstream out(dir / "sweep.toml");
    out << "[run]\nkind = \"sweep\"\n[sweep]\ncase = \"jet.toml\"\n"
           "repeat_key = \"jet.surface_elements\"\nseed0 = 24\n"
           "[[sweep.axis]]\nkey = \"jet.max_markers\"\nvalues = [10, 1500]\n";
  }
  const std::string cmd =
      "-q --threads 1 sweep " + (dir / "sweep.toml").string() + " -o " + (dir / "out").string();
  const auto r = run_focusjet(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string table = read_file(dir / "out" / "sweep.csv");
  EXPECT_NE(table.find(",incomplete,"), std::string::npos) << table;
  EXPECT_NE(table.find(",ok,"), std::string::npos) << table;
  std::string early;
  for (const auto& e : fs::directory_iterator(dir / "out" / "points")) {
    const std::string s = read_file(e.path() / "summary.json");
    if (s.find("\"status\": \"incomplete\"") != std::string::npos) early = s;
  }
  EXPECT_NE(early.find("lost_mesh_quality"), std::string::npos) << early;
  ASSERT_FALSE(early.empty());
  EXPECT_LT(nlohmann::json::parse(early).at("t_end_s").get<double>(), 1e-3) << early;  // reached
  // run again into the same directory: both runs are reused, the table is the same
  const auto again = run_focusjet(cmd);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(read_file(dir / "out" / "sweep.csv"), table);
  EXPECT_NE(read_file(dir / "out" / "summary.json").find("\"sweep_runs_reused\": 2"),
            std::string::npos)
      << read_file(dir / "out" / "summary.json");
}
