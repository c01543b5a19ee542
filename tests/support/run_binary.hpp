// Test support: run the focusjet executable and capture exit code, stdout and stderr.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fj::test {

struct BinaryResult {
  int code = -1;
  std::string out, err;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh scratch directory under the build tree, unique per call.
inline std::filesystem::path scratch_dir(const std::string& name) {
  static int counter = 0;
  auto p = std::filesystem::path(FOCUSJET_BINARY_DIR) / "test-scratch" /
           (name + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// Runs `build/focusjet <args>` (args are passed to the shell as written).
inline BinaryResult run_focusjet(const std::string& args) {
  const auto dir = scratch_dir("bin");
  const std::string cmd = std::string(FOCUSJET_BINARY_DIR) + "/focusjet " + args + " >" +
                          (dir / "out").string() + " 2>" + (dir / "err").string();
  const int st = std::system(cmd.c_str());
  BinaryResult r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  r.out = read_file(dir / "out");
  r.err = read_file(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

/// Starts `build/focusjet <argv...>` and SIGKILLs it after `ms` milliseconds if it is still
/// running. Returns true if it was killed (the resume tests kill studies at random points).
inline bool run_and_kill(const std::vector<std::string>& argv, int ms) {
  const std::string bin = std::string(FOCUSJET_BINARY_DIR) + "/focusjet";
  std::vector<std::string> args = {bin};
  args.insert(args.end(), argv.begin(), argv.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> a;
    for (auto& s : args) a.push_back(s.data());
    a.push_back(nullptr);
    ::execv(bin.c_str(), a.data());
    ::_exit(127);
  }
  for (int t = 0; t < ms; t += 5) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return false;
    ::usleep(5000);
  }
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return true;
}

inline std::string source_path(const std::string& rel) {
  return std::string(FOCUSJET_SOURCE_DIR) + "/" + rel;
}

}  // namespace fj::test
