// focusjet: subcommands (see driver.hpp).
#include "apps/driver.hpp"

#include <SuiteSparse_config.h>
#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <omp.h>

#include <Eigen/Core>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "common/build_info.hpp"
#include "common/parallel.hpp"
#include "common/registry.hpp"
#if FOCUSJET_HAVE_PETSC
#include <petscversion.h>
#endif

namespace fj {

namespace {

struct Loaded {
  Case c;
  const Runner* runner;
};

Loaded load(const fs::path& file, const GlobalOptions& opt) {
  Registry& reg = registry();
  Loaded l{load_case(file, opt.sets, reg.schema()), nullptr};
  l.runner = reg.find(l.c.str("run.kind"));
  if (!l.runner) throw l.c.error("run.kind", "unknown run kind");  // schema already checks
  if (l.runner->validate) l.runner->validate(l.c);
  return l;
}

std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

/// focusjet converge: draws the run's converge.csv into converge.png with analysis/plot_converge.py
/// (Debian's /usr/bin/python3); throws when the table is missing or the plot fails.
void plot_converge_table(RunContext& ctx) {
  const fs::path csv = ctx.path("converge.csv"), png = ctx.path("converge.png");
  if (!fs::exists(csv))
    throw std::runtime_error("focusjet converge: the study wrote no " + csv.string());
  const fs::path script = fs::path(FOCUSJET_SOURCE_DIR) / "analysis" / "plot_converge.py";
  const std::string cmd = "/usr/bin/python3 \"" + script.string() + "\" \"" + csv.string() +
                          "\" \"" + png.string() + "\"";
  if (std::system(cmd.c_str()) != 0)
    throw std::runtime_error("focusjet converge: " + script.string() +
                             " failed (its message is "
                             "above; Debian's python3-matplotlib: bash scripts/install-deps.sh); " +
                             csv.string() + " is kept");
  ctx.summary.set("converge_plot", "converge.png");
}

}  // namespace

int cmd_check(const fs::path& case_file, const GlobalOptions& opt) {
  try {
    Loaded l = load(case_file, opt);
    std::cout << l.c.to_toml();
    std::cout << "\n# run kind: " << l.runner->kind << " -- " << l.runner->doc << "\n";
    if (l.runner->physics) {
      std::cout << "# physics this case includes and leaves out:\n";
      for (const auto& p : l.runner->physics(l.c))
        std::cout << "#   [" << (p.included ? "x" : " ") << "] " << p.name
                  << (p.why.empty() ? "" : "  (" + p.why + ")") << "\n";
    }
    std::cout << "# case OK\n";
    return kOk;
  } catch (const CaseError& e) {
    std::cerr << "error: " << one_line(e.what()) << "\n";
    return kCaseError;
  }
}

namespace {
int run_with(const fs::path& case_file, const GlobalOptions& opt, bool converge);
}

int cmd_run(const fs::path& case_file, const GlobalOptions& opt) {
  return run_with(case_file, opt, false);
}
int cmd_sweep(const fs::path& case_file, const GlobalOptions& opt) {
  try {
    const Case c = load_case(case_file, opt.sets, registry().schema());
    if (c.str("run.kind") != "sweep") {
      std::cerr << "error: " << c.where("run.kind").str()
                << ": key 'run.kind': focusjet sweep needs run.kind = \"sweep\"\n";
      return kCaseError;
    }
  } catch (const CaseError& e) {
    std::cerr << "error: " << one_line(e.what()) << "\n";
    return kCaseError;
  }
  return run_with(case_file, opt, false);
}
int cmd_converge(const fs::path& case_file, const GlobalOptions& opt) {
  return run_with(case_file, opt, true);
}

namespace {
int run_with(const fs::path& case_file, const GlobalOptions& opt, bool converge) {
  std::unique_ptr<Loaded> l;
  try {
    l = std::make_unique<Loaded>(load(case_file, opt));
  } catch (const CaseError& e) {
    std::cerr << "error: " << one_line(e.what()) << "\n";
    return kCaseError;
  }
  if (converge && !l->runner->converge) {
    std::cerr << "error: " << case_file.string() << ": key 'run.kind': run kind '"
              << l->runner->kind << "' has no convergence study (focusjet converge)\n";
    return kCaseError;
  }
  const fs::path out =
      opt.outdir.empty()
          ? fs::path("runs") / (case_file.stem().string() + (converge ? "-converge" : ""))
          : opt.outdir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) {
    std::cerr << "error: -o " << out.string() << ": cannot create output directory ("
              << ec.message() << ")\n";
    return kCaseError;
  }
  // Under mpirun only batch run kinds (sweep, comparison) distribute their runs over the ranks;
  // rank 0 writes the run directory, the other ranks only their own log.
  const int rank = par::rank();
  const std::string kind = l->runner->kind;
  if (par::size() > 1 && (converge || (kind != "sweep" && kind != "comparison"))) {
    if (rank == 0)
      std::cerr << "error: " << case_file.string() << ": key 'run.kind': run kind '" << kind
                << "' runs on one process (threads: --threads N); only \"sweep\" and "
                   "\"comparison\" distribute over MPI ranks; run it without mpirun\n";
    return kCaseError;
  }
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  const std::string rank_tag = rank == 0 ? "" : ".rank" + std::to_string(rank);
  RunContext ctx(l->c, out, threads, opt.quiet || rank != 0);
  int code = kOk;
  std::string status = "ok", reason;
  try {
    if (rank == 0) atomic_write(ctx.path("case.resolved.toml"), l->c.to_toml());
    ctx.log.open(ctx.path("log" + rank_tag + ".txt"), opt.quiet || rank != 0);
    ctx.log.info("focusjet " FOCUSJET_VERSION " (" FOCUSJET_GIT_SHA ") run " + case_file.string() +
                 "  kind " + l->runner->kind + "  threads " + std::to_string(threads) + "  -> " +
                 out.string());
    if (converge) {
      l->runner->converge(ctx);
      plot_converge_table(ctx);
    } else
      l->runner->run(ctx);
  } catch (const CaseError& e) {
    status = "case_error";
    reason = one_line(e.what());
    code = kCaseError;
  } catch (const RunRefused& e) {
    status = "refused";
    reason = one_line(e.what());
    code = kRefused;
  } catch (const std::exception& e) {
    status = "internal_error";
    reason = one_line(e.what());
    code = kInternal;
  }
  if (code != kOk) {
    std::cerr << "error: " << reason << "\n";
    ctx.log.warn(status + ": " + reason);
  }
  ctx.summary.set("status", status);
  if (!reason.empty()) ctx.summary.set("error", reason);
  ctx.summary.set("run_kind", l->runner->kind);
  ctx.summary.set("focusjet_version", FOCUSJET_VERSION);
  ctx.summary.set("git_sha", FOCUSJET_GIT_SHA);
  ctx.summary.set("threads", threads);
  for (const auto& [name, s] : ctx.timers.sections()) {
    std::string key = "time_" + name + "_s";
    for (char& ch : key)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    ctx.summary.set(key, s);
  }
  ctx.summary.set("wall_time_s", ctx.timers.total_s());
  try {
    ctx.summary.write(ctx.path("summary" + rank_tag + ".json"));
  } catch (const std::exception& e) {
    std::cerr << "error: cannot write summary.json: " << e.what() << "\n";
    return kInternal;
  }
  ctx.log.info(ctx.timers.table());
  return code;
}
}  // namespace

int cmd_info() {
  unsigned h5maj = 0, h5min = 0, h5rel = 0;
  H5get_libversion(&h5maj, &h5min, &h5rel);
  std::ostringstream os;
  os << "focusjet " << FOCUSJET_VERSION << "\n"
     << "git sha        " << FOCUSJET_GIT_SHA << "\n"
     << "compiler       " << FOCUSJET_CXX_COMPILER << " (C++" << __cplusplus / 100 % 100 << ")\n"
     << "build type     " << FOCUSJET_BUILD_TYPE << (FOCUSJET_SANITIZE ? " + ASan/UBSan" : "")
     << "\n"
     << "OpenMP threads " << omp_get_max_threads() << " (OpenMP " << _OPENMP << ")\n"
     << "PETSc          " << (FOCUSJET_HAVE_PETSC ? "yes" : "no");
#if FOCUSJET_HAVE_PETSC
  os << " " << PETSC_VERSION_MAJOR << "." << PETSC_VERSION_MINOR << "." << PETSC_VERSION_SUBMINOR;
#endif
  os << "\n"
     << "MPI            " << (FOCUSJET_HAVE_MPI ? "yes" : "no") << "\n"
     << "Eigen          " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
     << EIGEN_MINOR_VERSION << "\n"
     << "SuiteSparse    " << SUITESPARSE_MAIN_VERSION << "." << SUITESPARSE_SUB_VERSION << "."
     << SUITESPARSE_SUBSUB_VERSION << "\n"
     << "HDF5           " << h5maj << "." << h5min << "." << h5rel << "\n"
     << "GSL            " << GSL_VERSION << "\n"
     << "run kinds     ";
  for (const auto& r : registry().runners()) os << " " << r.kind;
  os << "\n";
  std::cout << os.str();
  return kOk;
}

int cmd_keys() {
  for (const auto& k : registry().schema().keys()) {
    std::cout << "| `" << k.path << "` | " << k.allowed() << " | ";
    if (k.required)
      std::cout << "required";
    else if (k.def) {
      Case c;  // format the default through the TOML writer
      std::ostringstream v;
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, std::string>)
              v << '"' << x << '"';
            else if constexpr (std::is_same_v<T, bool>)
              v << (x ? "true" : "false");
            else if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::int64_t>)
              v << x;
            else if constexpr (std::is_same_v<T, std::vector<double>>) {
              v << "[";
              for (std::size_t i = 0; i < x.size(); ++i) v << (i ? ", " : "") << x[i];
              v << "]";
            } else
              v << "[]";
          },
          *k.def);
      std::cout << v.str();
    }
    std::cout << " | " << k.doc << " |\n";
  }
  return kOk;
}

}  // namespace fj
