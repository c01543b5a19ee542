// focusjet: the registry of case keys and run kinds, and the context a run writes into.
//
// Each module (granular, liquid, coupling, ...) declares its case keys in the shared Schema and
// adds its run kinds (`run.kind` in a case file) with a validator, a description of the physics a
// case includes or leaves out (`focusjet check`), and the run function itself.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/output.hpp"
#include "common/schema.hpp"

namespace fj {

/// One line of `focusjet check`: a piece of physics the case includes or leaves out, and why.
struct PhysicsItem {
  std::string name;
  bool included = false;
  std::string why;
};

/// What one run costs, in the units its solver's throughput is measured in: DEM particle-steps
/// (grains x steps) and liquid runs (one liquid jet run over the paper's 10 ms window = 1). The
/// DEM's preparation (the stages before the stop: lower bound every stage at its minimum time,
/// upper at its time limit) apart from the measurement after the stop, which a run that starts
/// from a prepared state runs alone.
struct RunCost {
  double prepare_particle_steps_lo = 0, prepare_particle_steps_hi = 0;
  double measure_particle_steps = 0;
  double liquid_runs = 0;
};

/// Everything a run writes into: OUTDIR/summary.json, OUTDIR/log.txt and any field files.
class RunContext {
 public:
  RunContext(const Case& c, fs::path out, int nthreads, bool q)
      : cfg(c), outdir(std::move(out)), threads(nthreads), quiet(q) {}
  const Case& cfg;
  const fs::path outdir;
  const int threads;
  const bool quiet;
  Summary summary;
  Timers timers;
  Log log;
  fs::path path(const std::string& name) const { return outdir / name; }
};

struct Runner {
  std::string kind;  ///< value of run.kind, e.g. "liquid.pressure_impulse"
  std::string doc;
  /// Cross-key checks beyond the schema (throw cfg.error(key, what)); may be empty.
  std::function<void(const Case&)> validate;
  /// What the case includes and leaves out.
  std::function<std::vector<PhysicsItem>(const Case&)> physics;
  std::function<void(RunContext&)> run;
  /// `focusjet converge CASE`: error against run time under refinement (may be empty). Writes
  /// its table (CSV), plot and summary into ctx.outdir like a run.
  std::function<void(RunContext&)> converge;
  /// The run's expected cost (for a study's time estimate; may be empty: costs nothing).
  std::function<RunCost(const Case&)> cost = nullptr;
};

class Registry {
 public:
  Registry();
  Schema& schema() { return schema_; }
  const Schema& schema() const { return schema_; }
  void add(Runner r);
  const Runner* find(const std::string& kind) const;
  const std::vector<Runner>& runners() const { return runners_; }

  using CaseCheck = std::function<void(const Case&)>;
  using CaseEstimate = std::function<double(const Case&)>;
  /// Physical checks a run of `kind` would refuse at its start (a time step above the stable
  /// limit, a fill that does not fit), run by `focusjet check` and before `focusjet run`; they
  /// throw RunRefused.
  void add_preflight(const std::string& kind, CaseCheck check);
  /// A lower bound of the peak memory of a run of `kind` [bytes]; `check` and `run` refuse a case
  /// whose estimate exceeds the memory of the machine.
  void set_memory_estimate(const std::string& kind, CaseEstimate bytes);
  const std::vector<CaseCheck>& preflights(const std::string& kind) const;
  const CaseEstimate* memory_estimate(const std::string& kind) const;

 private:
  Schema schema_;
  std::vector<Runner> runners_;
  std::map<std::string, std::vector<CaseCheck>> preflights_;
  std::map<std::string, CaseEstimate> memory_;
};

/// The registry with every module of this build (apps/modules.cpp).
Registry& registry();

}  // namespace fj
