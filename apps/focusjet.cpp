// focusjet: command line. `focusjet run|check|info|keys` (see README).
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/driver.hpp"
#include "common/parallel.hpp"

int main(int argc, char** argv) {
  CLI::App app{"focusjet: impulsively generated focused jets in granular media and liquids"};
  app.require_subcommand(1);
  fj::GlobalOptions opt;
  std::string outdir;
  app.add_option("-o,--output", outdir, "output directory (default runs/<case name>)");
  app.add_option("--set", opt.sets, "override a case key: --set section.key=value (repeatable)")
      ->take_all();
  app.add_flag("-q,--quiet", opt.quiet, "no progress or log lines on stdout");
  app.add_option("--threads", opt.threads, "OpenMP threads (default: OMP_NUM_THREADS or all)")
      ->check(CLI::Range(1, 4096));
  app.fallthrough();

  std::string case_file;
  auto* run = app.add_subcommand("run", "run a case, writing OUTDIR/summary.json, log.txt, fields");
  run->add_option("CASE", case_file, "case file (TOML)")->required();
  auto* sweep = app.add_subcommand("sweep", "run a sweep case (a grid of runs; resumable)");
  sweep->add_option("CASE", case_file, "sweep case file (TOML, run.kind = \"sweep\")")->required();
  auto* conv = app.add_subcommand("converge", "refinement study of a case: error against run time");
  conv->add_option("CASE", case_file, "case file (TOML)")->required();
  auto* check = app.add_subcommand("check", "validate a case; print it resolved and its physics");
  check->add_option("CASE", case_file, "case file (TOML)")->required();
  auto* figs =
      app.add_subcommand("figures", "run the comparison study and draw the paper's figures");
  bool quick = false, full = false;
  std::string fig_case;
  auto* q = figs->add_flag("--quick", quick, "small study, minutes on 2 cores (default)");
  figs->add_flag("--full", full, "the paper's sizes (prints the expected run time first)")
      ->excludes(q);
  figs->add_option("--case", fig_case,
                   "comparison case (default cases/comparison/figures_<mode>.toml)");
  auto* info = app.add_subcommand("info", "version, build and library versions");
  auto* keys = app.add_subcommand("keys", "every case key with its range and default (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : fj::kCaseError;
  }
  opt.outdir = outdir;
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
