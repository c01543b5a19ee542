// focusjet: the subcommands behind the `focusjet` executable (also called by tests).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fj {

struct GlobalOptions {
  std::filesystem::path outdir;   ///< -o; default runs/<case stem>
  std::vector<std::string> sets;  ///< --set section.key=value
  bool quiet = false;             ///< -q
  int threads = 0;                ///< --threads; 0 = OpenMP default
  bool force = false;             ///< --force: replace the results of a different case in -o
};

/// Exit codes: 0 success, 1 internal error, 2 case error, 3 run refused or incomplete (outputs
/// kept; summary.json says which and why).
enum ExitCode { kOk = 0, kInternal = 1, kCaseError = 2, kRefused = 3 };

int cmd_run(const std::filesystem::path& case_file, const GlobalOptions& opt);
/// `focusjet converge CASE`: the run kind's refinement study (error against run time).
int cmd_converge(const std::filesystem::path& case_file, const GlobalOptions& opt);
/// `focusjet sweep CASE`: `run` restricted to run.kind = "sweep".
int cmd_sweep(const std::filesystem::path& case_file, const GlobalOptions& opt);
int cmd_check(const std::filesystem::path& case_file, const GlobalOptions& opt);
int cmd_info();
/// `focusjet figures --quick|--full`: the comparison study of cases/comparison/figures_<mode>.toml
/// (or `case_file`), the convergence studies, then the paper's figures and report.md.
int cmd_figures(const std::string& mode, const std::filesystem::path& case_file,
                const GlobalOptions& opt);
/// The hash (Case::hash) of the case whose results `dir` holds: of its case.resolved.toml, else
/// summary.json's case_hash; "" when it holds no run ("unknown"/"unreadable" when it cannot say).
std::string recorded_case_hash(const std::filesystem::path& dir);
/// One line per run kind and per case key, for docs/case-keys.md.
int cmd_keys();

}  // namespace fj
