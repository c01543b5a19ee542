// focusjet: `focusjet figures [--quick | --full]` (see driver.hpp).
//
// Runs the comparison study of cases/comparison/figures_<mode>.toml (resumable: an interrupted
// call picks up where it stopped), the convergence studies behind the error-against-run-time
// plot, then analysis/figures.py (Debian python3-matplotlib) to draw the paper's figures and
// write report.md, all under the -o directory.
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "apps/driver.hpp"
#include "common/build_info.hpp"
#include "common/parallel.hpp"
#include "common/registry.hpp"
#include "coupling/study.hpp"

namespace fj {

namespace {

void print_estimate(const Case& c, const std::string& mode, const fs::path& case_file,
                    const fs::path& out, const GlobalOptions& opt) {
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  const auto [lo, hi] = coupling::estimate_study_seconds(c, registry(), threads);
  std::printf(
      "focusjet figures --%s: %s -> %s\n  expected run time %.0f s to %.0f s (%.1f to %.1f h) "
      "on %d thread(s), from %.3g particle-steps/s per thread "
      "(comparison.estimate_particle_steps_per_s) and %.3g s per liquid run\n",
      mode.c_str(), case_file.string().c_str(), out.string().c_str(), lo, hi, lo / 3600, hi / 3600,
      threads, c.real("comparison.estimate_particle_steps_per_s"),
      c.real("comparison.estimate_liquid_run_s"));
  std::fflush(stdout);
}

/// The liquid jet against the contact angle (theta = 0 is the hemisphere, 90 flat); a failed run
/// is reported and left out of the figure. Returns the number of failed runs.
int run_contact_angle_jobs(const Case& c, const fs::path& dir, const GlobalOptions& opt) {
  int failed = 0;
  for (const auto& j : coupling::contact_angle_jobs(c, dir)) {
    nlohmann::json done;
    if (finished_ok(j, registry().schema(), done)) continue;
    GlobalOptions o;
    o.outdir = j.dir;
    o.sets = j.sets;
    o.quiet = true;
    o.threads = opt.threads;
    std::cout << "figures: contact angle run " << j.name << "\n" << std::flush;
    if (cmd_run(j.case_file, o) != kOk) {
      std::cerr << "error: contact-angle run " << j.name << " failed; see "
                << (j.dir / "log.txt").string() << "\n";
      ++failed;
    }
  }
  return failed;
}

/// The convergence studies of [[comparison.converge]] for the error-against-run-time figure;
/// returns the directories of those that finished; `failed` counts the others.
std::vector<fs::path> run_converge_studies(const Case& c, const fs::path& out,
                                           const GlobalOptions& opt, int& failed) {
  std::vector<fs::path> conv;
  for (const auto& st : coupling::converge_studies(c)) {
    GlobalOptions co;
    co.outdir = out / st.name;
    co.quiet = true;
    co.threads = opt.threads;
    co.sets = st.sets;
    std::cout << "figures: convergence study " << st.name << "\n" << std::flush;
    if (cmd_converge(st.case_file, co) == kOk)
      conv.push_back(co.outdir);
    else {
      std::cerr << "error: convergence study " << st.name << " failed; see "
                << (co.outdir / "log.txt").string() << "\n";
      ++failed;
    }
  }
  return conv;
}

}  // namespace

int cmd_figures(const std::string& mode, const fs::path& case_override, const GlobalOptions& opt) {
  if (par::size() > 1) {
    if (par::rank() == 0)
      std::cerr << "error: focusjet figures runs on one process; distribute the study itself "
                   "with `mpirun -np K focusjet run CASE` and then call figures (it resumes)\n";
    return kCaseError;
  }
  const fs::path src = FOCUSJET_SOURCE_DIR;
  const fs::path case_file = case_override.empty()
                                 ? src / "cases" / "comparison" / ("figures_" + mode + ".toml")
                                 : case_override;
  const fs::path out = opt.outdir.empty() ? fs::path("runs") / ("figures-" + mode) : opt.outdir;
  Case c;
  try {
    c = load_case(case_file, opt.sets, registry().schema());
    if (c.str("run.kind") != "comparison")
      throw c.error("run.kind",
                    "focusjet figures needs a comparison case; allowed: \"comparison\"");
  } catch (const CaseError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kCaseError;
  }
  print_estimate(c, mode, case_file, out, opt);
  GlobalOptions study = opt;
  study.outdir = out / "study";
  int rc = cmd_run(case_file, study);
  if (rc != kOk) {
    std::cerr << "error: the comparison study failed (exit " << rc << "); see "
              << (study.outdir / "log.txt").string() << "; rerun to resume it\n";
    return rc;
  }
  int failed = run_contact_angle_jobs(c, out / "contact_angle", opt);
  const std::vector<fs::path> conv = run_converge_studies(c, out, opt, failed);
  std::string cmd = "/usr/bin/python3 \"" + (src / "analysis" / "figures.py").string() +
                    "\" --study \"" + study.outdir.string() + "\" --out \"" + out.string() +
                    "\" --mode " + mode + " --theta \"" + (out / "contact_angle").string() + "\"";
  if (!conv.empty()) {
    cmd += " --converge";
    for (const auto& p : conv) cmd += " \"" + p.string() + "\"";
  }
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "error: analysis/figures.py failed (needs Debian's python3-matplotlib and "
                 "python3-numpy: bash scripts/install-deps.sh); the study is kept in "
              << study.outdir.string() << "\n";
    return kInternal;
  }
  std::cout << "focusjet figures: " << (out / "report.md").string() << "\n";
  if (failed) {
    std::cerr << "error: " << failed
              << " contact-angle or convergence runs failed (above); rerun to retry them\n";
    return kRefused;
  }
  return kOk;
}

}  // namespace fj
