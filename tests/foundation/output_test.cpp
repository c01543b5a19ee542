// Run-directory output: atomic writes (an interrupted write never leaves a complete-looking
// file under the final name, and never destroys the previous complete file), HDF5 + XDMF,
// timing table and progress.
#include "common/output.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "tests/support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;

/// Runs `body` in a forked child which kills itself with SIGKILL at `die()`; returns when the
/// child is dead.
template <class F>
void in_child_killed(F body) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    body();
    ::_exit(0);  // not reached when body kills itself
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFSIGNALED(st)) << "child was expected to die by SIGKILL";
  ASSERT_EQ(WTERMSIG(st), SIGKILL);
}

TEST(AtomicWrite, KilledMidWriteLeavesNoFinalFile) {
  const auto dir = fj::test::scratch_dir("atomic");
  const fs::path final = dir / "summary.json";
  in_child_killed([&] {
    fj::atomic_write(final, [](std::ostream& os) {
      os << "{\n  \"vjet_over_U0\": 1.9";
      os.flush();
      ::kill(::getpid(), SIGKILL);
    });
  });
  EXPECT_FALSE(fs::exists(final));
}

TEST(AtomicWrite, KilledMidRewriteKeepsThePreviousCompleteFile) {
  const auto dir = fj::test::scratch_dir("atomic2");
  const fs::path final = dir / "summary.json";
  fj::atomic_write(final, std::string("{\"complete\": true}\n"));
  in_child_killed([&] {
    fj::atomic_write(final, [](std::ostream& os) {
      os << "{\"partial\": ";
      os.flush();
      ::kill(::getpid(), SIGKILL);
    });
  });
  EXPECT_EQ(fj::test::read_file(final), "{\"complete\": true}\n");
}

TEST(AtomicWrite, ExceptionInProducerRemovesTemporary) {
  const auto dir = fj::test::scratch_dir("atomic3");
  const fs::path final = dir / "curve.csv";
  EXPECT_THROW(fj::atomic_write(final,
                                [](std::ostream& os) {
                                  os << "a,b\n";
                                  throw std::runtime_error("solver failed");
                                }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(final));
  EXPECT_TRUE(fs::is_empty(dir)) << "temporary left behind";
}

TEST(H5Writer, KilledBeforeCommitLeavesNoFinalFile) {
  const auto dir = fj::test::scratch_dir("h5kill");
  const fs::path final = dir / "fields.h5";
  in_child_killed([&] {
    fj::H5Writer w(final);
    w.write("/fields/p", std::vector<double>(100000, 1.0));
    ::kill(::getpid(), SIGKILL);
  });
  EXPECT_FALSE(fs::exists(final));
}

TEST(H5Writer, CommittedFileReadsBack) {
  const auto dir = fj::test::scratch_dir("h5ok");
  const fs::path final = dir / "fields.h5";
  std::vector<double> pts;
  for (int i = 0; i < 30; ++i) pts.push_back(0.5 * i);
  {
    fj::H5Writer w(final);
    w.write("/mesh/points", pts, 3);
    w.write("/mesh/ids", std::vector<std::int64_t>{1, 2, 3});
    w.attribute("time_s", 1e-3);
    EXPECT_FALSE(fs::exists(final)) << "visible before commit";
    w.commit();
  }
  ASSERT_TRUE(fs::exists(final));
  hid_t f = H5Fopen(final.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t ds = H5Dopen2(f, "/mesh/points", H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  hid_t sp = H5Dget_space(ds);
  hsize_t dims[2];
  ASSERT_EQ(H5Sget_simple_extent_ndims(sp), 2);
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  EXPECT_EQ(dims[0], 10u);
  EXPECT_EQ(dims[1], 3u);
  std::vector<double> back(30);
  H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data());
  EXPECT_EQ(back, pts);
  H5Sclose(sp);
  H5Dclose(ds);
  H5Fclose(f);
}

TEST(H5Writer, DestroyedWithoutCommitRemovesTemporary) {
  const auto dir = fj::test::scratch_dir("h5nocommit");
  { fj::H5Writer w(dir / "fields.h5"); }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Timers, TableListsSectionsAndOther) {
  fj::Timers t;
  t.add("pair forces", 0.25);
  t.add("pair forces", 0.25);
  t.add("neighbour", 0.1);
  const std::string s = t.table();
  EXPECT_NE(s.find("pair forces"), std::string::npos);
  EXPECT_NE(s.find("0.5000"), std::string::npos);
  EXPECT_NE(s.find("other"), std::string::npos);
  EXPECT_NE(s.find("total"), std::string::npos);
}

TEST(Timers, NestedSectionsAreIndentedAndNotCountedTwice) {
  fj::Timers t;
  {
    fj::ScopedTimer outer(t, "stage");
    {
      fj::ScopedTimer inner(t, "pair forces");
      t.add("neighbour", 0.0);
    }
  }
  t.add("stage", 1e3);  // the stage is long; its children are inside it
  t.add("pair forces", 6e2);
  EXPECT_EQ(t.parent("stage"), "");
  EXPECT_EQ(t.parent("pair forces"), "stage");
  EXPECT_EQ(t.parent("neighbour"), "pair forces");
  const std::string s = t.table();
  EXPECT_NE(s.find("\nstage "), std::string::npos) << s;
  EXPECT_NE(s.find("\n  pair forces "), std::string::npos) << s;
  EXPECT_NE(s.find("\n    neighbour "), std::string::npos) << s;
  // "other" is the total less the top level only (0 here: the stage exceeds the wall time).
  EXPECT_NE(s.find("\nother                             0.0000"), std::string::npos) << s;
  // A section timed inside different sections has no single parent: listed apart, not summed.
  fj::Timers u;
  u.add("integrate", 0.0);
  {
    fj::ScopedTimer a(u, "stage settle");
    u.add("integrate", 0.0);
  }
  u.add("stage settle", 2e3);
  u.add("integrate", 3e3);
  const std::string m = u.table();
  EXPECT_NE(m.find("(within several of the sections above)\n  integrate "), std::string::npos) << m;
  EXPECT_NE(m.find("\nother                             0.0000"), std::string::npos) << m;
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(fj::Progress::format_duration(3.25), "3.2s");
  EXPECT_EQ(fj::Progress::format_duration(125), "2m05s");
  EXPECT_EQ(fj::Progress::format_duration(3 * 3600 + 7 * 60), "3h07m");
  EXPECT_EQ(fj::Progress::format_duration(-1), "?");
}

TEST(Summary, NonFiniteValuesAreNeverWrittenAsNumbers) {
  fj::Summary s;
  s.set("a_m", 1.0);
  s.set("b_m", std::nan(""));
  EXPECT_TRUE(s.json()["b_m"].is_null());
  EXPECT_EQ(s.json()["non_finite_keys"][0], "b_m");
}

/// Runs `body` in a forked child whose files may not grow beyond `bytes` (RLIMIT_FSIZE, with
/// SIGXFSZ ignored so a write fails with EFBIG as on a full disk); returns its exit code.
template <class F>
int in_child_with_file_limit(rlim_t bytes, F body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit rl{bytes, bytes};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    ::_exit(body());
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

bool no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return false;
  return true;
}

TEST(DiskFull, FailedWritesNameTheFileAndLeaveNothingPartial) {
  const auto dir = fj::test::scratch_dir("disk_full");
  std::vector<double> big(100000);  // 800 kB of incompressible values, above the 64 kB limit
  unsigned x = 12345;
  for (double& v : big) v = (x = x * 1103515245u + 12345u) / 4294967296.0;
  // exit codes: 0 = OutputError naming the file and errno, 1 = no error, 2 = another message
  auto expect_error = [](const fs::path& file, auto write) {
    try {
      write();
    } catch (const fj::OutputError& e) {
      const std::string m = e.what();
      return m.find(file.string()) != std::string::npos &&
                     m.find(std::strerror(EFBIG)) != std::string::npos
                 ? 0
                 : 2;
    }
    return 1;
  };
  EXPECT_EQ(in_child_with_file_limit(64 << 10,
                                     [&] {
                                       return expect_error(dir / "f.h5", [&] {
                                         fj::H5Writer h5(dir / "f.h5");
                                         h5.write("/a/b", big);
                                         h5.commit();
                                       });
                                     }),
            0);  // before: SIGSEGV (139) in H5Fclose from ~H5Writer
  EXPECT_EQ(in_child_with_file_limit(64 << 10,
                                     [&] {
                                       return expect_error(dir / "t.csv", [&] {
                                         fj::atomic_write(dir / "t.csv", std::string(1 << 20, 'x'));
                                       });
                                     }),
            0);
  // a producer streamed into the file (a checkpoint): the write fails in the middle of an array
  // written straight through and in the middle of the small ones that fill the buffer
  for (const std::size_t chunk : {std::size_t{1} << 21, std::size_t{100}})
    EXPECT_EQ(
        in_child_with_file_limit(64 << 10,
                                 [&] {
                                   return expect_error(dir / "c.restart", [&] {
                                     fj::atomic_write(dir / "c.restart", [&](std::ostream& os) {
                                       const std::string part(chunk, 'x');
                                       for (std::size_t n = 0; n < (4u << 20); n += chunk)
                                         os.write(part.data(), static_cast<std::streamsize>(chunk));
                                     });
                                   });
                                 }),
        0)
        << "chunks of " << chunk << " B";
  EXPECT_FALSE(fs::exists(dir / "f.h5"));
  EXPECT_FALSE(fs::exists(dir / "t.csv"));
  EXPECT_FALSE(fs::exists(dir / "c.restart"));
  EXPECT_TRUE(no_temporaries(dir));
}

TEST(DiskFull, ARunEndsIncompleteNamingTheFile) {
  const auto dir = fj::test::scratch_dir("disk_full_run");
  const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 100; exec " +
                          std::string(FOCUSJET_BINARY_DIR) + "/focusjet -q run " +
                          fj::test::source_path("cases/liquid/pressure_impulse.toml") + " -o " +
                          dir.string() + "\" 2>" + (dir / "err").string();
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << WTERMSIG(st);
  EXPECT_EQ(WEXITSTATUS(st), 3);
  const std::string err = fj::test::read_file(dir / "err");
  EXPECT_EQ(err.rfind("error: cannot write " + (dir / "fields.h5").string() +
                          ": write: " + std::strerror(EFBIG),
                      0),
            0u)
      << err;
  EXPECT_NE(fj::test::read_file(dir / "summary.json").find("\"status\": \"incomplete\""),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "fields.h5"));
  EXPECT_TRUE(no_temporaries(dir));
}

TEST(Xdmf, IntegerAttributesAreDeclaredInt) {
  const auto dir = fj::test::scratch_dir("xdmf_int");
  fj::XdmfIndex x;
  fj::XdmfIndex::Grid g;
  g.name = "grains";
  g.topology = "Polyvertex";
  g.geometry_h5 = "g.h5:/position_m";
  g.n_points = 2;
  g.attributes = {{"speed", "g.h5:/speed", 2, 1, false}, {"id", "g.h5:/id", 2, 1, false, true}};
  x.add(g);
  x.write(dir / "g.xdmf");
  const std::string t = fj::test::read_file(dir / "g.xdmf");
  EXPECT_NE(t.find("NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">g.h5:/id<"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">g.h5:/speed<"),
            std::string::npos)
      << t;
}

}  // namespace
