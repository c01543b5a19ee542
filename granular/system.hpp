// focusjet granular: the DEM system (particles in structure-of-arrays storage with stable ids,
// materials, walls, contact history keyed by stable ids, cell-list Verlet neighbour search,
// velocity-Verlet integration, energy bookkeeping, binary restart). Its interface: the model
// state that probes and protocols read and set (parameters, materials, grains, walls, clock),
// the counters and energies, the contact queries (find_pair_entry, find_wall_contact,
// wall_slots, pair_state: the probes' view of the histories) and a body-force module
// (set_body_force: a force beside the contacts reads the grains by slot and adds one force per
// slot). The engine's working state (EngineState: NeighbourList, NearWallList, ThreadBlocks, the
// wall-contact slots) is private, passed to the force routine of the contact model and readable
// by diagnostics (engine()). The list builds and the step are in system.cpp, the force loops in
// forces.cpp, the restart formats in restart.cpp.
//
// Contact history: a pair contact is keyed by (lower id, higher id), a wall contact by
// (particle id, wall index, feature id); both survive neighbour rebuilds, re-sorting and restarts.
// Threads: the pair loop runs over rows of a half neighbour list split into blocks per thread
// (cut by estimated work and, with Balance::time, each thread's measured speed); a thread writes
// the pair and wall forces of its own grains, running over its rows backwards, and queues the
// reactions on grains of later blocks, added by their owner after the loop from the nearest block
// back. So every grain's sum runs in an order fixed by the state alone (gravity, own row, the
// reactions in descending row order, then the walls), and a run is bitwise the same for any cut
// and any thread count (per-thread force arrays reduced at the end, as in LAMMPS's OPENMP
// package, are equal only to roundoff across counts). A step has two
// parallel regions: kick + drift + leak check + largest displacement, then forces + second kick
// (forces.cpp). The pair contacts of hertz/mindlin/{none,epsd2}/{none,sjkr} are evaluated by a
// vectorised structure-of-arrays kernel (pair_batch.hpp), bitwise equal to the scalar one.
// Walls: a near-wall list (built with the neighbour list, refreshed when a translating wall has
// moved by 0.9 skin relative to a grain) limits the wall queries to the grains within reach; it
// is a superset of the walls a grain can touch, so the forces are bitwise those of querying every
// wall (SystemParams::near_wall_list = false). With it, a wall that has a candidate cache (mesh
// walls: the triangles within reach) stores each listed grain's candidates, and the per-step
// query tests only those (no grid search). A grain without wall history whose cached candidates
// were all farther than its radius plus its displacement since that build (and the wall's
// translation) is skipped: the query could return no overlapping hit (Wall::
// candidates_distance_bound; SystemParams::wall_gap_skip), so the forces stay bitwise the same.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/output.hpp"
#include "granular/contact.hpp"
#include "granular/material.hpp"
#include "granular/wall.hpp"

namespace fj::granular {

/// Particle storage: one array per field, index = current slot (re-sorted in cell order).
struct Particles {
  std::vector<std::uint64_t> id;
  std::vector<Vec3> x_m, v_m_per_s, w_rad_s, f_N, t_Nm;
  std::vector<double> r_m, m_kg, I_kg_m2;
  std::vector<int> mat;
  std::vector<std::uint8_t> lost;  ///< left the domain: frozen, counted, reported
  std::size_t size() const { return id.size(); }
};

/// History of the wall contacts of one particle (fixed capacity, no allocation in the loop).
struct WallContact {
  std::uint32_t wall = 0;
  std::uint64_t feature = 0;
  ContactState s;
};
struct WallSlots {
  static constexpr int kCapacity = 6;
  int n = 0;
  std::array<WallContact, kCapacity> c;
};

/// Energies [J]: mechanical parts now and dissipation accumulated since the start.
struct Energies {
  double kinetic = 0, rotational = 0, elastic = 0, gravitational = 0;
  Dissipation dissipated;
  /// false: a step ran without the energy bookkeeping (SystemParams::energy_tracking), so
  /// elastic and dissipated are not known (both are left 0); kinetic, rotational and
  /// gravitational are exact either way
  bool exact = true;
  double mechanical() const { return kinetic + rotational + elastic + gravitational; }
};

/// How the threads' row blocks are cut (forces.cpp): by the estimated work alone, or by the
/// estimated work and the measured speed of each thread. The results are bitwise the same either
/// way (no sum depends on the cut).
enum class Balance { work, time };

struct SystemParams {
  double dt_s = 1e-7;
  Vec3 gravity_m_per_s2{0, 0, -9.81};
  double skin_m = 0;  ///< Verlet skin; 0 = 0.1 x the smallest diameter
  bool domain_check = false;
  Vec3 domain_min_m, domain_max_m;                ///< leak detector box
  std::string model = "hertz/mindlin/none/none";  ///< normal/tangential/rolling/cohesion
  /// Near-wall list: a grain queries only the walls within reach at the last list build (false:
  /// every grain queries every wall every step; the forces are the same bitwise either way).
  bool near_wall_list = true;
  /// Vectorised pair kernel (pair_batch.hpp) for the models it covers (rolling none/epsd2,
  /// cohesion none/sjkr); false: the scalar kernel everywhere. Bitwise the same forces either way.
  bool batched_pairs = true;
  /// Candidate list (System::build_candidates): the pair loop skips the list entries that cannot
  /// touch before the grains have moved by more than a quarter of the skin (false: it tests
  /// every entry every step; the forces are the same bitwise either way).
  bool candidate_list = true;
  /// Wall-gap skip (NearWallList::gap_m): a grain without wall history skips the wall queries while
  /// its listed walls' candidates are provably out of reach (false: it queries them every step;
  /// the forces are the same bitwise either way).
  bool wall_gap_skip = true;
  /// Energy bookkeeping: each contact's elastic energy and the dissipation by normal damping,
  /// sliding, rolling, cohesion and stiffness change (Energies). false: the vectorised pair
  /// kernel reads and writes only the springs (the history's first cache line) and skips the
  /// bookkeeping arithmetic, as a LIGGGHTS run without energy computes does; the forces, and so
  /// the trajectories, are bitwise the same either way (no force depends on the bookkeeping).
  /// Energies::exact turns false at the first step without it, and stays false (restarts too).
  bool energy_tracking = true;
  /// Balance::time: the blocks follow each thread's measured speed (System::balance_share).
  Balance balance = Balance::time;
};

/// A ScopedTimer when timers are attached, nothing otherwise.
class ScopedTimerOpt {
 public:
  ScopedTimerOpt(Timers* t, const char* section) {
    if (t) t_.emplace(*t, section);
  }

 private:
  std::optional<ScopedTimer> t_;
};

/// A pair reaction on grain j, queued for the thread owning j and added after the pair loop.
struct PendingForce {
  std::uint32_t j;
  Vec3 f_N, t_Nm;
};

/// The half neighbour list (CSR over rows i, entries j > i in slot order), the pair history
/// aligned with its entries, and the candidate entries of the pair loop.
struct NeighbourList {
  std::vector<std::size_t> start;  ///< row i: entries [start[i], start[i + 1])
  std::vector<std::uint32_t> j;    ///< per entry: the other grain's slot
  std::vector<ContactState> hist;  ///< per entry: the pair's contact history
  /// per entry: 1 if hist is active (a compact mirror, so the force loops skip far pairs without
  /// reading their history; re-synced by System::sync_active on rebuilds, restarts and whenever
  /// the sizes disagree)
  std::vector<std::uint8_t> on;
  std::vector<Vec3> x_ref;  ///< positions at the last build [m]
  /// per entry: its gap at the last build, |x_ref_i - x_ref_j| - (r_i + r_j + range_ext_m) [m]
  /// (written by the list build; a restart leaves it empty and the next candidate build takes it)
  std::vector<double> gap_ref_m;
  std::size_t reach = 0;   ///< the largest j - i of the entries (i, j) [slots] (by sync_active)
  double range_ext_m = 0;  ///< how far beyond touch a contact may hold (JKR neck) [m]
  // Candidate entries of the pair loop: the entries (k, in list order, with their rows i) whose
  // gap at the list build, |x_ref_i - x_ref_j| - (r_i + r_j + range_ext), is at most
  // cand_tau_m, plus the entries active when the candidates were taken. Since a gap shrinks by
  // at most twice the largest displacement since the build (dmax), an entry left out cannot
  // touch (nor become active) while 2 dmax + System::cand_eps_m() <= cand_tau_m: the pair loop
  // then visits only the candidates and skips the rest without reading their positions. These
  // are entries the distance filter rejects anyway, so the forces are bitwise those of the full
  // list.
  std::vector<std::uint32_t> cand_k, cand_i;
  double cand_tau_m = -1;  ///< < 0: no candidate list (the pair loop filters every entry) [m]
  std::int64_t cand_builds = 0;
};

/// The near-wall list (CSR over slots: the walls, in increasing index, each grain queries); a
/// superset of the walls a grain can touch until the next refresh, so it never changes a force.
struct NearWallList {
  std::vector<std::uint32_t> start,
      w;                    ///< grain i: entries q in [start[i], start[i + 1]), wall w[q]
  std::vector<Vec3> x_ref;  ///< positions at the build [m]
  std::vector<std::optional<Vec3>> wall_ref_m;  ///< wall translations at the build [m]
  std::vector<std::uint32_t> grains;            ///< slots that list a wall or hold wall history
  // candidate cache of the entries q (aligned with w): cached[q] = 1 if the wall gave candidates
  // (Wall::candidates), which are cand[cand_start[q] .. cand_start[q + 1]); queried by
  // Wall::contacts_cached (the same hits as contacts())
  std::vector<std::uint8_t> cached;
  std::vector<std::uint32_t> cand_start, cand;
  /// per entry q of grain i: Wall::candidates_distance_bound of its candidates at x_gap[i], less
  /// the wall's translation since the build (wall_ref_m) then [m] (-inf: no bound). Every hit of
  /// the entry's wall with those candidates lies at least gap_m[q] - |x - x_gap[i]| - |wall
  /// translation since the build| from the centre x, so while that exceeds the radius (by
  /// System::cand_eps_m()) none overlaps. Taken at the build and again after each query of a
  /// grain that found no contact (the grains the skip can apply to).
  std::vector<double> gap_m;
  std::vector<Vec3> x_gap;  ///< positions where gap_m was taken [m]
  double skin_m = 0;        ///< the skin of the wall queries [m]
  bool valid = false;
  std::int64_t builds = 0;  ///< builds (with rebuilds and on wall motion)
  std::int64_t skips = 0;   ///< grain wall queries skipped by the wall-gap bound
};

/// The threads' row blocks of the force loop, their queues and their balance (forces.cpp).
struct ThreadBlocks {
  /// reactions queued by thread u for the block of thread b: pending[u * threads + b]
  std::vector<std::vector<PendingForce>> pending;
  /// per thread, the wall forces and torques of its grains that an earlier block may hold a
  /// reaction on (NeighbourList::reach), added after those reactions
  std::vector<std::vector<PendingForce>> wall_forces;
  /// Per thread, its share of the estimated work of the row blocks (sum 1; empty: equal shares).
  /// Balance::time updates it after every force evaluation of a step (System::update_balance);
  /// Balance::work leaves it as set. Where it cuts the blocks changes no result.
  std::vector<double> balance_share;
  /// The row blocks of the last force evaluation, thread t: [blocks[t], blocks[t + 1]) for t <
  /// n_blocks; System::step gives each thread the same grains (no cache line changes core).
  std::vector<std::size_t> blocks;
  int n_blocks = 0;
  /// The estimated work of each 64-row group (the weights that cut the row blocks), double
  /// buffered: each force evaluation cuts by group_weight[weight_buf] and has every thread weigh
  /// its own groups into the other buffer after its loops (from the contacts and wall contacts it
  /// has just found), so the next one needs no pass and no barrier to weigh them. The list
  /// builds clear both: the lists changed, and they are weighed afresh. (Weights cut the blocks
  /// only; they change no result.)
  std::vector<std::uint64_t> group_weight[2];
  int weight_buf = 0;
  /// with timers: per thread, the time spent in the force regions up to its end barrier [s] (the
  /// load balance of the row blocks: max / mean)
  std::vector<double> busy_s;
  /// per thread: the slots of the grains that left the domain in this step (System::step)
  std::vector<std::vector<std::uint32_t>> leaving;
};

/// Working arrays of the list builds (System::rebuild, System::build_candidates), kept from one
/// build to the next so that a build reuses their pages: fresh arrays of tens of MB (the
/// history is 128 B per entry) are page-faulted in at every build, which at 10^5 grains cost
/// more than the build's own work. They carry nothing from one build to the next.
struct ListBuildScratch {
  std::vector<std::uint32_t> act_i, act_j;  ///< the old list's active entries: their slots
  std::vector<ContactState> act_hist;       ///< ... and their histories
  std::vector<std::size_t> act_offset;      ///< per thread: its first active entry
  std::vector<std::int64_t> cid;            ///< per slot: its cell
  std::vector<std::size_t> cstart, perm, fill;
  std::vector<std::uint32_t> inv, act_start, act_pos;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> act_row;  ///< (partner, active entry)
  std::vector<std::size_t> row_len;
  /// per thread: the new entries of its rows (partner slot, active entry or kNone) and reach
  std::vector<std::vector<std::uint32_t>> part_j, part_src, part_cand_k, part_cand_i;
  std::vector<std::vector<double>> part_gap;
  std::vector<std::size_t> part_reach, part_offset;
  // the re-sort's second arrays, one per element type (System::sort_by_cell)
  std::vector<Vec3> vec3;
  std::vector<double> real;
  std::vector<std::uint64_t> u64;
  std::vector<std::int64_t> i64;
  std::vector<int> i32;
  std::vector<std::uint8_t> u8;
  static constexpr std::uint32_t kNone = 0xffffffffu;  ///< a new entry without history
};

/// The engine's working state: the lists and histories written by the list builds (system.cpp),
/// the force routines (forces.cpp) and restarts (restart.cpp), and read by the contact queries.
/// System keeps it private and passes it to its force routine; diagnostics read it through
/// System::engine().
struct EngineState {
  NeighbourList nb;                  ///< the pair contacts' list and history
  ListBuildScratch scratch;          ///< the list builds' working arrays
  std::vector<WallSlots> wall_hist;  ///< per slot: its wall contacts' history
  /// per slot: 1 if wall_hist may hold a contact (conservative; a compact mirror, so the force
  /// loops skip wall-free grains without reading their history; System::sync_active)
  std::vector<std::uint8_t> wall_on;
  NearWallList near;               ///< the walls each grain queries
  ThreadBlocks team;               ///< the threads' row blocks and queues
  std::int64_t batched_lanes = 0;  ///< pair contacts evaluated by the vectorised kernel
  int grain_material = -1;  ///< the material of every grain, -1 if mixed (set by sync_active)
  /// per slot: the force of the body-force module of this evaluation [N] (System::BodyForce;
  /// empty without one)
  std::vector<Vec3> body_f_N;
  Dissipation dissipated;    ///< summed over the evaluations since the start [J]
  bool energy_exact = true;  ///< every evaluation so far kept the energy bookkeeping
};

class System;
/// Pair and wall forces; kick: then the second half kick of velocity Verlet, in the same
/// parallel region (System::step).
using ForceFn = void (*)(System&, EngineState&, bool kick);
/// The registry of instantiated contact models: name -> force routine. Names:
/// "hertz/mindlin/<none|epsd2|epsd>/<none|sjkr|jkr>".
ForceFn find_model(const std::string& name);

class System {
 public:
  explicit System(SystemParams prm);
  ~System();

  // --- setup
  int add_material(const Material& m);
  void add_particle(std::uint64_t id, Vec3 x, Vec3 v, Vec3 w, double r, int material);
  void add_wall(std::unique_ptr<Wall> w);
  /// Builds neighbours and the first forces. Call once after setup (or after load()).
  void init();
  /// Sets dt after init(): recomputes the first forces (fresh run) or checks it against the
  /// restart file and replays the walls' prescribed motion (restart).
  void set_dt(double dt_s);
  bool restored() const { return restored_; }
  /// The time step the restart file was written with [s] (0 if none was loaded).
  double loaded_dt_s() const { return loaded_dt_s_; }

  // --- run
  void step();
  void run(std::int64_t n_steps) {
    for (std::int64_t k = 0; k < n_steps; ++k) step();
  }
  Energies energies() const;
  std::size_t n_contacts() const;  ///< active pair + wall contacts

  // --- restart (binary, with contact history and the neighbour list: bitwise continuation)
  void save(const std::filesystem::path& file) const;
  void load(const std::filesystem::path& file);

  // --- queries
  /// Index of the particle with stable id, or -1.
  std::ptrdiff_t index_of(std::uint64_t id) const;
  /// History of the pair contact (ids a, b) or nullptr.
  const ContactState* pair_state(std::uint64_t a, std::uint64_t b) const;
  /// History of the first wall contact of particle id (any wall) or nullptr.
  const ContactState* wall_state(std::uint64_t id) const;
  const MaterialPair& material_pair(int a, int b) const { return table_[a * nmat_ + b]; }
  ContactProps props(std::size_t i, std::size_t j) const;
  ContactProps wall_props(std::size_t i, int wall_material) const;
  /// Calls visit(i, j, state) for every entry of the pair list (slots i < j, in list order; the
  /// state is inactive for pairs not in contact) until it returns true; true if one did.
  template <class Visit>
  bool find_pair_entry(Visit&& visit) const {
    const NeighbourList& nb = eng_.nb;
    for (std::size_t i = 0; i + 1 < nb.start.size(); ++i)
      for (std::size_t k = nb.start[i]; k < nb.start[i + 1]; ++k)
        if (visit(i, static_cast<std::size_t>(nb.j[k]), nb.hist[k])) return true;
    return false;
  }
  /// The wall contacts of slot i (with their history).
  const WallSlots& wall_slots(std::size_t i) const { return eng_.wall_hist[i]; }
  /// Calls visit(i, contact) for every stored wall contact (slot order, then the grain's order)
  /// until it returns true; true if one did.
  template <class Visit>
  bool find_wall_contact(Visit&& visit) const {
    const std::vector<WallSlots>& wh = eng_.wall_hist;
    for (std::size_t i = 0; i < wh.size(); ++i)
      for (int k = 0; k < wh[i].n; ++k)
        if (visit(i, wh[i].c[static_cast<std::size_t>(k)])) return true;
    return false;
  }

  // --- state. What probes, protocols and run kinds read (protocols also set prm, the walls'
  // motion and the clock between stages): parameters, materials, grains, walls, clock, counters
  // and energy sums.
  SystemParams prm;
  std::vector<Material> materials;
  Particles p;
  std::vector<std::unique_ptr<Wall>> walls;
  double t_s = 0;
  Timers* timers = nullptr;  ///< optional section timers

  // --- counters and sums (kept by restarts)
  std::int64_t steps() const { return steps_; }
  std::int64_t rebuilds() const { return rebuilds_; }  ///< neighbour-list builds
  /// list builds after a grain had moved by more than the list's margin (skin less the contact
  /// range extension) since the last one: a pair may have touched unlisted
  std::int64_t dangerous_builds() const { return dangerous_builds_; }
  std::int64_t lost_count() const { return lost_count_; }  ///< grains that left the domain
  const std::vector<std::uint64_t>& lost_ids() const { return lost_ids_; }  ///< their ids
  /// energy dissipated since the start, by mechanism [J]
  const Dissipation& dissipated() const { return eng_.dissipated; }
  /// the energy bookkeeping ran at every evaluation so far (see SystemParams::energy_tracking;
  /// kept by restarts: a restart without it cannot be continued with it)
  bool energy_exact() const { return eng_.energy_exact; }
  int threads() const { return threads_; }  ///< OpenMP threads used (set by init)
  /// The OpenMP threads of the next steps (a benchmark's interleaved thread counts); the results
  /// are bitwise the same for any count.
  void set_threads(int n) { threads_ = n < 1 ? 1 : n; }
  /// Sets the step clock: steps() = n_steps and t_s = n_steps dt (a protocol's new system or
  /// time step continues the clock without running it backwards).
  void set_clock(std::int64_t n_steps) {
    steps_ = n_steps;
    t_s = static_cast<double>(n_steps) * prm.dt_s;
  }
  /// Takes over the lost grains (count and ids) and the dissipation so far of the system this
  /// one continues (a protocol's transfer of the grains into a new system).
  void continue_counters_of(const System& old) {
    lost_count_ = old.lost_count_;
    lost_ids_ = old.lost_ids_;
    eng_.dissipated = old.eng_.dissipated;
  }

  // --- a force module beside the contacts (a gas phase: drag and pore pressure)
  /// Called at every force evaluation, after the drift and any list rebuild, with the grains as
  /// they are then (it reads p.x_m, p.v_m_per_s, p.r_m, ... by slot); it writes one force per
  /// slot into f_N (p.size() entries, zero before the call) [N]. Each grain's force is gravity
  /// plus this force, then its contact forces in their fixed order, so a run stays bitwise the
  /// same for any thread count. The module sees the slots of this evaluation only (the list
  /// builds re-sort them): it keeps nothing per slot between calls.
  using BodyForce = std::function<void(const System&, std::vector<Vec3>& f_N)>;
  /// Attaches a body-force module (an empty function detaches it).
  void set_body_force(BodyForce f) { body_force_ = std::move(f); }

  /// The engine's working state, for diagnostics and benchmarks (read only).
  const EngineState& engine() const { return eng_; }
  /// The same, writable: for tests that set a state up directly (cleared histories before a
  /// load, the shares of a thread balance); a run never needs it.
  EngineState& mutable_engine() { return eng_; }
  /// Invalidates the near-wall list: the next force evaluation rebuilds it.
  void invalidate_near_walls() { eng_.near.valid = false; }

  /// Re-syncs nb.on / wall_on from the histories (and drops the candidate list).
  void sync_active();
  /// The part of sync_active() that needs no pass over the pair list: wall_on, the grains'
  /// common material and the candidate list dropped (System::rebuild sets nb.on and reach).
  void sync_grain_flags();
  /// Safety margin of the candidate test [m], far above the roundoff of the gaps.
  double cand_eps_m() const { return 1e-6 * prm.skin_m; }
  /// Takes the candidates for threshold tau_m from nb.gap_ref_m and the active flags.
  void build_candidates(double tau_m);
  /// nb.gap_ref_m from nb.x_ref (after a restart, which does not store it).
  void take_reference_gaps();
  /// True if the current force evaluation may visit only the candidates.
  bool candidates_valid() const {
    return disp_bound_m_ >= 0 && eng_.nb.cand_tau_m >= 2.0 * disp_bound_m_ + cand_eps_m();
  }
  /// Balance::time: moves team.balance_share a tenth of the way toward the shares that would
  /// have given the threads equal busy times in the force region (busy_s, without its waits),
  /// each thread's speed taken as its block's weight per busy second. (The step's first region,
  /// kick and drift, is left out: its work goes with the rows, not the weights, and the force
  /// region is four to five times longer, so balancing it alone wastes least.)
  void update_balance(const std::vector<double>& busy_s, const std::vector<std::uint64_t>& work);
  void rebuild();
  /// Builds the near-wall list from the current positions and wall translations.
  void build_near_walls();
  /// Invalidates the near-wall list if a translating wall moved by a skin relative to a grain.
  void check_near_walls();
  void compute_forces();
  /// compute_forces() followed by the second half kick of the velocities, in one parallel
  /// region (used by step(); the same numbers as the two separately).
  void compute_forces_and_kick();
  /// Threads of the force loop: 1 for small systems (thread start-up would dominate), else all.
  int force_threads() const { return p.size() < kMinParallel ? 1 : threads_; }
  static constexpr std::size_t kMinParallel = 1024;

 private:
  void build_table();
  void sort_by_cell(const std::vector<std::size_t>& perm);
  // the phases of rebuild()
  void collect_active_contacts();
  struct CellGrid {
    Vec3 lo;
    double cell_m = 0;
    std::array<std::int64_t, 3> nd{1, 1, 1};
    std::int64_t ncell = 1;
  };
  CellGrid bin_into_cells();
  void sort_into_cells(const CellGrid& g);
  void index_active_contacts_by_row();
  void build_half_list(const CellGrid& g);
  void replay_walls();
  bool restored_ = false, replayed_ = false;
  double loaded_dt_s_ = 0;
  /// the body forces of body_force_ into eng_.body_f_N (cleared without a module)
  void evaluate_body_force();
  EngineState eng_;
  BodyForce body_force_;
  std::int64_t steps_ = 0, rebuilds_ = 0, dangerous_builds_ = 0, lost_count_ = 0;
  std::vector<std::uint64_t> lost_ids_;
  int threads_ = 1;
  ForceFn forces_ = nullptr;  ///< the force routine of prm.model
  double disp_bound_m_ = -1;  ///< dmax [m] of the current force evaluation (step()); < 0: unknown
  std::vector<MaterialPair> table_;
  int nmat_ = 0;
};

}  // namespace fj::granular
