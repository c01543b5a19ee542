// focusjet: a batch of independent `focusjet run` child processes, each into its own run
// directory: resumable (a job whose summary.json says it finished, for the same case by its hash,
// is not run again; summary.json is written atomically, so its presence means the run ended; a
// directory holding another case is run again, replacing it, and the log says so) and, when
// focusjet runs under `mpirun -np K`, distributed round-robin over the K ranks
// (common/parallel.hpp). Used by `focusjet sweep` and by the comparison study (run.kind =
// "comparison").
//
// A job finished when its run says status "ok", or "incomplete" with its reason (it stopped
// before the end it was asked for, e.g. a liquid jet whose surface could not be followed to the
// measurement time, and its summary says how far it got): such a result is reported with its
// status, reused on resume, and not counted as failed. An error, a refusal, an interrupted run or
// a write that failed (output_failed) is failed and runs again on resume.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/registry.hpp"

namespace fj {

struct BatchJob {
  std::string name;               ///< shown in the log
  fs::path case_file;             ///< base case
  std::vector<std::string> sets;  ///< --set overrides (key=value)
  fs::path dir;                   ///< run directory
};

struct BatchResult {
  nlohmann::json summary;  ///< the job's summary.json (empty when it has none)
  /// "ok", "reused" (ok, from an earlier batch), "incomplete" (see the file comment; `reused`
  /// says whether from an earlier batch) or "failed (exit N)"
  std::string status;
  bool reused = false;
  bool ok() const { return status == "ok" || status == "reused"; }
  /// a result to report: ok, or incomplete with its reason in its summary
  bool finished() const { return ok() || status == "incomplete"; }
};

struct BatchCounts {
  int reused = 0, ran = 0, failed = 0;
  int incomplete = 0;  ///< of the finished jobs (ran or reused), those incomplete
};

/// A job's result from the exit code of its run and its summary.json (empty: none): "ok" (exit 0,
/// status ok), "incomplete" (exit 3, status incomplete, no output_failed) or "failed (exit N)".
std::string classify_run(int exit_code, const nlohmann::json& summary);
/// Whether a summary.json found on resume is a finished run of some case: status ok, or
/// incomplete without output_failed.
bool summary_finished(const nlohmann::json& summary);

/// Reads dir/summary.json into `out`; true when it exists and says status ok.
bool finished_ok(const fs::path& dir, nlohmann::json& out);
/// The hash (Case::hash) of the case `j` runs, loaded against `schema` (the registry's); "" when
/// the job's case cannot be loaded.
std::string job_case_hash(const BatchJob& j, const Schema& schema);
/// Whether dir holds a run of the job's case made by an older focusjet: its case.resolved.toml,
/// read with every default it wrote (commented out) as given, is the job's case key by key once
/// the keys it lacks take their defaults. Those keys are returned (empty: none lacking); nullopt:
/// another case (a value differs, a default changed, a key is unknown now, or no file). A key
/// added at a default reproduces what the code did before it, which is how keys are added.
std::optional<std::vector<std::string>> keys_added_since_run(const fs::path& dir, const BatchJob& j,
                                                             const Schema& schema);
/// finished_ok, and the run was of the job's case (summary.json's case_hash matches, or
/// keys_added_since_run finds it an older run of it).
bool finished_ok(const BatchJob& j, const Schema& schema, nlohmann::json& out);

/// Runs every job not finished yet (`threads` OpenMP threads each), on this rank's share when
/// under MPI; returns every job's result on every rank (after a barrier). Progress goes to
/// ctx.log; the time to ctx.timers section "runs".
std::vector<BatchResult> run_batch(const std::vector<BatchJob>& jobs, int threads, RunContext& ctx,
                                   BatchCounts* counts = nullptr);

}  // namespace fj
