// Every kind of bad case file is refused with exit code 2 and a one-line message that names the
// file and the key or the problem (issue: Foundation). Runs the real `focusjet` executable.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "tests/support/run_binary.hpp"

namespace {

using fj::test::run_focusjet;
using fj::test::source_path;

std::string bad(const std::string& name) {
  return source_path("tests/cases/bad/" + name);
}

/// Exit code 2, exactly one line on stderr, containing every `needle`.
void expect_refused(const std::string& args, std::initializer_list<std::string> needles) {
  for (const char* sub : {"check", "run -q -o /dev/null/never"}) {
    const auto r = run_focusjet(std::string(sub) + " " + args);
    EXPECT_EQ(r.code, 2) << sub << " " << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    for (const auto& n : needles)
      EXPECT_NE(r.err.find(n), std::string::npos) << n << " in " << r.err;
  }
}

TEST(BadCase, UnknownKey) {
  expect_refused(bad("unknown_key.toml"), {"unknown_key.toml:4", "scene.fill_hieght_m",
                                           "did you mean 'scene.fill_height_m'"});
}
TEST(BadCase, MisspeltSection) {
  expect_refused(bad("misspelt_section.toml"),
                 {"misspelt_section.toml:3", "unknown section 'scnee'", "did you mean 'scene'"});
}
TEST(BadCase, NegativeLength) {
  expect_refused(bad("negative_length.toml"),
                 {"negative_length.toml:4", "scene.fill_height_m", "out of range", "> 0"});
}
TEST(BadCase, StringWhereNumberBelongs) {
  expect_refused(bad("string_for_number.toml"),
                 {"string_for_number.toml:4", "scene.drop_height_m", "expected a number"});
}
TEST(BadCase, NaN) {
  expect_refused(bad("nan_value.toml"), {"nan_value.toml:4", "scene.drop_height_m", "not finite"});
}
TEST(BadCase, Inf) {
  expect_refused(bad("inf_value.toml"),
                 {"inf_value.toml:4", "scene.tube_inner_diameter_m", "not finite"});
}
TEST(BadCase, RestitutionZero) {
  expect_refused(bad("restitution_zero.toml"),
                 {"restitution_zero.toml:4", "granular.restitution", "(0, 1]"});
}
TEST(BadCase, RestitutionAboveOne) {
  expect_refused(bad("restitution_above_one.toml"),
                 {"restitution_above_one.toml:4", "granular.restitution", "(0, 1]"});
}
TEST(BadCase, MissingFile) {
  expect_refused(bad("there_is_no_such_case.toml"), {"there_is_no_such_case.toml", "no such"});
}
TEST(BadCase, EmptyFile) {
  expect_refused(bad("empty.toml"), {"empty.toml", "empty case file"});
}
TEST(BadCase, BinaryGarbage) {
  const auto dir = fj::test::scratch_dir("garbage");
  const auto file = dir / "garbage.toml";
  {
    std::ofstream out(file, std::ios::binary);
    unsigned x = 12345;
    for (int i = 0; i < 4096; ++i) {  // deterministic bytes, including NULs
      x = x * 1103515245u + 12345u;
      out.put(static_cast<char>((x >> 16) & 0xff));
    }
  }
  expect_refused(file.string(), {"garbage.toml", "not a text file"});
  // Garbage without NUL bytes is still refused, by the TOML parser, with a line number.
  const auto file2 = dir / "garbage2.toml";
  {
    std::ofstream out(file2, std::ios::binary);
    out << "\x89PNG\r\n\x1a\x01\x02\xff\xfe garbage = = [[[";
  }
  expect_refused(file2.string(), {"garbage2.toml:", "TOML syntax error"});
}
TEST(BadCase, DuplicateKey) {
  expect_refused(bad("duplicate_key.toml"), {"duplicate_key.toml:5", "drop_height_m"});
}
TEST(BadCase, DirectoryInsteadOfFile) {
  expect_refused(source_path("tests/cases/bad"), {"bad", "is a directory"});
}
TEST(BadCase, MissingRequiredKey) {
  expect_refused(bad("missing_kind.toml"),
                 {"missing_kind.toml", "missing required key 'run.kind'"});
}
TEST(BadCase, UnknownRunKind) {
  expect_refused(bad("unknown_kind.toml"),
                 {"unknown_kind.toml:2", "run.kind", "\"liquid.teleport\" is not allowed"});
}
TEST(BadCase, FloatWhereIntegerBelongs) {
  expect_refused(bad("float_for_integer.toml"),
                 {"float_for_integer.toml:4", "granular.n_particles", "expected an integer"});
}
TEST(BadCase, SyntaxError) {
  expect_refused(bad("syntax_error.toml"), {"syntax_error.toml:3", "TOML syntax error"});
}
TEST(BadCase, AngleOutOfRange) {
  expect_refused(bad("angle_out_of_range.toml"),
                 {"angle_out_of_range.toml:4", "liquid.contact_angle_deg", "[0, 90]"});
}
TEST(BadCase, OverrideBadValue) {
  expect_refused(source_path("cases/demo.toml") + " --set scene.drop_height_m=abc",
                 {"--set", "scene.drop_height_m", "cannot read value 'abc'"});
  expect_refused(source_path("cases/demo.toml") + " --set scene.drop_height_m=-1",
                 {"--set", "scene.drop_height_m", "out of range"});
  expect_refused(source_path("cases/demo.toml") + " --set scene.drop_hieght_m=0.1",
                 {"--set", "unknown key 'scene.drop_hieght_m'"});
}
TEST(BadCase, BadThreadCount) {
  const auto r = run_focusjet("--threads 0 check " + source_path("cases/demo.toml"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("threads"), std::string::npos) << r.err;
}

TEST(CommandLine, VersionFlag) {
  const auto r = run_focusjet("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("focusjet ", 0), 0u) << r.out;
}

TEST(CommandLine, EverySubcommandHelpShowsItsOptions) {
  for (const char* sub : {"run", "sweep", "converge", "figures"}) {
    const auto r = run_focusjet(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    for (const char* o : {"-o,--output", "--set", "-q,--quiet", "--threads"})
      EXPECT_NE(r.out.find(o), std::string::npos) << sub << " --help lacks " << o << ":\n" << r.out;
  }
  EXPECT_NE(run_focusjet("check --help").out.find("--set"), std::string::npos);
  EXPECT_NE(run_focusjet("run --help").out.find("--force"), std::string::npos);
}

TEST(CommandLine, SetBeforeTheCaseAndEachKeyOnce) {
  const auto dir = fj::test::scratch_dir("set_first");
  const auto r =
      run_focusjet("run -q --set scene.drop_height_m=0.11 --set scene.fill_height_m=0.05 " +
                   source_path("cases/demo.toml") + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(fj::test::read_file(dir / "summary.json").find("\"U0_m_per_s\": 1.469"),
            std::string::npos);
  expect_refused(source_path("cases/demo.toml") +
                     " --set scene.drop_height_m=0.1 --set scene.drop_height_m=0.2",
                 {"--set", "'scene.drop_height_m' given twice"});
}

TEST(CommandLine, SubnormalNumberIsAValue) {
  const auto r =
      run_focusjet("check " + source_path("cases/demo.toml") + " --set scene.drop_height_m=1e-320");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("drop_height_m = 1e-320"), std::string::npos) << r.out;
}

TEST(CommandLine, KeysIsOneMarkdownTableWithTableArrayEntries) {
  const auto r = run_focusjet("keys");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_GT(lines.size(), 10u);
  EXPECT_EQ(lines[0], "| key | allowed | default | description |");
  EXPECT_EQ(lines[1], "|---|---|---|---|");
  auto cells = [](const std::string& l) {  // unescaped '|'
    int n = 0;
    for (std::size_t i = 0; i < l.size(); ++i) n += l[i] == '|' && (i == 0 || l[i - 1] != '\\');
    return n;
  };
  for (const auto& l : lines) EXPECT_EQ(cells(l), 5) << l;
  for (const char* k : {"`granular.walls[].type`", "`sweep.axis[].values`", "`sweep.axis`"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k;
}

TEST(PhysicalChecks, CheckRefusesWhatRunRefuses) {
  // A grain count inside the schema's range whose run cannot fit in memory: both refuse (exit 3)
  // at once, naming the memory, instead of dying of std::bad_alloc.
  // (a tube tall enough for them: the rim check of a shorter one refuses them first, exit 2)
  const std::string big =
      source_path("cases/granular/jet_ci.toml") +
      " --set granular.n_particles=100000000 --set granular_jet.tube_length_m=100";
  const auto dir = fj::test::scratch_dir("too_big");
  for (const std::string& cmd : {"check " + big, "run -q -o " + dir.string() + " " + big}) {
    const auto r = run_focusjet(cmd);
    EXPECT_EQ(r.code, 3) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("GB of memory"), std::string::npos) << r.err;
  }
  // A time step above the stable limit.
  const std::string dt =
      source_path("cases/verification/chung_ooi_test1.toml") + " --set granular.dt_s=1e-3";
  for (const std::string& cmd : {"check " + dt, "run -q -o " + dir.string() + "/dt " + dt}) {
    const auto r = run_focusjet(cmd);
    EXPECT_EQ(r.code, 3) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("exceeds the stable limit"), std::string::npos) << r.err;
  }
}

TEST(BadInputFile, CorruptPackingCheckpointAndSidecarNameTheFile) {
  const auto dir = fj::test::scratch_dir("bad_inputs");
  const std::string jet = source_path("cases/granular/jet_ci.toml");
  {  // an empty gzip stream, and bytes that are no gzip at all
    std::ofstream(dir / "empty.data.gz", std::ios::binary)
        .write("\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03\x03\x00\x00\x00\x00\x00\x00\x00\x00\x00",
               20);
    std::ofstream(dir / "corrupt.data.gz", std::ios::binary) << "\x1f\x8b\x08garbage\xff\xfe";
  }
  for (const char* f : {"empty.data.gz", "corrupt.data.gz"}) {
    const auto r = run_focusjet("run -q -o " + (dir / ("out_" + std::string(f))).string() + " " +
                                jet + " --set granular_jet.packing_file=" + (dir / f).string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("error: data file '" + (dir / f).string() + "'", 0), 0u) << r.err;
  }
  // A checkpoint whose sidecar is cut short.
  std::ofstream(dir / "cut.restart") << "not read: the sidecar comes first";
  std::ofstream(dir / "cut.json") << "{\"model\": \"hertz\", \"diam";
  const auto r =
      run_focusjet("run -q -o " + (dir / "out").string() + " " + jet +
                   " --set granular_jet.from_checkpoint=" + (dir / "cut.restart").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("checkpoint sidecar " + (dir / "cut.json").string()), std::string::npos)
      << r.err;
  // A truncated restart file of a granular.particles run.
  const std::string co = source_path("cases/verification/chung_ooi_test1.toml");
  ASSERT_EQ(run_focusjet("run -q -o " + (dir / "co").string() + " " + co +
                         " --set granular.checkpoint_every_steps=10")
                .code,
            0);
  std::filesystem::resize_file(dir / "co" / "checkpoint.bin", 200);
  const auto t =
      run_focusjet("run -q -o " + (dir / "co2").string() + " " + co +
                   " --set granular.restart_from=" + (dir / "co" / "checkpoint.bin").string());
  EXPECT_EQ(t.code, 2) << t.err;
  EXPECT_NE(t.err.find((dir / "co" / "checkpoint.bin").string() + ": "), std::string::npos)
      << t.err;
  EXPECT_NE(t.err.find("truncated"), std::string::npos) << t.err;
}

TEST(OutputDirectory, OneRunAtATimeAndOneCasePerDirectory) {
  const auto dir = fj::test::scratch_dir("own");
  const std::string demo = source_path("cases/demo.toml"), o = " -o " + dir.string();
  ASSERT_EQ(run_focusjet("run -q " + demo + o).code, 0);
  const std::string summary = fj::test::read_file(dir / "summary.json");
  // Another case into it is refused and leaves its results untouched; the same case re-runs.
  const auto r = run_focusjet("run -q " + demo + o + " --set scene.drop_height_m=0.2");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("holds the results of a different case"), std::string::npos) << r.err;
  EXPECT_EQ(fj::test::read_file(dir / "summary.json"), summary);
  EXPECT_EQ(run_focusjet("run -q " + demo + o).code, 0);
  // --force replaces them.
  std::ofstream(dir / "stale.csv") << "old\n";
  const auto f = run_focusjet("run -q " + demo + o + " --set scene.drop_height_m=0.2 --force");
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "stale.csv"));
  EXPECT_NE(fj::test::read_file(dir / "summary.json").find("\"U0_m_per_s\": 1.98"),
            std::string::npos);
  // A directory another run holds (its lock) is refused, and nothing is written into it.
  const int fd = ::open((dir / ".focusjet.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string before = fj::test::read_file(dir / "log.txt");
  const auto b = run_focusjet("run -q " + demo + o + " --set scene.drop_height_m=0.2");
  ::close(fd);
  EXPECT_EQ(b.code, 3) << b.err;
  EXPECT_NE(b.err.find("another focusjet run is writing into this directory"), std::string::npos)
      << b.err;
  EXPECT_EQ(fj::test::read_file(dir / "log.txt"), before);
}

TEST(OutputDirectory, SummaryRecordsWhatProducedIt) {
  const auto dir = fj::test::scratch_dir("provenance");
  ASSERT_EQ(run_focusjet("run -q " + source_path("cases/demo.toml") + " -o " + dir.string() +
                         " --set scene.drop_height_m=0.11")
                .code,
            0);
  const std::string s = fj::test::read_file(dir / "summary.json");
  for (const char* k :
       {"\"title\": \"scene numbers of the paper's falling tube\"", "\"case_file\": \"",
        "cases/demo.toml\"", "\"overrides\": [\n    \"scene.drop_height_m=0.11\"\n  ]",
        "\"case_hash\": \""})
    EXPECT_NE(s.find(k), std::string::npos) << k << "\n" << s;
}

TEST(Status, ARunThatDidNotReachItsGoalIsNotOk) {
  const auto dir = fj::test::scratch_dir("status");
  auto status_of = [](const std::filesystem::path& d) {
    const std::string s = fj::test::read_file(d / "summary.json");
    const auto k = s.find("\"status\": \"");
    return k == std::string::npos ? s : s.substr(k + 11, s.find('"', k + 11) - k - 11);
  };
  // granular.end_time_s = 1e308: 0 steps reported ok before; check refuses it too.
  const std::string co =
      source_path("cases/verification/chung_ooi_test1.toml") + " --set granular.end_time_s=1e308";
  EXPECT_EQ(run_focusjet("check " + co).code, 3);
  const auto r = run_focusjet("run -q -o " + (dir / "e308").string() + " " + co);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(status_of(dir / "e308"), "refused");
  // A liquid jet whose time step collapses (a piston step limit of 1e-25 s).
  std::string smoke = fj::test::read_file(source_path("cases/liquid/jet_cavitation.toml"));
  smoke = smoke.substr(smoke.find("# smoke: ") + 9);
  smoke = smoke.substr(0, smoke.find('\n'));
  smoke.replace(smoke.find("jet.piston_max_dt_s=2e-5"), 24, "jet.piston_max_dt_s=1e-25");
  const auto j = run_focusjet("run -q -o " + (dir / "collapse").string() + " " +
                              source_path("cases/liquid/jet_cavitation.toml") + " " + smoke);
  EXPECT_EQ(j.code, 3) << j.err;
  EXPECT_EQ(status_of(dir / "collapse"), "incomplete");
  EXPECT_NE(j.err.find("time_step_collapse"), std::string::npos) << j.err;
}

TEST(Status, SigintAndSigtermLeaveInterrupted) {
  for (int sig : {SIGINT, SIGTERM}) {
    const auto dir = fj::test::scratch_dir("interrupted");
    const std::string bin = std::string(FOCUSJET_BINARY_DIR) + "/focusjet";
    std::vector<std::string> args = {
        bin,  "-q",         "run",   source_path("cases/verification/chung_ooi_test1.toml"),
        "-o", dir.string(), "--set", "granular.end_time_s=1000"};  // hours of steps
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::vector<char*> a;
      for (auto& x : args) a.push_back(x.data());
      a.push_back(nullptr);
      ::execv(bin.c_str(), a.data());
      ::_exit(127);
    }
    for (int t = 0; t < 200 && !std::filesystem::exists(dir / "log.txt"); ++t) ::usleep(10000);
    ::usleep(300000);
    ::kill(pid, sig);
    int st = 0;
    ::waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFEXITED(st)) << "died of signal " << WTERMSIG(st);
    EXPECT_EQ(WEXITSTATUS(st), 128 + sig);
    const std::string s = fj::test::read_file(dir / "summary.json");
    EXPECT_NE(s.find("\"status\": \"interrupted\""), std::string::npos) << s;
    EXPECT_NE(s.find(sig == SIGINT ? "SIGINT" : "SIGTERM"), std::string::npos) << s;
  }
}

TEST(GoodCase, DemoRunWritesRunDirectory) {
  const auto dir = fj::test::scratch_dir("demo");
  const auto r = run_focusjet("run -q -o " + dir.string() + " " + source_path("cases/demo.toml") +
                              " --set scene.drop_height_m=0.11");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f :
       {"case.resolved.toml", "summary.json", "log.txt", "fields.h5", "fields.xdmf"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const std::string summary = fj::test::read_file(dir / "summary.json");
  for (const char* k : {"\"focusjet_version\"", "\"git_sha\"", "\"wall_time_s\"", "\"threads\"",
                        "\"U0_m_per_s\": 1.469"})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
  // The resolved case is itself a valid case that resolves to the same text.
  const auto r2 = run_focusjet("check " + (dir / "case.resolved.toml").string());
  EXPECT_EQ(r2.code, 0) << r2.err;
  const std::string log = fj::test::read_file(dir / "log.txt");
  EXPECT_NE(log.find("Timing breakdown"), std::string::npos);
}

TEST(GoodCase, InfoNamesEveryLibrary) {
  const auto r = run_focusjet("info");
  ASSERT_EQ(r.code, 0);
  for (const char* k : {"git sha", "compiler", "build type", "OpenMP threads", "PETSc", "MPI",
                        "Eigen", "SuiteSparse", "HDF5", "GSL"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k;
}

}  // namespace
