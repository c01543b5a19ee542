// focusjet granular: the pair and wall force loops, one instantiation per contact model, and the
// registry mapping model names to them (the only place combinations are instantiated).
//
// One parallel region per force evaluation (compute_forces_t), each thread running the phases of
// its block of rows (BlockPass): cut_blocks (the row blocks from the group weights),
// apply_body_forces (gravity and the body-force module), pair_pass (the block's rows, backwards),
// wall_pass (the block's grains), wait_for_earlier_blocks (the one wait), merge_reactions (the
// reactions queued for this block by the earlier ones, from the nearest block back, then the
// held-back wall forces), half_kick_block (in System::step, the second half kick) and record_block
// (the next weights); ForceEval holds what the threads share and merges their sums afterwards.
// Every sum has an order fixed by the state, so the cut of the blocks changes no bit and the runs
// are bitwise equal across thread counts. Pair contacts of the models pair_batch.hpp covers go
// through its vectorised kernel (bitwise the scalar kernel).
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <thread>
#include <type_traits>
#include <vector>

#include "common/error.hpp"

#include "granular/integrate_simd.hpp"
#include "granular/pair_batch.hpp"
#include "granular/system.hpp"

namespace fj::granular {

namespace {

// The per-entry functions and lambdas are forced inline; a profiling build
// (-DFJ_DEM_PROFILE_PHASES, see bench/granular/callgrind_phases.sh) keeps them out of line, so
// callgrind counts each phase.
#ifdef FJ_DEM_PROFILE_PHASES
#define FJ_DEM_INLINE __attribute__((noinline))
#define FJ_DEM_PHASE __attribute__((noinline))
#else
#define FJ_DEM_INLINE __attribute__((always_inline))
#define FJ_DEM_PHASE
#endif

// A spin-wait step: a pause, and after a while a yield (more threads than cores).
inline void spin_pause(unsigned spin) {
  if (spin < 4096) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  } else {
    std::this_thread::yield();
  }
}

template <class M>
struct BatchTraits {
  static constexpr bool kBatched = false, kRoll = false, kCoh = false;
};
template <class Roll, class Coh>
struct BatchTraits<ContactModel<HertzNormal, MindlinTangential, Coh, Roll>> {
  static constexpr bool kRoll = std::is_same_v<Roll, EpsdRolling<true>>;
  static constexpr bool kCoh = std::is_same_v<Coh, SjkrCohesion>;
  /// the models pair_batch.hpp transcribes: rolling none/epsd2, cohesion none/sjkr
  static constexpr bool kBatched =
      (kRoll || std::is_same_v<Roll, NoRolling>)&&(kCoh || std::is_same_v<Coh, NoCohesion>);
};
template <class M>
inline constexpr bool kBatched = BatchTraits<M>::kBatched;
template <class M>
inline constexpr bool kRoll = BatchTraits<M>::kRoll;
template <class M>
inline constexpr bool kCoh = BatchTraits<M>::kCoh;

template <bool kR, bool kC, bool kE>
void batch_lanes(Batch& b, double dt_s) {
  if constexpr (kR && kC)
    kE ? batch_lanes_rs(b, dt_s) : batch_lanes_rs_untracked(b, dt_s);
  else if constexpr (kR)
    kE ? batch_lanes_rn(b, dt_s) : batch_lanes_rn_untracked(b, dt_s);
  else if constexpr (kC)
    kE ? batch_lanes_ns(b, dt_s) : batch_lanes_ns_untracked(b, dt_s);
  else
    kE ? batch_lanes_nn(b, dt_s) : batch_lanes_nn_untracked(b, dt_s);
}

using Clock = std::chrono::steady_clock;

// Fixed groups of kGroupRows rows, the same for any thread count: the blocks are cut at group
// boundaries and the dissipation is summed per group (in the loop's order within a group, then
// over the groups in order), so the sums do not depend on where the blocks are cut.
constexpr std::size_t kGroupShift = 6, kGroupRows = std::size_t{1} << kGroupShift;

// Row blocks: the groups are weighed by their rows (integration, ~6 far list entries), list
// entries, active contacts (~17 entries: ~20 with the energy bookkeeping, ~15 without),
// near-wall entries (~2: most are skipped by the wall-gap test) and grains with wall history
// (~120: queries, kernel and slots); thread t's block ends at the group boundary nearest to
// the share s_0 + ... + s_t of the total (ThreadBlocks::balance_share; equal shares when it is
// empty). Balance::time sets the shares from each thread's measured speed (weight per busy
// second, smoothed over steps), as LAMMPS's `balance ... weight time` does for domains: the
// two vCPUs of a shared machine can run at speeds that differ by up to 30 % and drift. The
// weights are fitted in the bench scene (docs/granular_engine.md). Where the blocks are cut
// changes no result: every sum is in an order fixed by the state alone.
constexpr std::size_t kRowWeight = 6, kContactWeight = 17, kWallWeight = 2,
                      kWallContactWeight = 120;

/// What the threads of one force evaluation share: the setup before the parallel region
/// (group weights, shares, the wall-gap skip's wall translations, per-thread counters) and the
/// sums after it (ForceEval::merge_into_system).
struct ForceEval {
  ForceEval(System& sys, EngineState& eng, bool kick_after);

  System& s;
  EngineState& es;  ///< the system's lists, histories and thread blocks
  const bool kick;
  const std::size_t n;
  const int T;
  const std::size_t TS;
  const double dt, ext;
  /// the energy bookkeeping (SystemParams::energy_tracking; the evaluations of init() and
  /// set_dt() always keep it, so the initial elastic energy is known): without it the
  /// vectorised pair path reads and writes only the springs and the dissipation is not summed
  /// (the scalar paths still compute it; nothing the forces use depends on it)
  const bool track;
  const std::size_t ng;                  ///< row groups
  std::vector<Dissipation> gdis, gwdis;  ///< per group: pair and wall dissipation
  std::vector<std::int64_t> lanes, skips;
  std::atomic<bool> overflow{false};
  const bool use_cand;
  /// the wall-gap skip applies; wall_move: how far each wall has translated since the near-wall
  /// build (inf: unknown)
  const bool gap_skip;
  std::vector<double> wall_move;
  std::vector<double> busy;
  std::vector<std::uint64_t> block_work;
  const bool by_time, clocked;
  Clock::time_point t_mark;  ///< (section times: thread 0 after each phase)
  /// this evaluation's group weights (those the threads took after their loops in the last one,
  /// ThreadBlocks::group_weight, or weighed in cut_blocks if there are none) and the next one's
  std::vector<std::uint64_t>& gw;
  std::vector<std::uint64_t>& gw_next;
  const bool weighed;
  std::vector<double> share_prefix;
  std::vector<std::atomic<int>> loops_done;  ///< per block: its loops are done

  /// The estimated work of group q from its rows, list entries, active contacts, near-wall
  /// entries and grains with wall contacts.
  std::uint64_t weigh(std::size_t q) const {
    const std::uint8_t* const on_c = es.nb.on.data();
    const std::uint8_t* const won_c = es.wall_on.data();
    const std::size_t* const nbs = es.nb.start.data();
    const std::size_t r0 = q * kGroupRows, r1 = std::min(n, r0 + kGroupRows);
    std::uint64_t c = 0;
    for (std::size_t k = nbs[r0]; k < nbs[r1]; ++k) c += on_c[k];
    std::uint64_t wc = 0;
    for (std::size_t k = r0; k < r1; ++k) wc += won_c[k];
    return kRowWeight * (r1 - r0) + (nbs[r1] - nbs[r0]) + kContactWeight * c +
           kWallWeight * (es.near.start[r1] - es.near.start[r0]) + kWallContactWeight * wc;
  }
  /// Thread 0 adds the time since the last mark to a timer section.
  void mark(int t, const char* section) {
    if (t != 0 || !s.timers) return;
    const auto now = Clock::now();
    s.timers->add(section, std::chrono::duration<double>(now - t_mark).count());
    t_mark = now;
  }
  /// After the parallel region: the weight buffers swap, the shares, busy times, dissipation
  /// (group by group, in order) and counters go to the system; throws on a wall-slot overflow.
  void merge_into_system();
};

ForceEval::ForceEval(System& sys, EngineState& eng, bool kick_after)
    : s(sys),
      es(eng),
      kick(kick_after),
      n(sys.p.size()),
      T(sys.force_threads()),
      TS(static_cast<std::size_t>(T)),
      dt(sys.prm.dt_s),
      ext(eng.nb.range_ext_m),
      track(sys.prm.energy_tracking || !kick_after),
      ng((n + kGroupRows - 1) / kGroupRows),
      gdis(track ? ng : 0),
      gwdis(track ? ng : 0),
      lanes(TS, 0),
      skips(TS, 0),
      use_cand(sys.candidates_valid()),
      gap_skip(sys.prm.wall_gap_skip && eng.near.gap_m.size() == eng.near.w.size() &&
               eng.near.x_gap.size() == n && eng.near.wall_ref_m.size() == sys.walls.size()),
      wall_move(sys.walls.size(), std::numeric_limits<double>::infinity()),
      busy(TS, 0.0),
      block_work(TS, 0),
      by_time(sys.prm.balance == Balance::time && T > 1),
      clocked(sys.timers != nullptr || by_time),
      t_mark(Clock::now()),
      gw(eng.team.group_weight[eng.team.weight_buf]),
      gw_next(eng.team.group_weight[eng.team.weight_buf ^ 1]),
      weighed(gw.size() == ng),
      share_prefix(TS + 1, 0.0),
      loops_done(TS) {
  if (gap_skip)
    for (std::size_t w = 0; w < s.walls.size(); ++w)
      if (es.near.wall_ref_m[w])
        if (const std::optional<Vec3> tr = s.walls[w]->translation_m())
          wall_move[w] = norm(*tr - *es.near.wall_ref_m[w]);
  if (es.team.pending.size() < TS * TS) es.team.pending.resize(TS * TS);
  if (es.team.wall_forces.size() < TS) es.team.wall_forces.resize(TS);
  if (T > 1) {
    if (!weighed) gw.assign(ng, 0);
    gw_next.resize(ng);
  } else {
    gw.clear();
    gw_next.clear();
  }
  const bool shares_set = es.team.balance_share.size() == TS;
  for (std::size_t b = 0; b < TS; ++b)
    share_prefix[b + 1] =
        share_prefix[b] + (shares_set ? es.team.balance_share[b] : 1.0 / static_cast<double>(TS));
  es.team.blocks.assign(TS + 1, 0);
  es.team.n_blocks = 0;
  for (auto& f : loops_done) f.store(0, std::memory_order_relaxed);
}

void ForceEval::merge_into_system() {
  if (T > 1) es.team.weight_buf ^= 1;
  if (by_time) s.update_balance(busy, block_work);
  if (s.timers) {
    if (es.team.busy_s.size() < busy.size()) es.team.busy_s.resize(busy.size(), 0.0);
    for (std::size_t t = 0; t < busy.size(); ++t) es.team.busy_s[t] += busy[t];
  }
  if (track) {
    for (const auto& d : gdis) es.dissipated += d;
    for (const auto& d : gwdis) es.dissipated += d;
  } else {
    es.energy_exact = false;
  }
  for (std::int64_t c : lanes) es.batched_lanes += c;
  for (std::int64_t c : skips) es.near.skips += c;
  if (overflow)
    throw RunRefused("a grain touches more than " + std::to_string(WallSlots::kCapacity) +
                     " wall features at once (WallSlots::kCapacity); the wall mesh is too fine "
                     "for the grain size");
}

/// One thread's part of a force evaluation: it owns a block of rows [i0, i1) and writes the
/// forces of its own grains: gravity, then the pair loop over its rows backwards: a grain's own
/// row (in reverse list order), then the reactions of the rows before it (j > i: half list) in
/// descending row order, those of its own block directly; the reactions on grains of later
/// blocks are queued for their owners, which add them after the wait, from the nearest block
/// back (still in descending row order); last, the grain's wall forces, summed apart in the wall
/// pass. So each grain's sum has the same order for any cut and any thread count, and the runs
/// are bitwise equal across thread counts. The phases, in the order compute_forces_t calls them.
template <class M>
class BlockPass {
 public:
  explicit BlockPass(ForceEval& e)
      : e_(e),
        s(e.s),
        es(e.es),
        P(e.s.p),
        t(omp_get_thread_num()),
        t_enter(e.clocked ? Clock::now() : Clock::time_point{}),
        TT(omp_get_num_threads()),  // (<= T if the runtime gives fewer)
        tt(static_cast<std::size_t>(t)),
        TTs(static_cast<std::size_t>(TT)),
        pend(es.team.pending.data() + tt * e.TS),
        on(es.nb.on.data()),
        rc(TTs + 1, e.n) {
    for (std::size_t u = 0; u < TTs; ++u) pend[u].clear();
    rc[0] = 0;
  }

  /// Cuts the row blocks by the group weights and the shares (weighing the groups first, all
  /// threads together, if the last evaluation left no weights): this thread's rows [i0, i1).
  void cut_blocks() {
    if (TT > 1) {
      if (!e_.weighed) {
        const auto ngs = static_cast<std::ptrdiff_t>(e_.ng);
#pragma omp for schedule(static)
        for (std::ptrdiff_t gi = 0; gi < ngs; ++gi)
          e_.gw[static_cast<std::size_t>(gi)] = e_.weigh(static_cast<std::size_t>(gi));
      }  // (implicit barrier: every thread sees all weights)
      std::uint64_t total = 0;
      for (std::uint64_t w : e_.gw) total += w;
      // block b ends at the first group whose prefix reaches share_prefix[b + 1] of the total
      std::uint64_t acc = 0;
      std::size_t gi = 0;
      for (std::size_t b = 1; b < TTs; ++b) {
        const double share = TTs == e_.TS ? e_.share_prefix[b] / e_.share_prefix[e_.TS]
                                          : static_cast<double>(b) / static_cast<double>(TTs);
        const double target = share * static_cast<double>(total);
        while (gi < e_.ng && static_cast<double>(acc) < target) acc += e_.gw[gi++];
        rc[b] = std::min(e_.n, gi * kGroupRows);
      }
      for (std::size_t q = rc[tt] >> kGroupShift; q < e_.ng && q * kGroupRows < rc[tt + 1]; ++q)
        my_work_ += e_.gw[q];
    }
    i0 = rc[tt];
    i1 = rc[tt + 1];
  }

  /// The block's forces start from gravity plus the body-force module's force (none on a lost
  /// grain; System::BodyForce), its torques from zero.
  void apply_body_forces() {
    const Vec3 g = s.prm.gravity_m_per_s2;
    if (es.body_f_N.empty()) {
      for (std::size_t i = i0; i < i1; ++i) {
        P.f_N[i] = P.lost[i] ? Vec3{} : P.m_kg[i] * g;
        P.t_Nm[i] = {};
      }
      return;
    }
    const Vec3* const fb = es.body_f_N.data();
    for (std::size_t i = i0; i < i1; ++i) {
      P.f_N[i] = P.lost[i] ? Vec3{} : P.m_kg[i] * g + fb[i];
      P.t_Nm[i] = {};
    }
  }

  /// The pair contacts of the block's rows, by the vectorised kernel where it covers the model
  /// (SystemParams::batched_pairs), else by the scalar one.
  void pair_pass() {
    cur_g_ = i1 > i0 ? (i1 - 1) >> kGroupShift : 0;
    gd_ = e_.gdis.data();
    if constexpr (kBatched<M>) {
      if (!s.prm.batched_pairs)
        scalar_rows();
      else if (e_.track)
        batched_rows<true>();
      else
        batched_rows<false>();
    } else {
      scalar_rows();
    }
    if (e_.track && i0 < i1) gd_[cur_g_] = d_;
    e_.lanes[tt] = n_lanes_;
    e_.mark(t, "pair forces");
  }

  /// Walls: the grains of the near-wall list in this block. A grain's wall forces are summed
  /// apart and added after all its pair reactions: now, unless an earlier block may hold a
  /// reaction on it (its slot is within NeighbourList::reach of the block's first row); then after
  /// those, in merge_reactions.
  void wall_pass() {
    d_ = Dissipation{};
    cur_g_ = i0 >> kGroupShift;
    gd_ = e_.gwdis.data();
    std::vector<WallHit> hits;
    std::vector<WallContact> old;
    std::vector<PendingForce>& wadd = es.team.wall_forces[tt];
    wadd.clear();
    const auto ngrains = static_cast<std::ptrdiff_t>(es.near.grains.size());
    const std::uint32_t* const ngr = es.near.grains.data();
    const std::ptrdiff_t g0 =
        std::lower_bound(ngr, ngr + ngrains, static_cast<std::uint32_t>(i0)) - ngr;
    const std::ptrdiff_t g1 =
        std::lower_bound(ngr, ngr + ngrains, static_cast<std::uint32_t>(i1)) - ngr;
    std::int64_t skips = 0;  // (counted here: the threads' counters share a cache line)
    for (std::ptrdiff_t g_i = g0; g_i < g1; ++g_i) {
      if (g_i + 4 < g1) __builtin_prefetch(es.wall_hist.data() + ngr[g_i + 4]);
      const std::size_t i = ngr[g_i];
      if (P.lost[i]) continue;
      dis_row(i);
      if (e_.gap_skip && !es.wall_on[i] && walls_out_of_reach(i)) {
        ++skips;
        continue;
      }
      wall_grain(i, hits, old, wadd);
    }
    e_.skips[tt] += skips;
    if (e_.track && i0 < i1) gd_[cur_g_] = d_;
    e_.mark(t, "walls");
  }

  /// The one wait, for the blocks before this one only: their queued reactions are complete once
  /// they have flagged the end of their pair and wall passes (release / acquire). Block 0 waits
  /// for nothing and goes on to its half kick while the later blocks still compute. (The walls
  /// come before it, so that one cut of the rows balances the pairs and the walls together: with
  /// a wait between them, each phase would wait for its slower thread.)
  void wait_for_earlier_blocks() {
    t_work_ = e_.clocked ? Clock::now() : Clock::time_point{};
    e_.loops_done[tt].store(1, std::memory_order_release);
    for (std::size_t u = 0; u < tt; ++u)
      for (unsigned spin = 0; e_.loops_done[u].load(std::memory_order_acquire) == 0; ++spin)
        spin_pause(spin);
    t_resume_ = e_.clocked ? Clock::now() : Clock::time_point{};
  }

  /// The reactions on this block's grains queued by the earlier blocks, from the nearest one back
  /// (for each grain: in descending row order, after those of its own block), then the wall
  /// forces held back by wall_pass.
  void merge_reactions() {
    const auto add_queued = [&](const std::vector<PendingForce>& queue) {
      for (const PendingForce& q : queue) add_force(q.j, q.f_N, q.t_Nm);
    };
    for (std::size_t u = tt; u-- > 0;) add_queued(es.team.pending[u * e_.TS + tt]);
    add_queued(es.team.wall_forces[tt]);
    e_.mark(t, "pair reactions");
  }

  /// The second half kick of velocity Verlet (System::step), this block's grains.
  void half_kick_block() {
    half_kick(P.v_m_per_s.data(), P.w_rad_s.data(), P.f_N.data(), P.t_Nm.data(), P.m_kg.data(),
              P.I_kg_m2.data(), P.lost.data(), i0, i1, 0.5 * e_.dt);
    e_.mark(t, "integrate");
  }

  /// The weights of this block's groups for the next evaluation, from the contacts and the wall
  /// contacts this thread has just found (its blocks start at group boundaries); the blocks, for
  /// the next step's first loop (System::step: the same grains per thread); the busy time.
  void record_block() {
    if (!e_.gw_next.empty())
      for (std::size_t q = i0 >> kGroupShift; q * kGroupRows < i1; ++q) e_.gw_next[q] = e_.weigh(q);
    es.team.blocks[tt] = i0;
    if (t == TT - 1) es.team.blocks[TTs] = i1;
    if (t == 0) es.team.n_blocks = TT;
    if (e_.clocked)  // this thread's busy time (without the waits at the barrier and the end)
      e_.busy[tt] = std::chrono::duration<double>(t_work_ - t_enter).count() +
                    std::chrono::duration<double>(Clock::now() - t_resume_).count();
    e_.block_work[tt] = my_work_;
  }

 private:
  // the dissipation per group: d_ holds the sum of group cur_g_ (its rows in loop order)
  FJ_DEM_INLINE void dis_row(std::size_t i) {
    if (!e_.track) return;
    const std::size_t q = i >> kGroupShift;
    if (q != cur_g_) {
      gd_[cur_g_] = d_;
      d_ = Dissipation{};
      cur_g_ = q;
    }
  }
  // a force and torque added to grain i of this block
  FJ_DEM_INLINE void add_force(std::size_t i, const Vec3& f, const Vec3& tq) {
    P.f_N[i] += f;
    P.t_Nm[i] += tq;
  }
  // a reaction on grain j > i: added now if j is in this block, else queued for its owner
  FJ_DEM_INLINE void react(std::size_t j, const Vec3& f, const Vec3& tq) {
    if (j < i1) {
      add_force(j, f, tq);
      return;
    }
    std::size_t b = tt + 1;
    while (j >= rc[b + 1]) ++b;
    pend[b].push_back({static_cast<std::uint32_t>(j), f, tq});
  }

  // One list entry k = (i, j) that passed the distance filter, by the scalar kernel.
  FJ_DEM_INLINE void scalar_entry(std::size_t i, std::size_t k) {
    const double dt = e_.dt;
    dis_row(i);
    const std::size_t j = es.nb.j[k];
    ContactState& st = es.nb.hist[k];
    const Vec3 xi = P.x_m[i];
    const double ri = P.r_m[i];
    const Vec3 dx = xi - P.x_m[j];
    const double rj = P.r_m[j];
    const double d2 = norm2(dx);
    if (P.lost[j]) {
      if (st.flags & ContactState::kActive) M::end(st, s.props(i, j), d_, dt);
      on[k] = 0;
      return;
    }
    const double dist = std::sqrt(d2);
    ContactInput in;
    in.n = dx / dist;
    in.delta_m = ri + rj - dist;
    const double li = ri - 0.5 * in.delta_m, lj = rj - 0.5 * in.delta_m;
    in.vc_m_per_s =
        P.v_m_per_s[i] - P.v_m_per_s[j] - cross(li * P.w_rad_s[i] + lj * P.w_rad_s[j], in.n);
    in.w_rel_rad_s = P.w_rad_s[i] - P.w_rad_s[j];
    in.ri_m = ri;
    in.rj_m = rj;
    in.dt_s = dt;
    // mix() inline (System::props is out of line): unused parts (the epsd rolling inertia)
    // are dropped at compile time; the same numbers bitwise
    const ContactProps cp =
        mix(s.material_pair(P.mat[i], P.mat[j]), Body{ri, P.m_kg[i], P.I_kg_m2[i]},
            Body{rj, P.m_kg[j], P.I_kg_m2[j]});
    ContactOutput out;
    const bool touching = M::compute(in, cp, st, out, d_);
    on[k] = (st.flags & ContactState::kActive) ? 1 : 0;
    if (!touching) return;
    const Vec3 tq = cross(in.n, out.force_N);  // torque lever -l n
    P.f_N[i] += out.force_N;
    P.t_Nm[i] += -li * tq + out.roll_torque_Nm;
    react(j, -out.force_N, -lj * tq - out.roll_torque_Nm);
  }

  // The list entries of row i that pass the distance filter (far and inactive entries are
  // skipped without reading their history), visit(k, j, dx, d2, rj) in reverse list order.
  template <class Visit>
  FJ_DEM_INLINE void row_entries(std::size_t i, Visit&& visit) {
    const std::size_t* const nbs = es.nb.start.data();
    const double ext = e_.ext;
    const Vec3 xi = P.x_m[i];
    const double ri = P.r_m[i];
    for (std::size_t k = nbs[i + 1]; k-- > nbs[i];) {
      const std::size_t j = es.nb.j[k];
      const Vec3 dx = xi - P.x_m[j];
      const double rj = P.r_m[j];
      const double cut = ri + rj + ext;
      const double d2 = norm2(dx);
      if (d2 >= cut * cut && !on[k]) continue;
      visit(k, j, dx, d2, rj);
    }
  }

  // Every entry of the block's rows (not lost) that passes the distance filter, in reverse list
  // order: visit(i, k, j, dx, d2, rj). (Backwards, so that the reactions a grain j gets from the
  // rows before it arrive in descending row order: first those of its own block, added
  // directly, then those of the earlier blocks, after the wait.) With a valid candidate list
  // only its entries are tested (the others cannot pass the filter; System::build_candidates).
  template <class Visit>
  FJ_DEM_INLINE void block_entries(Visit&& visit) {
    if (e_.use_cand) {
      candidate_entries(visit);
      return;
    }
    for (std::size_t i = i1; i-- > i0;) {
      if (P.lost[i]) continue;
      row_entries(i, [&](std::size_t k, std::size_t j, const Vec3& dx, double d2, double rj)
                         FJ_DEM_INLINE { visit(i, k, j, dx, d2, rj); });
    }
  }

  // block_entries over the candidate list, in chunks: the distance test of every candidate
  // without branches (its outcome is hard to predict), then the entries that pass it or are
  // active, in order (a scan of the pass bytes by words), prefetching their history.
  template <class Visit>
  FJ_DEM_INLINE void candidate_entries(Visit& visit) {
    const double ext = e_.ext;
    const bool track = e_.track;
    const std::uint32_t* const ck = es.nb.cand_k.data();
    const std::uint32_t* const ci = es.nb.cand_i.data();
    const std::uint32_t* const ce = ci + es.nb.cand_i.size();
    const std::size_t c0 =
        static_cast<std::size_t>(std::lower_bound(ci, ce, static_cast<std::uint32_t>(i0)) - ci);
    const std::size_t c1 =
        static_cast<std::size_t>(std::lower_bound(ci, ce, static_cast<std::uint32_t>(i1)) - ci);
    constexpr std::size_t kChunk = 512;
    alignas(8) std::uint8_t pass[kChunk + 8];
    std::uint16_t sel[kChunk];
    for (std::size_t c_end = c1; c_end > c0;) {
      const std::size_t m = std::min(kChunk, c_end - c0), cb = c_end - m;
      c_end = cb;
      for (std::size_t q = 0; q < m; ++q) {
        const std::size_t c = cb + q, i = ci[c], k = ck[c], j = es.nb.j[k];
        const Vec3 dx = P.x_m[i] - P.x_m[j];
        const double cut = P.r_m[i] + P.r_m[j] + ext;
        pass[q] = static_cast<std::uint8_t>((norm2(dx) >= cut * cut ? 0 : 1) | on[k]);
      }
      for (std::size_t q = m; q < m + 8; ++q) pass[q] = 0;
      std::size_t ns = 0;  // the chunk's passing entries, in order
      for (std::size_t q0 = 0; q0 < m; q0 += 8) {
        std::uint64_t w;
        std::memcpy(&w, pass + q0, 8);
        while (w) {
          sel[ns++] = static_cast<std::uint16_t>(q0 + (__builtin_ctzll(w) >> 3));
          w &= w - 1;
        }
      }
      constexpr std::size_t kAhead = 6;  // (history prefetch distance, entries)
      for (std::size_t q = ns; q-- > 0;) {
        if (q >= kAhead) {
          const char* h =
              reinterpret_cast<const char*>(es.nb.hist.data() + ck[cb + sel[q - kAhead]]);
          __builtin_prefetch(h);  // (the springs: the first cache line)
          if (track) __builtin_prefetch(h + sizeof(ContactState) - 1);
        }
        const std::size_t c = cb + sel[q];
        const std::size_t i = ci[c], k = ck[c];
        if (P.lost[i]) continue;
        const std::size_t j = es.nb.j[k];
        const Vec3 dx = P.x_m[i] - P.x_m[j];
        const double rj = P.r_m[j];
        visit(i, k, j, dx, norm2(dx), rj);
      }
    }
  }

  // the scalar kernel on every entry of the block
  void scalar_rows() {
    block_entries([&](std::size_t i, std::size_t k, std::size_t, const Vec3&, double, double)
                      FJ_DEM_INLINE { scalar_entry(i, k); });
  }

  // The vectorised path: the filter fills a structure-of-arrays batch, evaluated by the
  // vectorised kernel (pair_batch.hpp) and committed in list order (bitwise the scalar loop).
  // kE: with the energy bookkeeping; without it only the springs and the active flag are read
  // and written (the first cache line of the history and nb.on), the forces bitwise the same.
  template <bool kE>
  void batched_rows() {
    static thread_local Batch b;  // (a few kB per thread, kept)
    b.n = 0;
    // one grain material: every lane's material pair set once here
    const bool single_mat =
        es.grain_material >= 0 && static_cast<std::size_t>(es.grain_material) < s.materials.size();
    if (single_mat)
      for (int l = 0; l < Batch::kC; ++l)
        b.set_material(l, s.material_pair(es.grain_material, es.grain_material));
    block_entries([&](std::size_t i, std::size_t k, std::size_t j, const Vec3& dx, double d2,
                      double rj) FJ_DEM_INLINE {
      fill_lane<kE>(b, single_mat, i, k, j, dx, d2, rj);
      if (b.n == Batch::kC) flush_batch<kE>(b);
    });
    flush_batch<kE>(b);
  }

  // One entry that passed the filter into the next lane of the batch.
  template <bool kE>
  FJ_DEM_INLINE void fill_lane(Batch& b, bool single_mat, std::size_t i, std::size_t k,
                               std::size_t j, const Vec3& dx, double d2, double rj) {
    const Vec3& vi = P.v_m_per_s[i];
    const Vec3& wi = P.w_rad_s[i];
    const double ri = P.r_m[i], mi = P.m_kg[i];
    const int mati = P.mat[i];
    const int l = b.n++;
    b.k[l] = static_cast<std::uint32_t>(k);
    b.i[l] = static_cast<std::uint32_t>(i);
    b.j[l] = static_cast<std::uint32_t>(j);
    const ContactState& st = es.nb.hist[k];
    // (a radius unknown since a format-1 restart matters only to the bookkeeping)
    if constexpr (kE)
      b.special[l] = (P.lost[j] || (st.flags & ContactState::kRadiusUnknown)) ? 1 : 0;
    else
      b.special[l] = P.lost[j] ? 1 : 0;
    b.dx[l] = dx.x;
    b.dy[l] = dx.y;
    b.dz[l] = dx.z;
    b.d2[l] = d2;
    b.ri[l] = ri;
    b.rj[l] = rj;
    b.mi[l] = mi;
    b.mj[l] = P.m_kg[j];
    const Vec3 vij = vi - P.v_m_per_s[j];
    const Vec3& wj = P.w_rad_s[j];
    b.vx[l] = vij.x;
    b.vy[l] = vij.y;
    b.vz[l] = vij.z;
    b.wix[l] = wi.x;
    b.wiy[l] = wi.y;
    b.wiz[l] = wi.z;
    b.wjx[l] = wj.x;
    b.wjy[l] = wj.y;
    b.wjz[l] = wj.z;
    if (!single_mat) b.set_material(l, s.material_pair(mati, P.mat[j]));
    // (nb.on[k] is the active flag: System::sync_active)
    if constexpr (kE)
      b.act[l] = (st.flags & ContactState::kActive) ? 1.0 : 0.0;
    else
      b.act[l] = on[k] ? 1.0 : 0.0;
    b.sx[l] = st.shear_m.x;
    b.sy[l] = st.shear_m.y;
    b.sz[l] = st.shear_m.z;
    b.rx[l] = st.roll_torque_Nm.x;
    b.ry[l] = st.roll_torque_Nm.y;
    b.rz[l] = st.roll_torque_Nm.z;
    if constexpr (kE) {
      b.a[l] = st.a_m;
      b.ucoh[l] = st.u_coh_J;
      b.fprev[l] = st.f_coh_prev_N;
      b.delta[l] = st.delta_m;
      b.fn[l] = st.fn_N;
      b.ptx[l] = st.fdt_prev_N.x;
      b.pty[l] = st.fdt_prev_N.y;
      b.ptz[l] = st.fdt_prev_N.z;
    }
  }

  // The vectorised kernel on the batch's lanes, then their results committed in lane (list)
  // order: history, dissipation, forces and reactions (the special lanes and those the kernel
  // leaves to it by the scalar kernel).
  template <bool kE>
  FJ_DEM_PHASE void flush_batch(Batch& b) {
    batch_lanes<kRoll<M>, kCoh<M>, kE>(b, e_.dt);
    for (int l = 0; l < b.n; ++l) {
      const std::size_t k = b.k[l], i = b.i[l], j = b.j[l];
      if (b.special[l] || b.ok[l] == 0.0) {
        scalar_entry(i, k);
        continue;
      }
      ContactState& st = es.nb.hist[k];
      if constexpr (kE) dis_row(i);
      st.shear_m = {b.sx[l], b.sy[l], b.sz[l]};
      if constexpr (kRoll<M>) st.roll_torque_Nm = {b.rx[l], b.ry[l], b.rz[l]};
      if constexpr (kE) {
        if constexpr (kCoh<M>) {
          st.u_coh_J = b.ucoh[l];
          st.f_coh_prev_N = b.fprev[l];
        }
        st.delta_m = b.delta[l];
        st.e_el_J = b.eel[l];
        st.fn_N = b.fn[l];
        st.flags |= ContactState::kActive;
        st.a_m = b.a[l];
        st.fdt_prev_N = {b.ptx[l], b.pty[l], b.ptz[l]};
        d_.normal_damping += b.dn[l];
        d_.stiffness_change += b.dsc1[l];
        d_.sliding += b.dsl[l];
        d_.tangential_damping += b.dtd[l];
        d_.stiffness_change += b.dsc2[l];
        d_.rolling += b.drl[l];
      } else if (b.act[l] == 0.0) {
        st.flags |= ContactState::kActive;  // (the second line only for a new contact)
      }
      on[k] = 1;
      ++n_lanes_;
      const Vec3 f{b.fx[l], b.fy[l], b.fz[l]}, tj{b.tjx[l], b.tjy[l], b.tjz[l]};
      P.f_N[i] += f;
      P.t_Nm[i] += Vec3{b.tix[l], b.tiy[l], b.tiz[l]};
      react(j, -f, tj);
    }
    b.n = 0;
  }

  // The wall-gap skip of grain i (no wall history): no listed wall's candidate can reach it
  // (near.gap_m), so the queries would find no overlapping hit and its forces and (empty) slots
  // stay as they are.
  bool walls_out_of_reach(std::size_t i) const {
    const std::uint32_t q0 = es.near.start[i], q1 = es.near.start[i + 1];
    const double disp = norm(P.x_m[i] - es.near.x_gap[i]), lim = P.r_m[i] + s.cand_eps_m();
    bool far = true;
    for (std::uint32_t q = q0; q < q1 && far; ++q)
      far = es.near.gap_m[q] - e_.wall_move[es.near.w[q]] - disp >= lim;
    return far;
  }

  // The wall contacts of grain i: the queries of its listed walls, the kernel on each hit with
  // the history of the same (wall, feature), the ended contacts closed, the slots rewritten; its
  // wall force added now or held back in wadd (wall_pass).
  void wall_grain(std::size_t i, std::vector<WallHit>& hits, std::vector<WallContact>& old,
                  std::vector<PendingForce>& wadd) {
    const double dt = e_.dt;
    const std::uint32_t q0 = es.near.start[i], q1 = es.near.start[i + 1];
    Vec3 f{}, tq{};  // (this grain's wall forces and torques)
    bool touched = false;
    // the old contacts (usually none or one) are copied out; the new ones are written in place
    WallSlots& slots = es.wall_hist[i];
    old.assign(slots.c.begin(), slots.c.begin() + slots.n);
    int n_now = 0;
    std::array<bool, WallSlots::kCapacity> used{};
    const Vec3 xi = P.x_m[i];
    const double ri = P.r_m[i];
    for (std::uint32_t q = q0; q < q1; ++q) {
      const std::uint32_t w = es.near.w[q];
      hits.clear();
      if (es.near.cached[q])
        s.walls[w]->contacts_cached(xi, ri, es.near.skin_m,
                                    es.near.cand.data() + es.near.cand_start[q],
                                    es.near.cand_start[q + 1] - es.near.cand_start[q], hits);
      else
        s.walls[w]->contacts(xi, ri, es.near.skin_m, hits);
      for (const WallHit& hit : hits) {
        ContactState st;
        for (std::size_t k = 0; k < old.size(); ++k)
          if (!used[k] && old[k].wall == w && old[k].feature == hit.feature_id) {
            st = old[k].s;
            used[k] = true;
            break;
          }
        ContactInput in;
        in.n = hit.normal;
        in.delta_m = hit.overlap_m;
        const double li = ri - hit.overlap_m;
        in.vc_m_per_s = P.v_m_per_s[i] - li * cross(P.w_rad_s[i], in.n) - hit.wall_velocity_m_per_s;
        in.w_rel_rad_s = P.w_rad_s[i];
        in.ri_m = ri;
        in.rj_m = std::numeric_limits<double>::infinity();
        in.dt_s = dt;
        const ContactProps cp = mix(s.material_pair(P.mat[i], s.walls[w]->material()),
                                    Body{ri, P.m_kg[i], P.I_kg_m2[i]}, Body::wall());
        ContactOutput out;
        if (!M::compute(in, cp, st, out, d_)) continue;
        touched = true;
        f += out.force_N;
        tq += -li * cross(in.n, out.force_N) + out.roll_torque_Nm;
        if (n_now == WallSlots::kCapacity) {
          e_.overflow = true;
          continue;
        }
        slots.c[n_now++] = WallContact{w, hit.feature_id, st};
      }
    }
    for (std::size_t k = 0; k < old.size(); ++k)
      if (!used[k] && (old[k].s.flags & ContactState::kActive)) {
        ContactState st = old[k].s;
        M::end(st, s.wall_props(i, s.walls[old[k].wall]->material()), d_, dt);
      }
    if (e_.gap_skip && n_now == 0) {
      // no contact now: the distance bounds from here, for the skip of the next steps
      for (std::uint32_t q = q0; q < q1; ++q)
        if (es.near.cached[q])
          es.near.gap_m[q] = s.walls[es.near.w[q]]->candidates_distance_bound(
                                 xi, es.near.cand.data() + es.near.cand_start[q],
                                 es.near.cand_start[q + 1] - es.near.cand_start[q]) -
                             e_.wall_move[es.near.w[q]];
      es.near.x_gap[i] = xi;
    }
    // clear the slots that were freed (a restart file and readers see zeros past n)
    for (int k = n_now; k < slots.n; ++k) slots.c[k] = WallContact{};
    slots.n = n_now;
    es.wall_on[i] = n_now > 0 ? 1 : 0;
    if (touched) {
      if (i0 > 0 && i < i0 + es.nb.reach) {  // (an earlier block may hold a reaction on i)
        wadd.push_back({static_cast<std::uint32_t>(i), f, tq});
      } else {
        add_force(i, f, tq);
      }
    }
  }

  ForceEval& e_;
  System& s;
  EngineState& es;
  Particles& P;
  const int t;
  const Clock::time_point t_enter;
  const int TT;
  const std::size_t tt, TTs;
  std::vector<PendingForce>* const pend;  ///< this thread's queues, one per block
  std::uint8_t* const on;                 ///< NeighbourList::on
  std::vector<std::size_t> rc;            ///< rc[b]: the first row of block b (rc[TT] = n)
  std::size_t i0 = 0, i1 = 0;
  std::uint64_t my_work_ = 0;
  Dissipation d_;
  std::size_t cur_g_ = 0;
  Dissipation* gd_ = nullptr;
  std::int64_t n_lanes_ = 0;  ///< contacts evaluated by the vectorised kernel
  Clock::time_point t_work_, t_resume_;
};

/// One force evaluation (ForceFn) of contact model M: the threads cut the rows into blocks, each
/// runs its phases in one parallel region, and the sums go to the system.
template <class M>
void compute_forces_t(System& s, EngineState& es, bool kick) {
  ForceEval e(s, es, kick);
#pragma omp parallel num_threads(e.T)
  {
    BlockPass<M> b(e);
    b.cut_blocks();
    b.apply_body_forces();
    b.pair_pass();
    b.wall_pass();
    b.wait_for_earlier_blocks();
    b.merge_reactions();
    if (kick) b.half_kick_block();
    b.record_block();
  }
  e.merge_into_system();
}

template <class Roll, class Coh>
using HM = ContactModel<HertzNormal, MindlinTangential, Coh, Roll>;

const std::map<std::string, ForceFn>& table() {
  static const std::map<std::string, ForceFn> t = {
      {"hertz/mindlin/none/none", &compute_forces_t<HM<NoRolling, NoCohesion>>},
      {"hertz/mindlin/epsd2/none", &compute_forces_t<HM<EpsdRolling<true>, NoCohesion>>},
      {"hertz/mindlin/epsd/none", &compute_forces_t<HM<EpsdRolling<false>, NoCohesion>>},
      {"hertz/mindlin/none/sjkr", &compute_forces_t<HM<NoRolling, SjkrCohesion>>},
      {"hertz/mindlin/epsd2/sjkr", &compute_forces_t<HM<EpsdRolling<true>, SjkrCohesion>>},
      {"hertz/mindlin/epsd/sjkr", &compute_forces_t<HM<EpsdRolling<false>, SjkrCohesion>>},
      {"hertz/mindlin/none/jkr", &compute_forces_t<HM<NoRolling, JkrCohesion>>},
      {"hertz/mindlin/epsd2/jkr", &compute_forces_t<HM<EpsdRolling<true>, JkrCohesion>>},
      {"hertz/mindlin/epsd/jkr", &compute_forces_t<HM<EpsdRolling<false>, JkrCohesion>>},
  };
  return t;
}

}  // namespace

ForceFn find_model(const std::string& name) {
  auto it = table().find(name);
  return it == table().end() ? nullptr : it->second;
}

}  // namespace fj::granular
