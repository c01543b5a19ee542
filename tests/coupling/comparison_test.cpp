// The comparison study (run.kind = "comparison", coupling/study.hpp): killed at random points and
// started again it finishes with exactly the tables of an uninterrupted study; 2 MPI ranks give
// the tables of 1; bad input is refused before any run; liquid runs that stop early are reported
// incomplete and the study finishes; `focusjet figures` draws from it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "tests/support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;
using fj::test::read_file;
using fj::test::run_focusjet;
using fj::test::source_path;

const std::string kCase = source_path("tests/cases/comparison_tiny.toml");

bool run_and_kill(const fs::path& dir, int ms) {
  return fj::test::run_and_kill({"-q", "--threads", "1", "run", kCase, "-o", dir.string()}, ms);
}

/// The reference study, run once for all tests.
const fs::path& reference() {
  static const fs::path ref = [] {
    const auto d = fj::test::scratch_dir("comparison_ref");
    const auto r = run_focusjet("-q --threads 1 run " + kCase + " -o " + d.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return d;
  }();
  return ref;
}

TEST(Comparison, TablesHaveBothMediaAndTheFieldComparison) {
  const auto& ref = reference();
  const std::string table = read_file(ref / "comparison.csv");
  for (const char* run : {"liquid_LG25_H30", "liquid_LG40_H30", "liquid_LG25_H70", "field_LG25",
                          "field_LG40", "granular_LG25_H30_d45_r00", "granular_LG40_H30_d45_r00",
                          "granular_LG25_H70_d45_r00", "granular_LG40_H70_d45_r00"})
    EXPECT_NE(table.find(std::string("\n") + run + ","), std::string::npos) << run << "\n" << table;
  EXPECT_EQ(table.find("failed"), std::string::npos) << table;
  EXPECT_TRUE(fs::exists(ref / "field_comparison_LG25.csv"));
  const std::string s = read_file(ref / "summary.json");
  EXPECT_NE(s.find("\"field_correlation\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"comparison_runs_failed\": 0"), std::string::npos) << s;
  // The run at the second drop height starts from the packing prepared at the first, so both
  // impacts start from the same grains (comparison.reuse_packing).
  const std::string log = read_file(ref / "runs" / "granular_LG25_H70_d45_r00" / "log.txt");
  EXPECT_NE(log.find("restarted from"), std::string::npos) << log;
  EXPECT_NE(log.find("granular_LG25_H30_d45_r00/checkpoints/withdraw.restart"), std::string::npos)
      << log;
}

TEST(Comparison, ResumesAfterRandomKillsAndMatchesUninterrupted) {
  const auto& ref = reference();
  const auto dir = fj::test::scratch_dir("comparison_killed");
  std::mt19937 rng(20261215);
  std::uniform_int_distribution<int> delay(300, 2500);
  int kills = 0;
  for (int attempt = 0; attempt < 5; ++attempt) kills += run_and_kill(dir, delay(rng)) ? 1 : 0;
  EXPECT_GE(kills, 1) << "the study was never interrupted; the test proves nothing";
  const auto fin = run_focusjet("-q --threads 1 run " + kCase + " -o " + dir.string());
  ASSERT_EQ(fin.code, 0) << fin.err;
  for (const char* f : {"comparison.csv", "comparison_stats.csv"})
    EXPECT_EQ(read_file(dir / f), read_file(ref / f)) << f;
  EXPECT_EQ(read_file(dir / "summary.json").find("\"comparison_runs_reused\": 0,"),
            std::string::npos);
}

// Regression: with a relative -o the checkpoint a reused-packing run starts from was resolved
// beside its base case file, so every run at the second H failed (the README's main job uses a
// relative -o).
TEST(Comparison, RelativeOutputDirectoryFindsThePreparedPacking) {
  const auto dir = fj::test::scratch_dir("comparison_relative");
  const std::string cmd = "cd " + dir.string() + " && " + std::string(FOCUSJET_BINARY_DIR) +
                          "/focusjet -q --threads 1 run " + kCase +
                          " --set comparison.fill_heights_m=[0.025] --set comparison.liquid_case="
                          "\"\" --set comparison.field_case=\"\" --set "
                          "comparison.flat_reference=false -o rel > out.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "out.txt");
  const std::string log = read_file(dir / "rel" / "runs" / "granular_LG25_H70_d45_r00" / "log.txt");
  EXPECT_NE(log.find("restarted from"), std::string::npos) << log;
  EXPECT_EQ(read_file(dir / "rel" / "comparison.csv").find("failed"), std::string::npos);
}

TEST(Comparison, TooManyGrainsIsRefusedNamingTheKey) {
  const auto r = run_focusjet("check " + kCase + " --set comparison.dem_max_particles=60");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("comparison.dem_max_particles"), std::string::npos) << r.err;
}

TEST(Comparison, BaseCaseOfTheWrongKindIsRefused) {
  const auto r = run_focusjet(
      "check " + kCase + " --set comparison.granular_case=" + source_path("cases/liquid/jet.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("granular.jet"), std::string::npos) << r.err;
}

#ifdef FOCUSJET_TEST_MPIEXEC
TEST(Comparison, TwoMpiRanksGiveTheTablesOfOne) {
  const auto& ref = reference();
  const auto dir = fj::test::scratch_dir("comparison_mpi");
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "OMPI_MCA_mpi_warn_on_fork=0 " FOCUSJET_TEST_MPIEXEC " -np 2 --oversubscribe " +
      std::string(FOCUSJET_BINARY_DIR) + "/focusjet -q --threads 1 run " + kCase + " -o " +
      dir.string() + " > " + (dir / "mpi.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "mpi.out");
  for (const char* f : {"comparison.csv", "comparison_stats.csv"})
    EXPECT_EQ(read_file(dir / f), read_file(ref / f)) << f;
  // Both ranks ran a share: rank 1 logged its own runs.
  const std::string log1 = read_file(dir / "log.rank1.txt");
  EXPECT_NE(log1.find("run "), std::string::npos) << log1;
  const std::string log0 = read_file(dir / "log.txt");
  EXPECT_NE(log0.find("2 rank(s)"), std::string::npos) << log0;
}

TEST(Comparison, NonBatchRunUnderMpiIsRefused) {
  const auto dir = fj::test::scratch_dir("mpi_refused");
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " FOCUSJET_TEST_MPIEXEC
      " -np 2 --oversubscribe " +
      std::string(FOCUSJET_BINARY_DIR) + "/focusjet -q run " + source_path("cases/demo.toml") +
      " -o " + dir.string() + " > " + (dir / "mpi.out").string() + " 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_NE(read_file(dir / "mpi.out").find("without mpirun"), std::string::npos)
      << read_file(dir / "mpi.out");
}
#endif

/// The number of `<Time Value=` entries of an XDMF index.
int xdmf_frames(const fs::path& p) {
  const std::string x = read_file(p);
  int n = 0;
  for (auto k = x.find("<Time Value="); k != std::string::npos; k = x.find("<Time Value=", k + 1))
    ++n;
  return n;
}

/// The tiny study with one image-sequence point (Figs. 2 and 4) and the cavitating liquid beside
/// the impulsive one, drawn by `focusjet figures`.
TEST(Figures, TinyStudyGivesTheFiguresAndTheReport) {
  const auto dir = fj::test::scratch_dir("figures_tiny");
  const std::string seq =
      " --set comparison.fill_heights_m=[0.025] --set comparison.drop_heights_m=[0.03]"
      " --set comparison.liquid_cavitation_case=" +
      source_path("cases/liquid/jet_cavitation.toml") +
      " --set comparison.sequence_fill_heights_m=[0.025]"
      " --set comparison.sequence_drop_heights_m=[0.03]"
      " --set comparison.sequence_times_s=[-1e-4,0,1e-4,2e-4,4e-4,8e-4]"
      " --set comparison.sequence_liquid_end_time_s=8e-4"
      " --set comparison.sequence_granular_end_time_s=4e-4";
  const auto r =
      run_focusjet("-q --threads 1 figures --quick --case " + kCase + seq + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* f : {"fig3.png", "fig3.svg", "fig5.png", "fig7.png", "fig8.png",
                        "fig_liquid_contact_angle.png", "fig_liquid_cavitation.png",
                        "fig2_liquid_sequence.png", "fig4_granular_sequence.png", "report.md"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const fs::path runs = dir / "study" / "runs";
  const std::string table = read_file(dir / "study" / "comparison.csv");
  for (const char* run : {"liquid_cavitation_LG25_H30,liquid_cavitation,",
                          "liquid_sequence_LG25_H30,liquid_sequence,",
                          "granular_sequence_LG25_H30_d45,granular_sequence,"})
    EXPECT_NE(table.find(std::string("\n") + run), std::string::npos) << run << "\n" << table;
  EXPECT_EQ(table.find("failed"), std::string::npos) << table;
  // The liquid sequence run is carried to its own end time (not the 1 ms of the V_jet runs), with
  // frames at most 0.1 ms apart (the smallest spacing of the requested times; the frames fall on
  // the first step past each multiple, and this coarse test mesh steps ~0.14 ms).
  const std::string ls = read_file(runs / "liquid_sequence_LG25_H30" / "summary.json");
  EXPECT_NE(ls.find("\"t_end_s\": 0.0008"), std::string::npos) << ls;
  const std::string lx = read_file(runs / "liquid_sequence_LG25_H30" / "interface.xdmf");
  EXPECT_NE(lx.find("<Time Value=\"0.0008\""), std::string::npos) << lx;
  EXPECT_GE(xdmf_frames(runs / "liquid_sequence_LG25_H30" / "interface.xdmf"), 5);
  // The DEM sequence starts from the study's prepared packing at that L_G and writes a snapshot
  // every 1e-4 s from the stop to its 4e-4 s end.
  const fs::path gs = runs / "granular_sequence_LG25_H30_d45";
  const std::string glog = read_file(gs / "log.txt");
  EXPECT_NE(glog.find("granular_LG25_H30_d45_r00/checkpoints/withdraw.restart"), std::string::npos)
      << glog;
  int snaps = 0;
  for (const auto& e : fs::directory_iterator(gs))
    if (e.path().filename().string().rfind("grains_", 0) == 0 && e.path().extension() == ".h5")
      ++snaps;
  EXPECT_GE(snaps, 4);  // 0, 1, 2, 3 (and 4 when the end step is a multiple) x 1e-4 s
  EXPECT_LE(snaps, 5);
  // The cavitating run is driven by the bottom piston of the 1-D column, not the impulsive stop.
  const std::string cs = read_file(runs / "liquid_cavitation_LG25_H30" / "summary.json");
  EXPECT_NE(cs.find("\"cavitation_number\""), std::string::npos) << cs;
  EXPECT_NE(cs.find("\"bottom_piston_max_m_per_s\""), std::string::npos) << cs;
  const std::string rep = read_file(dir / "report.md");
  EXPECT_NE(rep.find("| claim | focusjet | verdict |"), std::string::npos) << rep;
  EXPECT_NE(rep.find("liquid alpha ~ 1.95"), std::string::npos) << rep;
  EXPECT_NE(r.out.find("expected run time"), std::string::npos) << r.out;
}

}  // namespace

TEST(Comparison, LiquidRunsThatStopEarlyAreReportedIncompleteAndTheStudyFinishes) {
  // comparison_tiny's liquid runs alone (one fill height), with jet.max_markers = 10: every jet
  // stops at once (lost_mesh_quality), status incomplete with its window; the study reports them
  // and finishes, and a second run into its directory reuses them
  const auto dir = fj::test::scratch_dir("comparison_incomplete");
  {
    std::istringstream in(read_file(kCase));
    std::ofstream out(dir / "study.toml");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("field_case", 0) == 0 || line.rfind("granular_case", 0) == 0) continue;
      if (line.rfind("fill_heights_m", 0) == 0) line = "fill_heights_m = [0.025]";
      if (line.rfind("liquid_case", 0) == 0)
        line = "liquid_case = \"" + source_path("cases/liquid/jet.toml") + "\"";
      out << line << "\n";
    }
    out << "\n[[comparison.set]]\nmedium = \"liquid\"\nkey = \"jet.max_markers\"\n"
           "value = \"10\"\n";
  }
  const std::string cmd =
      "-q --threads 1 run " + (dir / "study.toml").string() + " -o " + (dir / "out").string();
  const auto r = run_focusjet(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string table = read_file(dir / "out" / "comparison.csv");
  for (const char* run : {"liquid_LG25_H30", "liquid_LG25_H70"}) {
    const auto at = table.find(std::string("\n") + run + ",");
    ASSERT_NE(at, std::string::npos) << run << "\n" << table;
    const std::string row = table.substr(at + 1, table.find('\n', at + 1) - at - 1);
    EXPECT_NE(row.find(",incomplete,"), std::string::npos) << row;
  }
  EXPECT_EQ(table.find("failed"), std::string::npos) << table;
  const std::string s = read_file(dir / "out" / "summary.json");
  EXPECT_NE(s.find("\"comparison_runs_failed\": 0"), std::string::npos) << s;
  EXPECT_NE(s.find("\"comparison_runs_incomplete\": 2"), std::string::npos) << s;
  const auto again = run_focusjet(cmd);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(read_file(dir / "out" / "comparison.csv"), table);
  EXPECT_NE(read_file(dir / "out" / "summary.json").find("\"comparison_runs_reused\": 2"),
            std::string::npos)
      << read_file(dir / "out" / "summary.json");
}
