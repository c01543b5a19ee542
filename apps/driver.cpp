// focusjet: subcommands (see driver.hpp).
#include "apps/driver.hpp"

#include <SuiteSparse_config.h>
#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <omp.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "common/build_info.hpp"
#include "common/output.hpp"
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

/// Physical memory of this machine, or the address-space limit when lower [bytes].
double machine_memory_bytes() {
  double bytes =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  rlimit rl{};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    bytes = std::min(bytes, static_cast<double>(rl.rlim_cur));
  return bytes;
}

/// The checks `check` and `run` share beyond the schema: the memory estimate, then the run
/// kind's own physical checks. Throws RunRefused.
void preflight(const Loaded& l) {
  const Registry& reg = registry();
  if (const auto* estimate = reg.memory_estimate(l.runner->kind)) {
    const double need = (*estimate)(l.c), have = machine_memory_bytes();
    if (need > have) {
      std::ostringstream os;
      os << std::setprecision(3) << l.c.file.string() << ": run kind '" << l.runner->kind
         << "' needs at least " << need / 1e9 << " GB of memory, more than this machine's "
         << have / 1e9 << " GB; make the case smaller (e.g. granular.n_particles)";
      throw RunRefused(os.str());
    }
  }
  for (const auto& check : reg.preflights(l.runner->kind)) check(l.c);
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
    preflight(l);
    std::cout << "# case OK\n";
    return kOk;
  } catch (const CaseError& e) {
    std::cerr << "error: " << one_line(e.what()) << "\n";
    return kCaseError;
  } catch (const RunRefused& e) {
    std::cerr << "error: refused: " << one_line(e.what()) << "\n";
    return kRefused;
  }
}

namespace {
int run_with(const fs::path& case_file, const GlobalOptions& opt, bool converge);

/// What SIGINT/SIGTERM write as summary.json, prepared before the run (the handler may only make
/// async-signal-safe calls: open, write, close, rename, _exit).
struct InterruptNote {
  std::string text_int, text_term;  ///< summary.json for each signal
  std::string tmp, final_path;
};
InterruptNote* g_interrupt = nullptr;

extern "C" void on_interrupt(int sig) {
  if (InterruptNote* n = g_interrupt) {
    const std::string& t = sig == SIGINT ? n->text_int : n->text_term;
    const int fd = ::open(n->tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      const bool ok = ::write(fd, t.data(), t.size()) == static_cast<ssize_t>(t.size());
      ::close(fd);
      if (ok) ::rename(n->tmp.c_str(), n->final_path.c_str());
    }
  }
  ::_exit(128 + sig);
}

/// Makes SIGINT and SIGTERM leave summary.json with status "interrupted" (and exit 128 + signal).
void note_interrupts(InterruptNote& note, const Case& c, const std::string& kind,
                     const fs::path& summary) {
  for (int sig : {SIGINT, SIGTERM}) {
    nlohmann::ordered_json j;
    j["status"] = "interrupted";
    j["error"] = std::string("interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                 " before the run ended; run it again to redo it";
    j["run_kind"] = kind;
    j["case_hash"] = c.hash();
    j["focusjet_version"] = FOCUSJET_VERSION;
    j["git_sha"] = FOCUSJET_GIT_SHA;
    (sig == SIGINT ? note.text_int : note.text_term) = j.dump(2) + "\n";
  }
  note.final_path = summary.string();
  note.tmp = temporary_name(summary).string();
  g_interrupt = &note;
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

/// An exclusive flock on OUTDIR/.focusjet.lock for the life of the run (closed on exec, so a
/// child run of a batch does not inherit it).
struct DirLock {
  int fd = -1;
  DirLock() = default;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock() {
    if (fd >= 0) ::close(fd);
  }
};

/// Takes the lock on `out` and checks what it holds: the results of another case (by its hash)
/// are refused unless `force`, which deletes them (`keep_old`: kept, for a batch whose runner
/// checks each run). Prints the error and returns its exit code, or kOk.
int claim_output_dir(const fs::path& out, const Case& c, bool force, DirLock& lock, bool keep_old) {
  const fs::path lf = out / ".focusjet.lock";
  lock.fd = ::open(lf.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock.fd < 0) {
    std::cerr << "error: -o " << out.string() << ": cannot create " << lf.string() << ": "
              << std::strerror(errno) << "\n";
    return kCaseError;
  }
  if (::flock(lock.fd, LOCK_EX | LOCK_NB) != 0) {
    std::cerr << "error: refused: -o " << out.string()
              << ": another focusjet run is writing into this directory; wait for it to end or "
                 "choose another -o\n";
    return kRefused;
  }
  const std::string had = recorded_case_hash(out), now = c.hash();
  if (had.empty() || had == now || keep_old) return kOk;
  if (!force) {
    std::cerr << "error: refused: -o " << out.string()
              << " holds the results of a different case (case hash " << had << ", this case "
              << now << "); choose another -o, or give --force to replace them\n";
    return kRefused;
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (e.path().filename() != lf.filename()) fs::remove_all(e.path(), ec);
  if (ec) {
    std::cerr << "error: -o " << out.string() << ": cannot remove the old results: " << ec.message()
              << "\n";
    return kInternal;
  }
  return kOk;
}
}  // namespace

std::string recorded_case_hash(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "case.resolved.toml", ec)) {
    try {
      return load_case(dir / "case.resolved.toml", {}, registry().schema()).hash();
    } catch (const CaseError&) {
      // a resolved case of another focusjet version: fall back to summary.json
    }
  }
  std::ifstream in(dir / "summary.json");
  if (!in) return fs::exists(dir / "case.resolved.toml", ec) ? "unreadable" : "";
  try {
    nlohmann::json j;
    in >> j;
    return j.value("case_hash", std::string("unknown"));
  } catch (...) {
    return "unreadable";
  }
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
  // A batch (sweep, comparison) may be changed and run again into its -o: its batch runner
  // checks every run directory by its case hash. Any other run refuses another case's results.
  const bool batch = kind == "sweep" || kind == "comparison";
  DirLock lock;
  if (rank == 0)
    if (const int rc = claim_output_dir(out, l->c, opt.force || batch, lock, batch); rc != kOk)
      return rc;
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  const std::string rank_tag = rank == 0 ? "" : ".rank" + std::to_string(rank);
  RunContext ctx(l->c, out, threads, opt.quiet || rank != 0);
  static InterruptNote note;  // lives past the run: the handler may fire until exit
  note_interrupts(note, l->c, kind, ctx.path("summary" + rank_tag + ".json"));
  int code = kOk;
  std::string status = "ok", reason;
  try {
    if (rank == 0) atomic_write(ctx.path("case.resolved.toml"), l->c.to_toml());
    ctx.log.open(ctx.path("log" + rank_tag + ".txt"), opt.quiet || rank != 0);
    ctx.log.info("focusjet " FOCUSJET_VERSION " (" FOCUSJET_GIT_SHA ") run " + case_file.string() +
                 "  kind " + l->runner->kind + "  threads " + std::to_string(threads) + "  -> " +
                 out.string());
    if (!converge) preflight(*l);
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
  } catch (const RunIncomplete& e) {
    status = "incomplete";
    reason = one_line(e.what());
    code = kRefused;
  } catch (const OutputError& e) {
    status = "incomplete";
    reason = one_line(e.what());
    code = kRefused;
    ctx.summary.set("output_failed", true);  // a batch runs it again (common/batch.hpp)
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
  ctx.summary.set("title", l->c.str("run.title"));
  ctx.summary.set("case_file", case_file.string());
  ctx.summary.set("overrides", opt.sets);
  ctx.summary.set("case_hash", l->c.hash());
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
  ctx.summary.set("peak_memory_MB", peak_resident_memory_bytes() / (1024.0 * 1024.0));
  try {
    ctx.summary.write(ctx.path("summary" + rank_tag + ".json"));
    g_interrupt = nullptr;  // the run's own summary stands
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return code != kOk ? code : kRefused;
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

namespace {
/// A Markdown table cell: '|' escaped, one line.
std::string md_cell(const std::string& s) {
  std::string o;
  for (char ch : one_line(s)) {
    if (ch == '|') o += '\\';
    o += ch;
  }
  return o;
}

void print_key_rows(const Schema& schema, const std::string& prefix) {
  for (const auto& k : schema.keys()) {
    std::string def = k.required ? "required" : "";
    if (!k.required && k.def) def.append("`").append(toml_value(*k.def)).append("`");
    std::cout << "| `" << prefix << k.path << "` | " << md_cell(k.allowed()) << " | "
              << md_cell(def) << " | " << md_cell(k.doc) << " |\n";
    if (k.type == ValueType::TableArray && k.sub) print_key_rows(*k.sub, prefix + k.path + "[].");
  }
}
}  // namespace

int cmd_keys() {
  std::cout << "| key | allowed | default | description |\n"
            << "|---|---|---|---|\n";
  print_key_rows(registry().schema(), "");
  return kOk;
}

}  // namespace fj
