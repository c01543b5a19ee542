// focusjet: batches of child runs (see batch.hpp).
#include "common/batch.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/parallel.hpp"

namespace fj {

namespace {

/// Runs `focusjet run` as a child process; returns its exit code.
int run_child(const BatchJob& j, int threads) {
  std::vector<std::string> args = {"/proc/self/exe",
                                   "-q",
                                   "run",
                                   j.case_file.string(),
                                   "-o",
                                   j.dir.string(),
                                   "--threads",
                                   std::to_string(threads),
                                   "--force"};  // the batch owns its run dirs
  // The job's overrides may repeat a key (a study's later set wins); the command line may not.
  std::vector<std::string> sets;
  for (auto s = j.sets.rbegin(); s != j.sets.rend(); ++s) {
    const std::string key = s->substr(0, s->find('='));
    if (std::none_of(sets.begin(), sets.end(),
                     [&](const std::string& t) { return t.substr(0, t.find('=')) == key; }))
      sets.insert(sets.begin(), *s);
  }
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("batch: fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed batch takes its running job with it
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // The child is a plain serial run: hide the MPI launcher's environment from it.
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) ::unsetenv(v);
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/// The first few of `keys`, comma-separated, and how many more.
std::string join_keys(const std::vector<std::string>& keys) {
  std::string s;
  for (std::size_t k = 0; k < keys.size() && k < 6; ++k) s += (k ? ", " : "") + keys[k];
  if (keys.size() > 6) s += " and " + std::to_string(keys.size() - 6) + " more";
  return s;
}

/// Reads dir/summary.json into `out` (cleared when it is missing or unreadable).
bool read_summary(const fs::path& dir, nlohmann::json& out) {
  out = nlohmann::json();
  std::ifstream in(dir / "summary.json");
  if (!in) return false;
  try {
    in >> out;
  } catch (...) {
    out = nlohmann::json();
    return false;
  }
  return out.is_object();
}

}  // namespace

bool summary_finished(const nlohmann::json& summary) {
  if (!summary.is_object()) return false;
  const std::string st = summary.value("status", "");
  return st == "ok" || (st == "incomplete" && !summary.value("output_failed", false));
}

std::string classify_run(int exit_code, const nlohmann::json& summary) {
  const std::string st = summary.is_object() ? summary.value("status", "") : "";
  if (exit_code == 0 && st == "ok") return "ok";
  if (exit_code == 3 && st == "incomplete" && summary_finished(summary)) return "incomplete";
  return "failed (exit " + std::to_string(exit_code) + ")";
}

bool finished_ok(const fs::path& dir, nlohmann::json& out) {
  return read_summary(dir, out) && out.value("status", "") == "ok";
}

std::string job_case_hash(const BatchJob& j, const Schema& schema) {
  try {
    return load_case(j.case_file, j.sets, schema).hash();
  } catch (const CaseError&) {
    return "";  // the run itself reports the error
  }
}

std::optional<std::vector<std::string>> keys_added_since_run(const fs::path& dir, const BatchJob& j,
                                                             const Schema& schema) {
  std::ifstream in(dir / "case.resolved.toml");
  if (!in) return std::nullopt;
  // every key the run's code knew: its defaults are written commented out ("# key = value")
  static const std::regex default_line(R"(^# [A-Za-z_]\w* = )");
  std::ostringstream text;
  for (std::string line; std::getline(in, line);)
    text << (std::regex_search(line, default_line) ? line.substr(2) : line) << "\n";
  try {
    const Case now = load_case(j.case_file, j.sets, schema);
    const Case then =
        load_case_string(text.str(), (dir / "case.resolved.toml").string(), {}, schema);
    if (then.canonical_text() != now.canonical_text()) return std::nullopt;
    std::vector<std::string> added;
    for (const auto& [key, v] : then.values()) {
      const auto* entries = std::get_if<std::vector<Record>>(&v);
      if (!then.user_set(key) && !(entries && entries->empty())) added.push_back(key);
    }  // (a table array without entries is not written: it was not missing)
    return added;
  } catch (const CaseError&) {
    return std::nullopt;  // a key this code no longer has, or a value it no longer accepts
  }
}

bool finished_ok(const BatchJob& j, const Schema& schema, nlohmann::json& out) {
  return finished_ok(j.dir, out) &&
         (out.value("case_hash", std::string()) == job_case_hash(j, schema) ||
          keys_added_since_run(j.dir, j, schema));
}

std::vector<BatchResult> run_batch(const std::vector<BatchJob>& jobs, int threads, RunContext& ctx,
                                   BatchCounts* counts) {
  const int rank = par::rank(), nranks = par::size();
  std::vector<BatchResult> res(jobs.size());
  // Every rank decides what is left to do from the same state of the disk.
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!read_summary(jobs[i].dir, res[i].summary) || !summary_finished(res[i].summary)) {
      todo.push_back(i);
      continue;
    }
    const std::string had = res[i].summary.value("case_hash", std::string("none")),
                      now = job_case_hash(jobs[i], *ctx.cfg.schema);
    const auto added = had == now
                           ? std::optional<std::vector<std::string>>(std::vector<std::string>{})
                           : keys_added_since_run(jobs[i].dir, jobs[i], *ctx.cfg.schema);
    if (added) {
      res[i].reused = true;
      res[i].status = res[i].summary.value("status", "") == "ok" ? "reused" : "incomplete";
      if (rank == 0 && !added->empty())
        ctx.log.info("run " + jobs[i].name + ": reused " + jobs[i].dir.string() +
                     ", a run of this case made before " + std::to_string(added->size()) +
                     " of its keys existed (each at its default here): " + join_keys(*added));
      continue;
    }
    if (rank == 0)
      ctx.log.info("run " + jobs[i].name + ": " + jobs[i].dir.string() +
                   " holds the results of a different case (case hash " + had + ", now " + now +
                   "): running it again");
    // a stop during the new run must not leave the old summary beside the new case
    std::error_code ec;
    if (rank == 0) fs::remove(jobs[i].dir / "summary.json", ec);
    res[i].summary = nlohmann::json();
    todo.push_back(i);
  }
  par::barrier();
  // code + 1 for the jobs this rank ran (0 = not this rank's), summed over the ranks.
  std::vector<long long> codes(jobs.size(), 0);
  std::int64_t mine = 0, done = 0;
  for (std::size_t k = 0; k < todo.size(); ++k)
    if (static_cast<int>(k % static_cast<std::size_t>(nranks)) == rank) ++mine;
  Progress prog(ctx.log, "batch", 0.0, mine);
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (static_cast<int>(k % static_cast<std::size_t>(nranks)) != rank) continue;
    const std::size_t i = todo[k];
    {
      ScopedTimer t(ctx.timers, "runs");
      ctx.log.info("run " + jobs[i].name + " -> " + jobs[i].dir.string());
      codes[i] = run_child(jobs[i], threads) + 1;
    }
    if (codes[i] != 1) {
      nlohmann::json s;
      read_summary(jobs[i].dir, s);
      if (classify_run(static_cast<int>(codes[i] - 1), s) == "incomplete")
        ctx.log.warn("run " + jobs[i].name + " is incomplete (" + s.value("error", "") +
                     "); reported with its status");
      else
        ctx.log.warn("run " + jobs[i].name + " failed with exit code " +
                     std::to_string(codes[i] - 1) + "; see " + (jobs[i].dir / "log.txt").string());
    }
    prog.update(++done, 0.0);
  }
  prog.finish(mine, 0.0);
  codes = par::allreduce_sum(codes);  // also the barrier: every rank has finished its share
  BatchCounts c;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (res[i].reused) {
      ++c.reused;
      if (res[i].status == "incomplete") ++c.incomplete;
      continue;
    }
    ++c.ran;
    // the summary this run wrote (one left by another case's run is not its result)
    if (read_summary(jobs[i].dir, res[i].summary) &&
        res[i].summary.value("case_hash", std::string()) != job_case_hash(jobs[i], *ctx.cfg.schema))
      res[i].summary = nlohmann::json();
    res[i].status = classify_run(static_cast<int>(codes[i] - 1), res[i].summary);
    if (res[i].status == "incomplete") ++c.incomplete;
    if (!res[i].finished()) ++c.failed;
  }
  if (counts) *counts = c;
  return res;
}

}  // namespace fj
