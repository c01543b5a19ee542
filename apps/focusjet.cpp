// focusjet: command line. `focusjet run|check|info|keys` (see README).
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/driver.hpp"
#include "common/build_info.hpp"
#include "common/parallel.hpp"
#include "common/schema.hpp"

namespace {

/// The run options, each given once per occurrence (`--set a=1 --set b=2 CASE` leaves CASE to
/// the positional). `what` selects them: o = -o, s = --set, q = -q, t = --threads, f = --force.
void add_run_options(CLI::App* a, fj::GlobalOptions& o, std::string& outdir,
                     const std::string& what) {
  if (what.find('o') != std::string::npos)
    a->add_option("-o,--output", outdir, "output directory (default runs/<case name>)");
  if (what.find('s') != std::string::npos)
    a->add_option("--set", o.sets, "override a case key: --set section.key=value (repeatable)")
        ->allow_extra_args(false);
  if (what.find('q') != std::string::npos)
    a->add_flag("-q,--quiet", o.quiet, "no progress or log lines on stdout");
  if (what.find('t') != std::string::npos)
    a->add_option("--threads", o.threads, "OpenMP threads (default: OMP_NUM_THREADS or all)")
        ->check(CLI::Range(1, 4096));
  if (what.find('f') != std::string::npos)
    a->add_flag("--force", o.force,
                "replace the results of a different case in the output directory");
}

/// The options of the subcommand merged over the ones given before it (`focusjet -q run ...`).
fj::GlobalOptions merged(const fj::GlobalOptions& g, const std::string& g_out,
                         const fj::GlobalOptions& s, const std::string& s_out) {
  fj::GlobalOptions m = g;
  m.sets.insert(m.sets.end(), s.sets.begin(), s.sets.end());
  m.outdir = s_out.empty() ? g_out : s_out;
  m.quiet = g.quiet || s.quiet;
  m.threads = s.threads > 0 ? s.threads : g.threads;
  m.force = g.force || s.force;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"focusjet: impulsively generated focused jets in granular media and liquids"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "focusjet " FOCUSJET_VERSION " (" FOCUSJET_GIT_SHA ")");
  fj::GlobalOptions gopt, sopt;
  std::string gout, sout;
  add_run_options(&app, gopt, gout, "osqtf");
  app.fallthrough();

  std::string case_file;
  auto* run = app.add_subcommand("run", "run a case, writing OUTDIR/summary.json, log.txt, fields");
  run->add_option("CASE", case_file, "case file (TOML)")->required();
  add_run_options(run, sopt, sout, "osqtf");
  auto* sweep = app.add_subcommand("sweep", "run a sweep case (a grid of runs; resumable)");
  sweep->add_option("CASE", case_file, "sweep case file (TOML, run.kind = \"sweep\")")->required();
  add_run_options(sweep, sopt, sout, "osqtf");
  auto* conv = app.add_subcommand("converge", "refinement study of a case: error against run time");
  conv->add_option("CASE", case_file, "case file (TOML)")->required();
  add_run_options(conv, sopt, sout, "osqtf");
  auto* check = app.add_subcommand("check", "validate a case; print it resolved and its physics");
  check->add_option("CASE", case_file, "case file (TOML)")->required();
  add_run_options(check, sopt, sout, "s");
  auto* figs =
      app.add_subcommand("figures", "run the comparison study and draw the paper's figures");
  bool quick = false, full = false;
  std::string fig_case;
  auto* q = figs->add_flag("--quick", quick, "small study, minutes on 2 cores (default)");
  figs->add_flag("--full", full, "the paper's sizes (prints the expected run time first)")
      ->excludes(q);
  figs->add_option("--case", fig_case,
                   "comparison case (default cases/comparison/figures_<mode>.toml)");
  add_run_options(figs, sopt, sout, "osqt");
  auto* info = app.add_subcommand("info", "version, build and library versions");
  auto* keys = app.add_subcommand("keys", "every case key with its range and default (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : fj::kCaseError;
  }
  const fj::GlobalOptions opt = merged(gopt, gout, sopt, sout);
  try {
    fj::check_unique_overrides(opt.sets);
  } catch (const fj::CaseError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return fj::kCaseError;
  }
  // MPI (when built with it and started by mpirun) distributes the runs of a sweep or a
  // comparison study over the ranks; everything else runs on one process.
  fj::par::init(&argc, &argv);
  int rc = fj::kInternal;
  try {
    if (*run) rc = fj::cmd_run(case_file, opt);
    if (*check) rc = fj::cmd_check(case_file, opt);
    if (*conv) rc = fj::cmd_converge(case_file, opt);
    if (*sweep) rc = fj::cmd_sweep(case_file, opt);
    if (*info) rc = fj::cmd_info();
    if (*figs) rc = fj::cmd_figures(full ? "full" : "quick", fig_case, opt);
    if (*keys) rc = fj::cmd_keys();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    rc = fj::kInternal;
  }
  fj::par::finalize();
  return rc;
}
