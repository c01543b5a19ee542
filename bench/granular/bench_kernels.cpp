// Google Benchmark of the DEM pair kernel (granular/contact.hpp): ns per pair interaction of
// ContactModel<HertzNormal, MindlinTangential, Cohesion, Rolling>::compute, the geometry of the
// pair (normal, overlap, contact-point velocity) formed as in the engine's pair loop.
//
// 4096 glass pairs (45 um, E 630 MPa, e 0.2, mu 0.5, mu_r 0.05; sjkr k 1e-3 J/m3 or JKR
// W 1e-3 J/m2) in contact with overlaps 1e-4..1e-2 R and random relative velocities up to
// 0.1 m/s; each iteration evaluates every pair once and carries its history (shear, rolling
// torque), so springs load, reach the Coulomb / rolling limits and slide as in a dense packing.
// The counter time_per_pair is the CPU time per pair evaluation (e.g. 75n = 75 ns).
//
//   cmake --build build --target bench_granular_kernels &&
//   build/bench/granular/bench_granular_kernels
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "granular/contact.hpp"
#include "granular/pair_batch.hpp"

namespace {

using namespace fj::granular;

struct PairData {
  std::vector<Vec3> xi, xj, vi, vj, wi, wj;
  std::vector<ContactProps> props;
  std::vector<ContactState> st;
};

PairData make_pairs(std::size_t n, double W, double k_coh) {
  Material m;
  m.work_of_adhesion_J_per_m2 = W;
  m.cohesion_energy_density_J_per_m3 = k_coh;
  const double r = 22.5e-6, mass = m.density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
  const Body b{r, mass, 0.4 * mass * r * r};
  const ContactProps cp = mix(mix(m, m), b, b);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), lo(-4, -2);
  PairData d;
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 dir{u(rng), u(rng), u(rng)};
    dir = dir / norm(dir);
    const double overlap = r * std::pow(10.0, lo(rng));
    d.xi.push_back(Vec3{});
    d.xj.push_back(-(2 * r - overlap) * dir);
    d.vi.push_back(0.05 * Vec3{u(rng), u(rng), u(rng)});
    d.vj.push_back(0.05 * Vec3{u(rng), u(rng), u(rng)});
    d.wi.push_back((0.05 / r) * Vec3{u(rng), u(rng), u(rng)});
    d.wj.push_back((0.05 / r) * Vec3{u(rng), u(rng), u(rng)});
    d.props.push_back(cp);
    d.st.emplace_back();
  }
  return d;
}

template <class Model>
void BM_PairKernel(benchmark::State& state, double W, double k_coh) {
  const std::size_t n = 4096;
  PairData d = make_pairs(n, W, k_coh);
  const double dt = 4.8e-8, r = 22.5e-6;
  Dissipation e;
  Vec3 sum_f, sum_t;
  for (auto _ : state) {
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 dx = d.xi[k] - d.xj[k];
      const double dist = std::sqrt(norm2(dx));
      ContactInput in;
      in.n = dx / dist;
      in.delta_m = 2 * r - dist;
      const double li = r - 0.5 * in.delta_m, lj = li;
      in.vc_m_per_s = d.vi[k] - d.vj[k] - cross(li * d.wi[k] + lj * d.wj[k], in.n);
      in.w_rel_rad_s = d.wi[k] - d.wj[k];
      in.ri_m = r;
      in.rj_m = r;
      in.dt_s = dt;
      ContactOutput out;
      if (Model::compute(in, d.props[k], d.st[k], out, e)) {
        sum_f += out.force_N;
        sum_t += -li * cross(in.n, out.force_N) + out.roll_torque_Nm;
      }
    }
    benchmark::DoNotOptimize(sum_f);
    benchmark::DoNotOptimize(sum_t);
    benchmark::ClobberMemory();
  }
  // seconds per pair evaluation (printed with an SI prefix, e.g. "75n" s = 75 ns)
  state.counters["time_per_pair"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(n));
}

template <class Roll, class Coh>
using HM = ContactModel<HertzNormal, MindlinTangential, Coh, Roll>;

void BM_hertz_mindlin(benchmark::State& s) {
  BM_PairKernel<HM<NoRolling, NoCohesion>>(s, 0.0, 0.0);
}
void BM_hertz_mindlin_epsd2(benchmark::State& s) {
  BM_PairKernel<HM<EpsdRolling<true>, NoCohesion>>(s, 0.0, 0.0);
}
void BM_hertz_mindlin_epsd2_sjkr(benchmark::State& s) {
  BM_PairKernel<HM<EpsdRolling<true>, SjkrCohesion>>(s, 0.0, 1e-3);
}
void BM_hertz_mindlin_epsd2_jkr(benchmark::State& s) {
  BM_PairKernel<HM<EpsdRolling<true>, JkrCohesion>>(s, 1e-3, 0.0);
}
// The vectorised kernel of the engine's pair loop (pair_batch.hpp): one batch of Batch::kC lanes
// (the pairs above, the histories carried from call to call) evaluated in place, as the pair loop
// does with its one batch per thread (in L1). time_per_pair: CPU time per lane.
template <void (*Kernel)(Batch&, double)>
void BM_BatchKernel(benchmark::State& state, double k_coh) {
  PairData d = make_pairs(Batch::kC, 0.0, k_coh);
  const double dt = 4.8e-8, r = 22.5e-6;
  const ContactProps& cp = d.props[0];
  Material m;  // (the material of make_pairs)
  m.cohesion_energy_density_J_per_m3 = k_coh;
  const MaterialPair mp = mix(m, m);
  Batch b;
  b.n = Batch::kC;
  for (int l = 0; l < Batch::kC; ++l) {
    const auto k = static_cast<std::size_t>(l);
    const Vec3 dx = d.xi[k] - d.xj[k], v = d.vi[k] - d.vj[k];
    b.dx[l] = dx.x;
    b.dy[l] = dx.y;
    b.dz[l] = dx.z;
    b.d2[l] = norm2(dx);
    b.ri[l] = b.rj[l] = r;
    b.mi[l] = b.mj[l] = 2.0 * cp.m_kg;
    b.vx[l] = v.x;
    b.vy[l] = v.y;
    b.vz[l] = v.z;
    b.wix[l] = d.wi[k].x;
    b.wiy[l] = d.wi[k].y;
    b.wiz[l] = d.wi[k].z;
    b.wjx[l] = d.wj[k].x;
    b.wjy[l] = d.wj[k].y;
    b.wjz[l] = d.wj[k].z;
    b.set_material(l, mp);
    b.act[l] = b.a[l] = b.sx[l] = b.sy[l] = b.sz[l] = b.rx[l] = b.ry[l] = b.rz[l] = 0.0;
    b.ucoh[l] = b.fprev[l] = b.delta[l] = b.fn[l] = b.ptx[l] = b.pty[l] = b.ptz[l] = 0.0;
  }
  for (auto _ : state) {
    Kernel(b, dt);
    for (int l = 0; l < Batch::kC; ++l) b.act[l] = b.ok[l];  // (the commit's active flag)
    benchmark::DoNotOptimize(b);
    benchmark::ClobberMemory();
  }
  state.counters["time_per_pair"] = benchmark::Counter(
      static_cast<double>(Batch::kC),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * Batch::kC);
}
void BM_batched_hertz_mindlin(benchmark::State& s) {
  BM_BatchKernel<&batch_lanes_nn>(s, 0.0);
}
void BM_batched_hertz_mindlin_epsd2_sjkr(benchmark::State& s) {
  BM_BatchKernel<&batch_lanes_rs>(s, 1e-3);
}
// without the energy bookkeeping (SystemParams::energy_tracking = false)
void BM_batched_hertz_mindlin_untracked(benchmark::State& s) {
  BM_BatchKernel<&batch_lanes_nn_untracked>(s, 0.0);
}
void BM_batched_hertz_mindlin_epsd2_sjkr_untracked(benchmark::State& s) {
  BM_BatchKernel<&batch_lanes_rs_untracked>(s, 1e-3);
}

BENCHMARK(BM_hertz_mindlin);
BENCHMARK(BM_hertz_mindlin_epsd2);
BENCHMARK(BM_hertz_mindlin_epsd2_sjkr);
BENCHMARK(BM_hertz_mindlin_epsd2_jkr);
BENCHMARK(BM_batched_hertz_mindlin);
BENCHMARK(BM_batched_hertz_mindlin_epsd2_sjkr);
BENCHMARK(BM_batched_hertz_mindlin_untracked);
BENCHMARK(BM_batched_hertz_mindlin_epsd2_sjkr_untracked);

}  // namespace

BENCHMARK_MAIN();
