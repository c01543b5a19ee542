// focusjet: a batch of independent `focusjet run` child processes, each into its own run
// directory: resumable (a job whose summary.json says status ok, for the same case by its hash,
// is not run again; summary.json is written atomically, so its presence means the run finished;
// a directory holding another case is run again, replacing it, and the log says so) and, when
// focusjet runs under `mpirun -np K`, distributed round-robin over the K ranks
// (common/parallel.hpp). Used by `focusjet sweep` and by the comparison study (run.kind =
// "comparison").
#pragma once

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
  std::string status;      ///< "ok", "reused" or "failed (exit N)"
  bool ok() const { return status == "ok" || status == "reused"; }
};

struct BatchCounts {
  int reused = 0, ran = 0, failed = 0;
};

/// Reads dir/summary.json into `out`; true when it exists and says status ok.
bool finished_ok(const fs::path& dir, nlohmann::json& out);
/// The hash (Case::hash) of the case `j` runs, loaded against `schema` (the registry's); "" when
/// the job's case cannot be loaded.
std::string job_case_hash(const BatchJob& j, const Schema& schema);
/// finished_ok, and the run was of the job's case (summary.json's case_hash matches).
bool finished_ok(const BatchJob& j, const Schema& schema, nlohmann::json& out);

/// Runs every job not finished yet (`threads` OpenMP threads each), on this rank's share when
/// under MPI; returns every job's result on every rank (after a barrier). Progress goes to
/// ctx.log; the time to ctx.timers section "runs".
std::vector<BatchResult> run_batch(const std::vector<BatchJob>& jobs, int threads, RunContext& ctx,
                                   BatchCounts* counts = nullptr);

}  // namespace fj
