// focusjet granular: DEM system (see system.hpp).
#include "granular/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "common/error.hpp"
#include "granular/integrate_simd.hpp"

namespace fj::granular {

namespace {
/// v[k] = v[perm[k]], through the build's second array of the type (scratch, which then holds
/// v's old array: kept for the next build, no page faults), the copy split over the threads.
template <class T>
void permute(std::vector<T>& v, const std::vector<std::size_t>& perm, std::vector<T>& scratch,
             int threads) {
  scratch.resize(perm.size());
  const auto n = static_cast<std::ptrdiff_t>(perm.size());
  T* const out = scratch.data();
  const T* const in = v.data();
  const std::size_t* const pk = perm.data();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::ptrdiff_t k = 0; k < n; ++k) out[k] = in[pk[k]];
  v.swap(scratch);
}

/// Rows [r0, r1) of n split in contiguous chunks over TT threads: thread t's chunk (the same
/// split in every phase of a build, so that their parts concatenate in row order).
std::pair<std::size_t, std::size_t> row_chunk(std::size_t n, int t, int TT) {
  return {n * static_cast<std::size_t>(t) / static_cast<std::size_t>(TT),
          n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(TT)};
}

/// v[k] = v[perm[k]] for the wall slots, in place by cycles: no second 1.2 kB per grain (a fresh
/// array of tens of MB would be page-faulted in at every rebuild, most of the rebuild's time).
/// A slot holds zeros past its n contacts (forces.cpp clears the freed ones), so a move copies
/// the source's contacts and clears what the destination held past them: the cost goes with
/// the grains that touch a wall, not with all of them. The result is that of permute() above.
void permute_slots(std::vector<WallSlots>& v, const std::vector<std::size_t>& perm) {
  const auto move = [](WallSlots& dst, const WallSlots& src) {  // (both zero past their n)
    for (int q = 0; q < WallSlots::kCapacity; ++q) {
      const auto u = static_cast<std::size_t>(q);
      if (q < src.n)
        dst.c[u] = src.c[u];
      else if (q < dst.n)
        dst.c[u] = WallContact{};
      else
        break;
    }
    dst.n = src.n;
  };
  std::vector<std::uint8_t> done(perm.size(), 0);
  WallSlots tmp;
  const WallSlots empty;
  for (std::size_t s = 0; s < perm.size(); ++s) {
    if (done[s] || perm[s] == s) continue;
    move(tmp, v[s]);
    std::size_t k = s;
    for (; perm[k] != s; k = perm[k]) {
      move(v[k], v[perm[k]]);
      done[k] = 1;
    }
    move(v[k], tmp);
    done[k] = 1;
    move(tmp, empty);
  }
}
}  // namespace

System::System(SystemParams params) : prm(std::move(params)) {}
System::~System() = default;

int System::add_material(const Material& m) {
  materials.push_back(m);
  return static_cast<int>(materials.size()) - 1;
}

void System::add_particle(std::uint64_t id, Vec3 x, Vec3 v, Vec3 w, double r, int material) {
  if (id >= (1ull << 32)) throw std::invalid_argument("particle id must be < 2^32");
  if (material < 0 || material >= static_cast<int>(materials.size()))
    throw std::invalid_argument("unknown material index");
  if (!(r > 0) || !std::isfinite(r)) throw std::invalid_argument("particle radius must be > 0");
  const double m = materials[material].density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
  p.id.push_back(id);
  p.x_m.push_back(x);
  p.v_m_per_s.push_back(v);
  p.w_rad_s.push_back(w);
  p.f_N.push_back({});
  p.t_Nm.push_back({});
  p.r_m.push_back(r);
  p.m_kg.push_back(m);
  p.I_kg_m2.push_back(0.4 * m * r * r);
  p.mat.push_back(material);
  p.lost.push_back(0);
  eng_.wall_hist.push_back({});
  eng_.wall_on.push_back(0);
  eng_.near.valid = false;
}

void System::add_wall(std::unique_ptr<Wall> w) {
  if (w->material() < 0 || w->material() >= static_cast<int>(materials.size()))
    throw std::invalid_argument("wall " + w->name() + ": unknown material index");
  walls.push_back(std::move(w));
  eng_.near.valid = false;
}

void System::build_table() {
  nmat_ = static_cast<int>(materials.size());
  table_.resize(static_cast<std::size_t>(nmat_ * nmat_));
  for (int a = 0; a < nmat_; ++a)
    for (int b = 0; b < nmat_; ++b) table_[a * nmat_ + b] = mix(materials[a], materials[b]);
}

ContactProps System::props(std::size_t i, std::size_t j) const {
  return mix(material_pair(p.mat[i], p.mat[j]), Body{p.r_m[i], p.m_kg[i], p.I_kg_m2[i]},
             Body{p.r_m[j], p.m_kg[j], p.I_kg_m2[j]});
}
ContactProps System::wall_props(std::size_t i, int wall_material) const {
  return mix(material_pair(p.mat[i], wall_material), Body{p.r_m[i], p.m_kg[i], p.I_kg_m2[i]},
             Body::wall());
}

void System::init() {
  if (materials.empty()) throw std::invalid_argument("no material");
  forces_ = find_model(prm.model);
  if (!forces_) throw std::invalid_argument("unknown contact model '" + prm.model + "'");
  build_table();
  threads_ = std::max(1, omp_get_max_threads());
  double rmin = 1e300, rmax = 0;
  for (double r : p.r_m) {
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
  }
  if (p.size() == 0) rmin = rmax = 0;
  // JKR: a neck survives to the pull-off separation; the list and wall queries must see it.
  eng_.nb.range_ext_m = 0;
  if (prm.model.find("/jkr") != std::string::npos && rmax > 0) {
    for (int a = 0; a < nmat_; ++a)
      for (int b = 0; b < nmat_; ++b) {
        ContactProps c = mix(material_pair(a, b), Body{rmax, 1, 1}, Body::wall());
        if (c.W_J_per_m2 > 0)
          eng_.nb.range_ext_m = std::max(eng_.nb.range_ext_m, -jkr_pulloff_overlap(c));
      }
  }
  if (prm.skin_m <= 0) prm.skin_m = 0.2 * rmin;
  if (prm.skin_m < 3.0 * eng_.nb.range_ext_m) prm.skin_m = 3.0 * eng_.nb.range_ext_m;
  eng_.near.skin_m = eng_.nb.range_ext_m * 1.01;
  if (!restored_) {
    rebuild();
    rebuilds_ = 0;
    compute_forces();
  } else if (prm.dt_s == loaded_dt_s_) {
    replay_walls();
  }
}

void System::replay_walls() {
  // walls were built at t = 0: replay their prescribed motion to the restored time
  for (std::int64_t k = 0; k < steps_; ++k)
    for (auto& w : walls) w->advance(static_cast<double>(k) * prm.dt_s, prm.dt_s);
  replayed_ = true;
}

void System::set_dt(double dt_s) {
  if (restored_) {
    if (dt_s != loaded_dt_s_)
      throw RunRefused("the restart file was written with dt = " + std::to_string(loaded_dt_s_) +
                       " s, this case gives dt = " + std::to_string(dt_s) +
                       " s; a restart keeps dt");
    prm.dt_s = dt_s;
    if (!replayed_) replay_walls();
    return;
  }
  prm.dt_s = dt_s;
  for (auto& h : eng_.nb.hist) h = ContactState{};
  for (auto& w : eng_.wall_hist) w = WallSlots{};
  sync_active();
  eng_.dissipated = Dissipation{};
  eng_.energy_exact = true;
  compute_forces();
}

void System::sort_by_cell(const std::vector<std::size_t>& perm) {
  ListBuildScratch& sc = eng_.scratch;
  const int T = force_threads();
  permute(p.id, perm, sc.u64, T);
  permute(p.x_m, perm, sc.vec3, T);
  permute(p.v_m_per_s, perm, sc.vec3, T);
  permute(p.w_rad_s, perm, sc.vec3, T);
  permute(p.f_N, perm, sc.vec3, T);
  permute(p.t_Nm, perm, sc.vec3, T);
  permute(p.r_m, perm, sc.real, T);
  permute(p.m_kg, perm, sc.real, T);
  permute(p.I_kg_m2, perm, sc.real, T);
  permute(p.mat, perm, sc.i32, T);
  permute(p.lost, perm, sc.u8, T);
  permute_slots(eng_.wall_hist, perm);
  if (eng_.wall_on.size() == perm.size()) permute(eng_.wall_on, perm, sc.u8, T);
}

void System::rebuild() {
  ScopedTimerOpt timer(timers, "list build");
  for (auto& gw : eng_.team.group_weight)
    gw.clear();  // (weighed afresh by the next force evaluation)
  collect_active_contacts();
  const CellGrid grid = bin_into_cells();
  sort_into_cells(grid);
  index_active_contacts_by_row();
  build_half_list(grid);
  sync_grain_flags();
  eng_.nb.x_ref = p.x_m;
  ++rebuilds_;
  eng_.near.valid = false;  // slots were re-sorted: rebuilt by the next compute_forces()
}

/// The active contacts of the old list (slots i < j, in list order) with their histories, into
/// scratch.act_*: they follow the grains through the re-sort (a contact is a pair of grains, i.e.
/// of stable ids). Read from nb.on, the pair loop's mirror of the active flags.
void System::collect_active_contacts() {
  if (eng_.nb.on.size() != eng_.nb.hist.size()) sync_active();
  ListBuildScratch& sc = eng_.scratch;
  const NeighbourList& nb = eng_.nb;
  const std::size_t rows = nb.start.empty() ? 0 : nb.start.size() - 1;
  const int T = force_threads();
  sc.act_offset.assign(static_cast<std::size_t>(T) + 1, 0);
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num(), TT = omp_get_num_threads();
    const auto [r0, r1] = row_chunk(rows, t, TT);
    std::size_t count = 0;
    if (r1 > r0)
      for (std::size_t k = nb.start[r0]; k < nb.start[r1]; ++k) count += nb.on[k];
    sc.act_offset[static_cast<std::size_t>(t) + 1] = count;
#pragma omp barrier
#pragma omp single
    {
      std::partial_sum(sc.act_offset.begin(), sc.act_offset.end(), sc.act_offset.begin());
      sc.act_i.resize(sc.act_offset.back());
      sc.act_j.resize(sc.act_offset.back());
      sc.act_hist.resize(sc.act_offset.back());
    }
    std::size_t q = sc.act_offset[static_cast<std::size_t>(t)];
    for (std::size_t i = r0; i < r1; ++i)
      for (std::size_t k = nb.start[i]; k < nb.start[i + 1]; ++k)
        if (nb.on[k]) {
          sc.act_i[q] = static_cast<std::uint32_t>(i);
          sc.act_j[q] = nb.j[k];
          sc.act_hist[q] = nb.hist[k];
          ++q;
        }
  }
}

/// The cell grid over the grains still in the domain (cells of the list's cutoff, grown if a
/// sparse cloud would make too many), and each slot's cell in scratch.cid.
System::CellGrid System::bin_into_cells() {
  const std::size_t n = p.size();
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double rmax = 0;
  std::size_t nact = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.lost[i]) continue;
    ++nact;
    const Vec3& x = p.x_m[i];
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    rmax = std::max(rmax, p.r_m[i]);
  }
  CellGrid g;
  g.cell_m = 2.0 * rmax + prm.skin_m + eng_.nb.range_ext_m;
  if (nact == 0) lo = hi = {};
  g.lo = lo;
  auto dims = [&](double c) {
    return std::array<std::int64_t, 3>{
        std::max<std::int64_t>(1, static_cast<std::int64_t>((hi.x - lo.x) / c) + 1),
        std::max<std::int64_t>(1, static_cast<std::int64_t>((hi.y - lo.y) / c) + 1),
        std::max<std::int64_t>(1, static_cast<std::int64_t>((hi.z - lo.z) / c) + 1)};
  };
  g.nd = dims(g.cell_m);
  // a sparse cloud (a grain far away) must not blow the grid up: grow cells instead
  const double max_cells = 4.0 * static_cast<double>(nact) + 64.0;
  while (static_cast<double>(g.nd[0]) * static_cast<double>(g.nd[1]) *
             static_cast<double>(g.nd[2]) >
         max_cells) {
    g.cell_m *= 1.5;
    g.nd = dims(g.cell_m);
  }
  g.ncell = g.nd[0] * g.nd[1] * g.nd[2];
  // Cell layers in z, from the top when gravity points down: the dense bottom (more contacts, the
  // bottom wall) goes to the last row block. A block waits only for the reactions queued by the
  // blocks before it (forces.cpp), so the slower pair and wall phase of the bottom overlaps the
  // second half kick of the blocks above instead of holding them up.
  const bool top_first = prm.gravity_m_per_s2.z < 0;
  std::vector<std::int64_t>& cid = eng_.scratch.cid;
  cid.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (p.lost[i]) {
      cid[i] = g.ncell;
      continue;
    }
    const Vec3& x = p.x_m[i];
    const std::int64_t cx =
        std::min(g.nd[0] - 1, static_cast<std::int64_t>((x.x - lo.x) / g.cell_m));
    const std::int64_t cy =
        std::min(g.nd[1] - 1, static_cast<std::int64_t>((x.y - lo.y) / g.cell_m));
    std::int64_t cz = std::min(g.nd[2] - 1, static_cast<std::int64_t>((x.z - lo.z) / g.cell_m));
    if (top_first) cz = g.nd[2] - 1 - cz;
    cid[i] = (cz * g.nd[1] + cy) * g.nd[0] + cx;
  }
  return g;
}

/// Counting sort of the slots by cell (stable): the grains re-sorted in cell order, the cell
/// starts in scratch.cstart and the old slot of each new one in scratch.perm.
void System::sort_into_cells(const CellGrid& g) {
  const std::size_t n = p.size();
  ListBuildScratch& sc = eng_.scratch;
  sc.cstart.assign(static_cast<std::size_t>(g.ncell) + 2, 0);
  for (std::size_t i = 0; i < n; ++i) ++sc.cstart[static_cast<std::size_t>(sc.cid[i]) + 1];
  std::partial_sum(sc.cstart.begin(), sc.cstart.end(), sc.cstart.begin());
  sc.perm.resize(n);
  sc.fill.assign(sc.cstart.begin(), sc.cstart.end());
  for (std::size_t i = 0; i < n; ++i) sc.perm[sc.fill[static_cast<std::size_t>(sc.cid[i])]++] = i;
  sort_by_cell(sc.perm);
  permute(sc.cid, sc.perm, sc.i64, force_threads());
}

/// The active contacts by new row (the lower new slot), CSR in scratch.act_start: partner slot
/// and active entry.
void System::index_active_contacts_by_row() {
  const std::size_t n = p.size();
  ListBuildScratch& sc = eng_.scratch;
  sc.inv.resize(n);
  for (std::size_t k = 0; k < n; ++k) sc.inv[sc.perm[k]] = static_cast<std::uint32_t>(k);
  const std::size_t na = sc.act_i.size();
  sc.act_start.assign(n + 1, 0);
  for (std::size_t a = 0; a < na; ++a)
    ++sc.act_start[std::min(sc.inv[sc.act_i[a]], sc.inv[sc.act_j[a]]) + 1];
  for (std::size_t i = 0; i < n; ++i) sc.act_start[i + 1] += sc.act_start[i];
  sc.act_pos.assign(sc.act_start.begin(), sc.act_start.end() - 1);
  sc.act_row.resize(na);
  for (std::size_t a = 0; a < na; ++a) {
    const std::uint32_t x = sc.inv[sc.act_i[a]], y = sc.inv[sc.act_j[a]];
    sc.act_row[sc.act_pos[std::min(x, y)]++] = {std::max(x, y), static_cast<std::uint32_t>(a)};
  }
}

/// The half list: j > i within the cutoff r_i + r_j + skin (+ JKR neck range), each entry with
/// its history if the pair was active (else a fresh one), nb.on and nb.reach with it. Rows are
/// split in contiguous chunks over the threads: each finds its rows' entries, then writes them
/// at their place in the list (the same list for any thread count).
void System::build_half_list(const CellGrid& g) {
  const std::size_t n = p.size();
  ListBuildScratch& sc = eng_.scratch;
  NeighbourList& nb = eng_.nb;
  const int T = force_threads();
  sc.part_j.resize(static_cast<std::size_t>(T));
  sc.part_src.resize(static_cast<std::size_t>(T));
  sc.part_gap.resize(static_cast<std::size_t>(T));
  sc.part_reach.assign(static_cast<std::size_t>(T), 0);
  sc.row_len.resize(n);
  nb.start.resize(n + 1);
  const auto& nd = g.nd;
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num(), TT = omp_get_num_threads();
    const auto [r0, r1] = row_chunk(n, t, TT);
    // (each thread's arrays are taken out for the build: the vector objects of neighbouring
    // threads share a cache line, which every push_back would otherwise pass between the cores)
    const auto ut = static_cast<std::size_t>(t);
    std::vector<std::uint32_t> lj = std::move(sc.part_j[ut]), ls = std::move(sc.part_src[ut]);
    std::vector<double> lg = std::move(sc.part_gap[ut]);
    lj.clear();
    ls.clear();
    lg.clear();
    std::size_t reach = 0;
    for (std::size_t i = r0; i < r1; ++i) {
      const std::size_t before = lj.size();
      if (!p.lost[i]) {
        const std::int64_t c = sc.cid[i];
        const std::int64_t cx = c % nd[0], cy = (c / nd[0]) % nd[1], cz = c / (nd[0] * nd[1]);
        for (std::int64_t dz = -1; dz <= 1; ++dz)
          for (std::int64_t dy = -1; dy <= 1; ++dy)
            for (std::int64_t dx = -1; dx <= 1; ++dx) {
              const std::int64_t x = cx + dx, y = cy + dy, z = cz + dz;
              if (x < 0 || y < 0 || z < 0 || x >= nd[0] || y >= nd[1] || z >= nd[2]) continue;
              const auto cc = static_cast<std::size_t>((z * nd[1] + y) * nd[0] + x);
              for (std::size_t j = std::max(sc.cstart[cc], i + 1); j < sc.cstart[cc + 1]; ++j) {
                const double cut = p.r_m[i] + p.r_m[j] + prm.skin_m + nb.range_ext_m;
                const double d2 = norm2(p.x_m[i] - p.x_m[j]);
                if (d2 < cut * cut) {
                  lj.push_back(static_cast<std::uint32_t>(j));
                  lg.push_back(std::sqrt(d2) - ((p.r_m[i] + nb.range_ext_m) + p.r_m[j]));
                  std::uint32_t src = ListBuildScratch::kNone;
                  for (std::uint32_t q = sc.act_start[i]; q < sc.act_start[i + 1]; ++q)
                    if (sc.act_row[q].first == j) {
                      src = sc.act_row[q].second;
                      break;
                    }
                  ls.push_back(src);
                  reach = std::max(reach, j - i);
                }
              }
            }
      }
      sc.row_len[i] = lj.size() - before;
    }
    sc.part_reach[static_cast<std::size_t>(t)] = reach;
#pragma omp barrier
#pragma omp single
    {
      nb.start[0] = 0;
      for (std::size_t i = 0; i < n; ++i) nb.start[i + 1] = nb.start[i] + sc.row_len[i];
      nb.j.resize(nb.start[n]);
      nb.hist.resize(nb.start[n]);
      nb.on.resize(nb.start[n]);
      nb.gap_ref_m.resize(nb.start[n]);
      nb.reach = 0;
      for (std::size_t r : sc.part_reach) nb.reach = std::max(nb.reach, r);
    }
    const std::size_t k0 = nb.start[r0];
    for (std::size_t e = 0; e < lj.size(); ++e) {
      nb.j[k0 + e] = lj[e];
      const std::uint32_t src = ls[e];
      nb.hist[k0 + e] = src == ListBuildScratch::kNone ? ContactState{} : sc.act_hist[src];
      nb.on[k0 + e] = src == ListBuildScratch::kNone ? 0 : 1;
      nb.gap_ref_m[k0 + e] = lg[e];
    }
    sc.part_j[ut] = std::move(lj);
    sc.part_src[ut] = std::move(ls);
    sc.part_gap[ut] = std::move(lg);
  }
}

void System::build_candidates(double tau_m) {
  ScopedTimerOpt timer(timers, "candidate list");
  const std::size_t n = p.size();
  if (eng_.nb.on.size() != eng_.nb.hist.size() || eng_.wall_on.size() != eng_.wall_hist.size())
    sync_active();
  NeighbourList& nb = eng_.nb;
  ListBuildScratch& sc = eng_.scratch;
  const std::size_t rows = std::min(n, nb.start.empty() ? 0 : nb.start.size() - 1);
  const int T = force_threads();
  if (nb.gap_ref_m.size() != nb.j.size()) take_reference_gaps();
  sc.part_cand_k.resize(static_cast<std::size_t>(T));
  sc.part_cand_i.resize(static_cast<std::size_t>(T));
  sc.part_offset.assign(static_cast<std::size_t>(T) + 1, 0);
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num(), TT = omp_get_num_threads();
    const auto [r0, r1] = row_chunk(rows, t, TT);
    const auto ut = static_cast<std::size_t>(t);  // (taken out: see build_half_list)
    std::vector<std::uint32_t> ck = std::move(sc.part_cand_k[ut]),
                               ci = std::move(sc.part_cand_i[ut]);
    ck.clear();
    ci.clear();
    const double* const gap = nb.gap_ref_m.data();
    const std::uint8_t* const on = nb.on.data();
    for (std::size_t i = r0; i < r1; ++i)
      for (std::size_t k = nb.start[i]; k < nb.start[i + 1]; ++k)
        if (gap[k] <= tau_m || on[k]) {
          ck.push_back(static_cast<std::uint32_t>(k));
          ci.push_back(static_cast<std::uint32_t>(i));
        }
    sc.part_offset[static_cast<std::size_t>(t) + 1] = ck.size();
#pragma omp barrier
#pragma omp single
    {
      std::partial_sum(sc.part_offset.begin(), sc.part_offset.end(), sc.part_offset.begin());
      nb.cand_k.resize(sc.part_offset.back());
      nb.cand_i.resize(sc.part_offset.back());
    }
    const auto at = static_cast<std::ptrdiff_t>(sc.part_offset[static_cast<std::size_t>(t)]);
    std::copy(ck.begin(), ck.end(), nb.cand_k.begin() + at);
    std::copy(ci.begin(), ci.end(), nb.cand_i.begin() + at);
    sc.part_cand_k[ut] = std::move(ck);
    sc.part_cand_i[ut] = std::move(ci);
  }
  nb.cand_tau_m = tau_m;
  ++nb.cand_builds;
}

void System::take_reference_gaps() {
  NeighbourList& nb = eng_.nb;
  nb.gap_ref_m.resize(nb.j.size());
  const auto rows =
      static_cast<std::ptrdiff_t>(std::min(p.size(), nb.start.empty() ? 0 : nb.start.size() - 1));
#pragma omp parallel for schedule(static) num_threads(force_threads())
  for (std::ptrdiff_t i = 0; i < rows; ++i) {
    const Vec3 xi = nb.x_ref[i];
    const double ri = p.r_m[i] + nb.range_ext_m;
    for (std::size_t k = nb.start[i]; k < nb.start[i + 1]; ++k) {
      const std::uint32_t j = nb.j[k];
      nb.gap_ref_m[k] = std::sqrt(norm2(xi - nb.x_ref[j])) - (ri + p.r_m[j]);
    }
  }
}

void System::sync_active() {
  eng_.nb.reach = 0;
  for (std::size_t i = 0; i + 1 < eng_.nb.start.size(); ++i)
    for (std::size_t k = eng_.nb.start[i]; k < eng_.nb.start[i + 1]; ++k)
      eng_.nb.reach = std::max<std::size_t>(eng_.nb.reach, eng_.nb.j[k] - i);
  eng_.nb.on.resize(eng_.nb.hist.size());
  for (std::size_t k = 0; k < eng_.nb.hist.size(); ++k)
    eng_.nb.on[k] = (eng_.nb.hist[k].flags & ContactState::kActive) ? 1 : 0;
  sync_grain_flags();
}

void System::sync_grain_flags() {
  eng_.nb.cand_tau_m = -1;  // the active flags may have changed outside the pair loop
  eng_.grain_material = p.mat.empty() ? -1 : p.mat[0];
  for (int m : p.mat)
    if (m != eng_.grain_material) eng_.grain_material = -1;
  eng_.wall_on.resize(eng_.wall_hist.size());
  for (std::size_t i = 0; i < eng_.wall_hist.size(); ++i)
    eng_.wall_on[i] = eng_.wall_hist[i].n > 0 ? 1 : 0;
}

void System::build_near_walls() {
  const std::size_t n = p.size(), nw = walls.size();
  for (auto& gw : eng_.team.group_weight)
    gw.clear();  // (weighed afresh by the next force evaluation)
  eng_.near.wall_ref_m.assign(nw, std::nullopt);
  if (prm.near_wall_list)
    for (std::size_t w = 0; w < nw; ++w) eng_.near.wall_ref_m[w] = walls[w]->translation_m();
  // reach: the force query's (eng_.near.skin_m) plus more than the largest relative displacement of
  // a grain and a wall allowed before the next refresh (see check_near_walls and the rebuild
  // trigger: both keep it below the skin)
  const double reach_skin = eng_.near.skin_m + 1.1 * prm.skin_m;
  // per grain and wall: listed?, and the wall's candidate cache (a mesh: its triangles in reach).
  // Rows are split in contiguous chunks over the threads, each filling flat arrays that are
  // concatenated in row order (the same list for any thread count, no per-grain allocation).
  struct alignas(64) Part {  // (a cache line of its own: the threads push into their parts)
    std::vector<std::uint32_t> n_listed;  // per row of the chunk
    std::vector<std::uint32_t> w, cand_len, cand;
    std::vector<std::uint8_t> cached;
    std::vector<double> gap;  // the entries' distance bounds (eng_.near.gap_m)
  };
  const int T = force_threads();
  std::vector<Part> parts(static_cast<std::size_t>(T));
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num(), TT = omp_get_num_threads();
    const std::size_t r0 = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(TT);
    const std::size_t r1 = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(TT);
    Part& pt = parts[static_cast<std::size_t>(t)];
    std::vector<WallHit> hits;
    for (std::size_t i = r0; i < r1; ++i) {
      std::uint32_t listed = 0;
      if (!p.lost[i])
        for (std::size_t w = 0; w < nw; ++w) {
          bool mark = true, cached = false;
          const std::size_t c0 = pt.cand.size();
          if (eng_.near.wall_ref_m[w]) {
            if (walls[w]->candidates(p.x_m[i], p.r_m[i], reach_skin, pt.cand)) {
              cached = true;
              mark = pt.cand.size() > c0;
            } else {
              hits.clear();
              walls[w]->contacts(p.x_m[i], p.r_m[i], reach_skin, hits);
              mark = !hits.empty();
            }
          }
          if (!mark) continue;
          ++listed;
          pt.gap.push_back(cached ? walls[w]->candidates_distance_bound(
                                        p.x_m[i], pt.cand.data() + c0, pt.cand.size() - c0)
                                  : -std::numeric_limits<double>::infinity());
          pt.w.push_back(static_cast<std::uint32_t>(w));
          pt.cached.push_back(cached ? 1 : 0);
          pt.cand_len.push_back(static_cast<std::uint32_t>(pt.cand.size() - c0));
        }
      pt.n_listed.push_back(listed);
    }
  }
  eng_.near.start.assign(n + 1, 0);
  eng_.near.w.clear();
  eng_.near.grains.clear();
  eng_.near.cached.clear();
  eng_.near.cand_start.assign(1, 0);
  eng_.near.cand.clear();
  eng_.near.gap_m.clear();
  std::size_t i = 0;
  for (const Part& pt : parts) {
    std::size_t q = 0;
    for (std::uint32_t listed : pt.n_listed) {
      eng_.near.start[i] = static_cast<std::uint32_t>(eng_.near.w.size());
      for (std::uint32_t e = 0; e < listed; ++e, ++q) {
        eng_.near.w.push_back(pt.w[q]);
        eng_.near.gap_m.push_back(pt.gap[q]);
        eng_.near.cached.push_back(pt.cached[q]);
        eng_.near.cand_start.push_back(eng_.near.cand_start.back() + pt.cand_len[q]);
      }
      // a grain with old wall contacts but no listed wall is visited once to end them
      if (listed > 0 || (i < eng_.wall_on.size() && eng_.wall_on[i]))
        eng_.near.grains.push_back(static_cast<std::uint32_t>(i));
      ++i;
    }
    eng_.near.cand.insert(eng_.near.cand.end(), pt.cand.begin(), pt.cand.end());
  }
  eng_.near.start[n] = static_cast<std::uint32_t>(eng_.near.w.size());
  eng_.near.x_ref = p.x_m;
  eng_.near.x_gap = p.x_m;
  eng_.near.valid = true;
  ++eng_.near.builds;
}

void System::check_near_walls() {
  if (!eng_.near.valid) return;
  if (eng_.near.wall_ref_m.size() != walls.size() || eng_.near.x_ref.size() != p.size()) {
    eng_.near.valid = false;
    return;
  }
  // A grain not listed for wall w was farther than r + wall_skin + 1.1 skin from it at the build.
  // Static walls: the grain has moved by less than the skin since (two half-skin bounds of the
  // rebuild trigger). A translating wall: refresh once some grain has moved by 0.9 skin relative
  // to it.
  const double lim = 0.9 * prm.skin_m;
  const auto ni = static_cast<std::ptrdiff_t>(p.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!eng_.near.wall_ref_m[w]) continue;
    const std::optional<Vec3> tr = walls[w]->translation_m();
    if (!tr) {
      eng_.near.valid = false;
      return;
    }
    const Vec3 dw = *tr - *eng_.near.wall_ref_m[w];
    if (dw.x == 0 && dw.y == 0 && dw.z == 0) continue;
    double m2 = 0;
#pragma omp parallel for schedule(static) num_threads(force_threads()) reduction(max : m2)
    for (std::ptrdiff_t i = 0; i < ni; ++i)
      if (!p.lost[i]) m2 = std::max(m2, norm2(p.x_m[i] - eng_.near.x_ref[i] - dw));
    if (m2 > lim * lim) {
      eng_.near.valid = false;
      return;
    }
  }
}

void System::compute_forces() {
  disp_bound_m_ = -1;  // (outside step(): every list entry is filtered)
  if (eng_.nb.on.size() != eng_.nb.hist.size() || eng_.wall_on.size() != eng_.wall_hist.size()) {
    sync_active();
    eng_.near.valid = false;  // eng_.near.grains includes the grains holding wall history
  }
  if (!eng_.near.valid || eng_.near.start.size() != p.size() + 1) build_near_walls();
  evaluate_body_force();
  forces_(*this, eng_, false);
}

void System::compute_forces_and_kick() {
  if (eng_.nb.on.size() != eng_.nb.hist.size() || eng_.wall_on.size() != eng_.wall_hist.size()) {
    sync_active();
    eng_.near.valid = false;
  }
  if (!eng_.near.valid || eng_.near.start.size() != p.size() + 1) build_near_walls();
  evaluate_body_force();
  forces_(*this, eng_, true);
}

void System::evaluate_body_force() {
  if (!body_force_) {
    eng_.body_f_N.clear();
    return;
  }
  eng_.body_f_N.assign(p.size(), Vec3{});
  body_force_(*this, eng_.body_f_N);
  if (eng_.body_f_N.size() != p.size())
    throw std::logic_error("the body-force module resized its force array (" +
                           std::to_string(eng_.body_f_N.size()) + " for " +
                           std::to_string(p.size()) + " grains)");
}

void System::step() {
  const std::size_t n = p.size();
  const double dt = prm.dt_s, h = 0.5 * dt;
  const auto ni = static_cast<std::ptrdiff_t>(n);
  const int T = force_threads();
  // half kick, drift, leak detector and the largest displacement since the list build in one
  // parallel loop (a grain that leaves the domain does not count: it is frozen below)
  double dmax2 = 0;
  if (eng_.team.leaving.size() < static_cast<std::size_t>(T))
    eng_.team.leaving.resize(static_cast<std::size_t>(T));
  for (auto& l : eng_.team.leaving)
    l.clear();  // (also the lists of threads the runtime may not start)
  {
    ScopedTimerOpt t(timers, "integrate");
    const bool dc = prm.domain_check;
    const Vec3 &a = prm.domain_min_m, &b = prm.domain_max_m;
#pragma omp parallel num_threads(T) reduction(max : dmax2)
    {
      const int th = omp_get_thread_num(), TT = omp_get_num_threads();
      std::vector<std::uint32_t>& out = eng_.team.leaving[static_cast<std::size_t>(th)];
      // each thread a contiguous ascending range, so the lists in thread order are in slot
      // order: the grains of its block of the last force evaluation (if the partition fits)
      std::ptrdiff_t r0 = ni * th / TT, r1 = ni * (th + 1) / TT;
      if (eng_.team.n_blocks == TT && eng_.team.blocks.size() == static_cast<std::size_t>(TT) + 1 &&
          eng_.team.blocks[static_cast<std::size_t>(TT)] == n) {
        r0 = static_cast<std::ptrdiff_t>(eng_.team.blocks[static_cast<std::size_t>(th)]);
        r1 = static_cast<std::ptrdiff_t>(eng_.team.blocks[static_cast<std::size_t>(th) + 1]);
      }
      const auto i0 = static_cast<std::size_t>(r0), i1 = static_cast<std::size_t>(r1);
      kick_drift(p.x_m.data(), p.v_m_per_s.data(), p.w_rad_s.data(), p.f_N.data(), p.t_Nm.data(),
                 p.m_kg.data(), p.I_kg_m2.data(), p.lost.data(), i0, i1, h, dt);
      if (dc)
        for (std::size_t i = i0; i < i1; ++i) {
          const Vec3& x = p.x_m[i];
          if (!p.lost[i] &&
              !(x.x >= a.x && x.y >= a.y && x.z >= a.z && x.x <= b.x && x.y <= b.y && x.z <= b.z))
            out.push_back(static_cast<std::uint32_t>(i));
        }
      // (a grain leaving now does not count: it is frozen below)
      dmax2 = std::max(dmax2, max_displacement2(p.x_m.data(), eng_.nb.x_ref.data(), p.lost.data(),
                                                i0, i1, out.data(), out.size()));
    }
  }
  {
    ScopedTimerOpt t(timers, "walls");
    for (auto& w : walls) w->advance(t_s, dt);
  }
  ++steps_;
  t_s = static_cast<double>(steps_) * dt;
  for (int th = 0; th < T; ++th)
    for (std::uint32_t i : eng_.team.leaving[static_cast<std::size_t>(th)]) {
      p.lost[i] = 1;
      ++lost_count_;
      lost_ids_.push_back(p.id[i]);
      p.v_m_per_s[i] = {};
      p.w_rad_s[i] = {};
      p.f_N[i] = {};
      p.t_Nm[i] = {};
    }
  {
    ScopedTimerOpt t(timers, "neighbour");
    const double dmax = std::sqrt(dmax2), margin = prm.skin_m - eng_.nb.range_ext_m;
    double bound = dmax;
    if (2.0 * dmax > margin) {
      if (dmax > margin) ++dangerous_builds_;
      rebuild();
      bound = 0;  // (x_ref = x now)
    }
    check_near_walls();
    // candidates for this and the next steps, retaken once 2 dmax has grown past the threshold:
    // 2 dmax plus a margin of a quarter of the skin (at 169k grains the pair loop took the same
    // time as with a sixteenth, with a quarter of the takes)
    if (prm.candidate_list) {
      if (eng_.nb.cand_tau_m < 2.0 * bound + cand_eps_m()) {
        build_candidates(2.0 * bound + prm.skin_m / 4.0 + cand_eps_m());
      }
      disp_bound_m_ = bound;
    }
  }
  compute_forces_and_kick();
  disp_bound_m_ = -1;
}

void System::update_balance(const std::vector<double>& busy_s,
                            const std::vector<std::uint64_t>& work) {
  constexpr double kRate = 0.1;  // (a time constant of ten steps)
  const std::size_t T = busy_s.size();
  if (T < 2 || work.size() != T) return;
  std::vector<double> v(T);
  double sum = 0;
  for (std::size_t t = 0; t < T; ++t) {
    if (work[t] == 0 || !(busy_s[t] > 0)) return;  // (an empty block or no clock: nothing learnt)
    v[t] = static_cast<double>(work[t]) / busy_s[t];
    sum += v[t];
  }
  if (eng_.team.balance_share.size() != T)
    eng_.team.balance_share.assign(T, 1.0 / static_cast<double>(T));
  for (std::size_t t = 0; t < T; ++t)
    eng_.team.balance_share[t] += kRate * (v[t] / sum - eng_.team.balance_share[t]);
}

Energies System::energies() const {
  Energies e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.lost[i]) continue;
    e.kinetic += 0.5 * p.m_kg[i] * norm2(p.v_m_per_s[i]);
    e.rotational += 0.5 * p.I_kg_m2[i] * norm2(p.w_rad_s[i]);
    e.gravitational -= p.m_kg[i] * dot(prm.gravity_m_per_s2, p.x_m[i]);
  }
  e.exact = eng_.energy_exact;
  if (!eng_.energy_exact) return e;
  for (const auto& s : eng_.nb.hist)
    if (s.flags & ContactState::kActive) e.elastic += s.e_el_J;
  for (const auto& w : eng_.wall_hist)
    for (int k = 0; k < w.n; ++k) e.elastic += w.c[k].s.e_el_J;
  e.dissipated = eng_.dissipated;
  return e;
}

std::size_t System::n_contacts() const {
  std::size_t c = 0;
  for (const auto& s : eng_.nb.hist) c += (s.flags & ContactState::kActive) ? 1 : 0;
  for (const auto& w : eng_.wall_hist) c += static_cast<std::size_t>(w.n);
  return c;
}

std::ptrdiff_t System::index_of(std::uint64_t id) const {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

const ContactState* System::pair_state(std::uint64_t a, std::uint64_t b) const {
  std::ptrdiff_t i = index_of(a), j = index_of(b);
  if (i < 0 || j < 0 || eng_.nb.start.size() != p.size() + 1) return nullptr;
  if (i > j) std::swap(i, j);
  for (std::size_t k = eng_.nb.start[i]; k < eng_.nb.start[i + 1]; ++k)
    if (eng_.nb.j[k] == static_cast<std::uint32_t>(j)) return &eng_.nb.hist[k];
  return nullptr;
}

const ContactState* System::wall_state(std::uint64_t id) const {
  const std::ptrdiff_t i = index_of(id);
  if (i < 0 || eng_.wall_hist[i].n == 0) return nullptr;
  return &eng_.wall_hist[i].c[0].s;
}

}  // namespace fj::granular
