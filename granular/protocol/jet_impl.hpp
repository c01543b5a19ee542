// focusjet granular/protocol: the state and the stages of the granular jet protocol (jet.hpp),
// shared by jet.cpp (the driver and the derived observables), jet_stages.cpp (building the system,
// checkpoints, the preparation stages) and jet_impact.cpp (the impact stage and its samples). An
// implementation header: nothing outside these three files includes it.
//
// One stage interface: a stage is a member function StageRecord () that runs the system from the
// state the previous stage left to its own end criterion and says how it ended. The driver
// (JetProtocol::run) calls stage(name, body) for the five stages in order; stage() skips a stage
// that the checkpoint the run started from had already done, and after a stage counts it, writes
// its checkpoint <outdir>/checkpoints/<name>.restart (stage_checkpoint_name) and calls on_stage.
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "granular/protocol/jet.hpp"
#include "granular/protocol/schedule_wall.hpp"

namespace fj::granular::protocol {

inline constexpr int kWallCap = 2;  // (the walls: 0 tube, 1 bottom plane, 2 cap)

/// The sidecar (<checkpoint>.json) of a stage checkpoint; RunRefused naming it if it is missing
/// or is not a protocol state.
nlohmann::json read_checkpoint_sidecar(const std::filesystem::path& restart);

struct JetProtocol::Impl {
  using json = nlohmann::json;
  /// A stage: from the state the previous stage left to its end criterion; returns its record.
  using Stage = StageRecord (Impl::*)();

  Impl(JetConfig c, std::filesystem::path out, Log* lg, Timers* tm);

  JetConfig cfg;
  std::filesystem::path outdir;
  Log* log = nullptr;
  Timers* timers = nullptr;
  std::shared_ptr<MotionSchedule> tube_sched = std::make_shared<MotionSchedule>();
  std::shared_ptr<MotionSchedule> cap_sched = std::make_shared<MotionSchedule>();
  double R_T = 0, r = 0, Rc = 0;
  std::unique_ptr<System> sys;
  std::function<void(const std::string& stage, const System&)> on_stage;
  std::function<void(System&)> step_hook;     ///< JetProtocol::step_hook
  std::function<double()> external_work_J;    ///< JetProtocol::external_work_J
  std::ptrdiff_t hook_from = 0, running = 0;  ///< its first stage and the running one (1-based)
  /// After every step of a stage: the step hook, from its first stage on.
  void after_step(System& s) {
    if (step_hook && running >= hook_from) step_hook(s);
  }
  /// the tube wall of the present system (its rim moves when the settle stage ends)
  OpenTubeWall* tube_wall = nullptr;
  /// while a fill settles, the tube extends upward without a rim (a sleeve holding a lattice
  /// taller than the tube); afterwards its rim is at tube_length_m
  bool sleeve = false;
  double fill_top_m = 0;  ///< highest centre of the initial lattice (0: no fill) [m]
  // protocol state (saved in the checkpoint sidecar)
  int stages_done = 0;
  double z_top_m = 0;  // bed top before the meniscus stage
  std::size_t carved = 0;
  bool press_jammed = false;
  double cap_centre_z = 0;
  std::vector<StageRecord> records;
  JetResults res;  ///< filled by the impact stage and results()
  double t_stop_s = std::numeric_limits<double>::quiet_NaN();  ///< system time of the stop [s]

  // ---- the driver's steps (jet_stages.cpp)
  /// A fresh start, or the state and protocol of cfg.from_checkpoint.
  void start();
  /// Runs `body` as stage `name` unless a checkpoint has done it (see the header comment).
  void stage(const std::string& name, Stage body);
  // ---- the stages
  StageRecord settle();
  StageRecord meniscus();
  StageRecord relax();
  StageRecord withdraw();
  StageRecord impact();  // jet_impact.cpp
  /// After the impact stage: the tip history on disk and every derived observable.
  JetResults results();  // jet_impact.cpp

  // ---- pieces of the stages
  struct ImpactSampler;  // jet_impact.cpp: the samples, snapshots and slices of the impact
  void restore(const std::string& restart);
  StageRecord load_packing();
  StageRecord fill_and_settle();
  /// Presses the cap down to the crater centre zc; false (and the jam logged) if it jams.
  bool press_cap(double zc, StageRecord& rec);
  void carve_crater(double zc, StageRecord& rec);
  void measure_pre_impact_geometry();
  void measure_jet_width();       // jet_impact.cpp
  void apply_stop(double t_imp);  // jet_impact.cpp

  // ---- the system and its bookkeeping
  void info(const std::string& s) const {
    if (log) log->info(s);
  }
  std::string model() const { return "hertz/mindlin/" + cfg.rolling + "/" + cfg.cohesion; }
  /// the grains' material at Young's modulus E and sliding friction (<= 0 / < 0: the case's own)
  Material grain_material(double E, double friction = -1) const;
  std::unique_ptr<System> make_system(double E, double friction = -1);
  void sync_wall_time(System& s) const;
  /// A new system (material of Young's modulus E and sliding friction, as grain_material) with
  /// the grains of `old` whose keep[i] is set; time and step counters carried over, contact
  /// history dropped.
  std::unique_ptr<System> transfer(const System& old, double E, const std::vector<bool>* keep,
                                   double friction = -1);
  void hand_over_to_the_material(StageRecord& settle);
  json state_json() const;
  void checkpoint(const System& s, StageRecord& rec);
  /// Steps until the criterion or the time limit. hook(k) runs before every step k (k counted
  /// from the stage start) and may return false to end the stage ("hook").
  StageRecord run_steps(System& s, const std::string& name, double min_time, double max_time,
                        double rms_thr, const std::function<bool(std::int64_t)>& hook = {});
  /// Height of the top grain centres: the median over equal-area cells of side d of the highest
  /// grain top, minus r (robust against a few grains perched or bouncing above the bed).
  double bed_top(const System& s) const;
  /// Refuses a bed with a grain centre above the tube's rim (it would spill over the open top).
  void check_below_rim(const System& s, const std::string& what) const;
  /// Max overlap of any grain with the cap.
  double cap_overlap(const System& s) const;
};

}  // namespace fj::granular::protocol
