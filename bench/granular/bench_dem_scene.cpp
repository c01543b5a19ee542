// focusjet side of the tube-scene benchmark (run_bench.sh): the dense settled packing of
// ../shared/anchors/dem-baseline (LIGGGHTS 3.8 deck in.bench.liggghts) run with the same physics:
// Hertz + Mindlin history + sjkr (cohesionEnergyDensity 1e-3 J/m3) + epsd2 rolling friction,
// glass E = 630 MPa, nu = 0.24, e = 0.2, mu = 0.5, mu_r = 0.05 for grains and walls (walls of the
// same material, not rigid, as LIGGGHTS' "type 1" meshes), gravity 9.81, dt = 0.2 Rayleigh time,
// skin 0.1 d, walls = meshes/tube.stl + meshes/bottom.stl (or --prim: analytic cylinder + plane).
// Prints one line "FOCUSJET key=value ..." for the script.
// --interleave R: the thread scaling measured in one process instead, R rounds of three chunks
// of --steps steps each (1 thread pinned to CPU 0, 1 thread pinned to CPU 1, then --threads 2
// threads on both; the order rotates by round, each chunk after a few untimed steps): one
// trajectory (bitwise the same for any thread count), chunks a fraction of a second apart, so a
// change of the machine's speed between separate runs does not enter. Prints a line per round
// and "INTERLEAVE ..." with the medians of the per-round scalings: against the mean of the two
// 1-thread rates (the expected rate of an unpinned 1-thread run; its ceiling is 2 whatever the
// speeds of the two vCPUs) and against each.
#include <omp.h>
#include <sched.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/granular/anchor_material.hpp"
#include "granular/mesh/lammps_data.hpp"
#include "granular/mesh/stl.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"

namespace {

double rss_bytes() {  // resident set size from /proc/self/status
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      double kb;
      f >> kb;
      return kb * 1024.0;
    }
    std::getline(f, key);
  }
  return 0.0;
}

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

[[noreturn]] void usage() {
  std::fprintf(stderr,
               "usage: bench_dem_scene --data settled_N20000.data[.gz] --meshes DIR "
               "[--steps 1000] [--warmup 100] [--threads 1] [--prim] [--timers] [--scalar] "
               "[--no-candidates] [--no-wall-skip] [--no-energy] [--balance time|work] [--model "
               "hertz/mindlin/epsd2/sjkr] [--interleave ROUNDS (with --threads 2)]\n");
  std::exit(2);
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size();
  return k == 0 ? 0.0 : k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

/// --interleave: see the top. The 1-thread chunks pin the calling (master) thread to their CPU;
/// the 2-thread chunks pin OpenMP thread t to CPU t (left floating, both threads were at times
/// put on one CPU for a whole chunk after a 1-thread chunk: half the rate).
int run_interleaved(fj::granular::System& sys, long rounds, long steps) {
  cpu_set_t all;
  CPU_ZERO(&all);
  if (sched_getaffinity(0, sizeof all, &all) != 0 || !CPU_ISSET(0, &all) || !CPU_ISSET(1, &all)) {
    std::fprintf(stderr, "bench_dem_scene: --interleave needs CPUs 0 and 1\n");
    return 1;
  }
  const auto pin = [&](int cpu) {  // the calling thread; cpu < 0: the process's mask again
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu < 0 ? 0 : cpu, &one);
    return sched_setaffinity(0, sizeof(cpu_set_t), cpu < 0 ? &all : &one) == 0;
  };
  const auto pin_team = [&]() {  // OpenMP thread t of a 2-thread team to CPU t
    int ok = 1;
#pragma omp parallel num_threads(2) reduction(min : ok)
    ok = pin(omp_get_thread_num()) ? 1 : 0;
    return ok == 1;
  };
  const double n = static_cast<double>(sys.p.size());
  constexpr long kSettle = 100;  // untimed steps after a change (the idle worker stops spinning)
  const auto chunk = [&](int threads, int cpu) {
    sys.set_threads(threads);
    if (!(threads == 1 ? pin(cpu) : pin_team()))
      throw std::runtime_error("sched_setaffinity failed");
    sys.run(kSettle);
    const auto t0 = std::chrono::steady_clock::now();
    sys.run(steps);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return n * static_cast<double>(steps) / s;  // particle-steps per second
  };
  std::vector<double> vs_mean, vs0, vs1;
  double sum1[2] = {0, 0}, sum2 = 0;
  for (long r = 0; r < rounds; ++r) {
    double rate[3] = {0, 0, 0};  // 1 thread on CPU 0, on CPU 1; 2 threads
    for (long k = 0; k < 3; ++k) {
      const long c = (k + r) % 3;
      rate[c] = c < 2 ? chunk(1, static_cast<int>(c)) : chunk(2, -1);
    }
    const double mean1 = 0.5 * (rate[0] + rate[1]);
    vs_mean.push_back(rate[2] / mean1);
    vs0.push_back(rate[2] / rate[0]);
    vs1.push_back(rate[2] / rate[1]);
    sum1[0] += rate[0];
    sum1[1] += rate[1];
    sum2 += rate[2];
    std::printf(
        "round %ld: 1 thread CPU 0 %.4e CPU 1 %.4e, 2 threads %.4e: scaling %.3f (against "
        "CPU 0 %.3f, CPU 1 %.3f)\n",
        r + 1, rate[0], rate[1], rate[2], vs_mean.back(), vs0.back(), vs1.back());
  }
  sys.set_threads(2);
#pragma omp parallel num_threads(2)
  pin(-1);
  const double R = static_cast<double>(rounds);
  std::printf(
      "INTERLEAVE N=%zu rounds=%ld steps_per_chunk=%ld rate1_cpu0=%.4e rate1_cpu1=%.4e "
      "rate2=%.4e scaling_median=%.3f scaling_vs_cpu0_median=%.3f "
      "scaling_vs_cpu1_median=%.3f scaling_min=%.3f scaling_max=%.3f\n",
      sys.p.size(), rounds, steps, sum1[0] / R, sum1[1] / R, sum2 / R, median_of(vs_mean),
      median_of(vs0), median_of(vs1), *std::min_element(vs_mean.begin(), vs_mean.end()),
      *std::max_element(vs_mean.begin(), vs_mean.end()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fj::granular;
  std::string data, meshes, model = "hertz/mindlin/epsd2/sjkr";
  long steps = 1000, warmup = 100;
  int threads = 1;
  bool prim = false, timers = false, scalar = false, no_cand = false, no_wall_skip = false,
       no_energy = false;
  Balance balance = Balance::time;
  long interleave = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage();
      return argv[++i];
    };
    if (a == "--data")
      data = val();
    else if (a == "--meshes")
      meshes = val();
    else if (a == "--steps")
      steps = std::stol(val());
    else if (a == "--warmup")
      warmup = std::stol(val());
    else if (a == "--threads")
      threads = std::stoi(val());
    else if (a == "--model")
      model = val();
    else if (a == "--prim")
      prim = true;
    else if (a == "--timers")
      timers = true;
    else if (a == "--scalar")
      scalar = true;
    else if (a == "--no-candidates")
      no_cand = true;
    else if (a == "--no-wall-skip")
      no_wall_skip = true;
    else if (a == "--no-energy")  // as the LIGGGHTS deck: no per-contact energy bookkeeping
      no_energy = true;
    else if (a == "--balance") {  // the row blocks by measured speed (default) or by work alone
      const std::string b = val();
      if (b != "time" && b != "work") usage();
      balance = b == "time" ? Balance::time : Balance::work;
    } else if (a == "--interleave")
      interleave = std::stol(val());
    else
      usage();
  }
  if (interleave < 0 || (interleave > 0 && threads != 2)) usage();
  if (data.empty() || (meshes.empty() && !prim) || steps <= 0 || warmup < 0 || threads < 1) usage();
  try {
    omp_set_num_threads(threads);
    const mesh::Packing pk = mesh::read_lammps_data(data);
    const double rss0 = rss_bytes();
    const Material glass = anchor_glass(pk.density_kg_per_m3.at(0));
    const double d = 45e-6, r = 0.5 * d;
    const double t_rayleigh = kPi * r *
                              std::sqrt(glass.density_kg_per_m3 / glass.shear_modulus_Pa()) /
                              (0.1631 * glass.poisson_ratio + 0.8766);
    SystemParams prm;
    prm.dt_s = 0.2 * t_rayleigh;
    prm.gravity_m_per_s2 = {0, 0, -9.81};
    prm.skin_m = 0.1 * d;
    prm.model = model;
    prm.batched_pairs = !scalar;
    prm.candidate_list = !no_cand;
    prm.wall_gap_skip = !no_wall_skip;
    prm.energy_tracking = !no_energy;
    prm.balance = balance;
    System sys(prm);
    sys.add_material(glass);
    for (std::size_t i = 0; i < pk.size(); ++i)
      sys.add_particle(static_cast<std::uint64_t>(pk.id[i]), pk.position_m[i],
                       pk.velocity_m_per_s[i], pk.omega_rad_per_s[i], 0.5 * pk.diameter_m[i], 0);
    if (prim) {
      sys.add_wall(std::make_unique<CylinderWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 10 * d));
      sys.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
    } else {
      mesh::MeshWallOptions ot, ob;
      ot.name = "tube.stl";
      ob.name = "bottom.stl";
      sys.add_wall(
          std::make_unique<mesh::TriangleMeshWall>(mesh::read_stl(meshes + "/tube.stl"), ot));
      sys.add_wall(
          std::make_unique<mesh::TriangleMeshWall>(mesh::read_stl(meshes + "/bottom.stl"), ob));
    }
    sys.init();
    sys.run(warmup);
    const double rss1 = rss_bytes();
    if (interleave > 0) return run_interleaved(sys, interleave, steps);
    const long rebuilds0 = static_cast<long>(sys.rebuilds());
    fj::Timers tm;  // --timers: section times of the timed loop on stderr
    if (timers) sys.timers = &tm;
    const double c0 = cpu_s();
    const auto w0 = std::chrono::steady_clock::now();
    sys.run(steps);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    const double cpu = cpu_s() - c0;
    const double n = static_cast<double>(pk.size());
    // FNV-1a over the bytes of positions, velocities, spins, forces, torques and the dissipation
    // (slot order): equal hashes = bitwise equal states
    std::uint64_t hash = 1469598103934665603ull;
    const auto mix_in = [&](const void* ptr, std::size_t len) {
      const auto* c = static_cast<const unsigned char*>(ptr);
      for (std::size_t q = 0; q < len; ++q) hash = (hash ^ c[q]) * 1099511628211ull;
    };
    for (const auto* v : {&sys.p.x_m, &sys.p.v_m_per_s, &sys.p.w_rad_s, &sys.p.f_N, &sys.p.t_Nm})
      mix_in(v->data(), v->size() * sizeof(Vec3));
    const std::uint64_t traj_hash = hash;  // (trajectories only: x, v, w, f, t)
    mix_in(&sys.dissipated(), sizeof(sys.dissipated()));
    std::printf(
        "FOCUSJET N=%zu threads=%d steps=%ld dt=%.6e model=%s walls=%s loop_s=%.4f cpu_s=%.4f "
        "psteps_per_s=%.4e psteps_per_cpu_s=%.4e bytes_per_particle=%.1f rebuilds=%ld "
        "contacts=%zu near_wall_entries=%zu neighbour_entries=%zu wall_candidates=%zu "
        "contacts_per_particle=%.3f kernel=%s batched_lanes=%ld candidates=%zu cand_builds=%ld "
        "wall_skips=%ld energy=%s balance=%s traj_hash=%016llx state_hash=%016llx\n",
        pk.size(), sys.threads(), steps, prm.dt_s, model.c_str(), prim ? "prim" : "mesh", wall_s,
        cpu, n * static_cast<double>(steps) / wall_s, n * static_cast<double>(steps) / cpu,
        (rss1 - rss0) / n, static_cast<long>(sys.rebuilds()) - rebuilds0, sys.n_contacts(),
        sys.engine().near.w.size(), sys.engine().nb.j.size(), sys.engine().near.cand.size(),
        static_cast<double>(sys.n_contacts()) / n, scalar ? "scalar" : "batched",
        static_cast<long>(sys.engine().batched_lanes),
        sys.engine().nb.cand_tau_m >= 0 ? sys.engine().nb.cand_k.size() : 0,
        static_cast<long>(sys.engine().nb.cand_builds), static_cast<long>(sys.engine().near.skips),
        no_energy ? "off" : "on", balance == Balance::time ? "time" : "work",
        static_cast<unsigned long long>(traj_hash), static_cast<unsigned long long>(hash));
    if (timers) {
      std::fprintf(stderr, "%s\n", tm.table().c_str());
      // load balance of the force regions: busy time per thread (up to the end barrier)
      double mx = 0, sum = 0;
      for (double b : sys.engine().team.busy_s) {
        mx = std::max(mx, b);
        sum += b;
      }
      std::fprintf(stderr, "force-region busy time per thread [s]:");
      for (double b : sys.engine().team.busy_s) std::fprintf(stderr, " %.4f", b);
      if (sum > 0)
        std::fprintf(stderr, "  imbalance max/mean %.3f\n",
                     mx * static_cast<double>(sys.engine().team.busy_s.size()) / sum);
      if (!sys.engine().team.balance_share.empty()) {
        std::fprintf(stderr, "work shares of the row blocks at the end:");
        for (double b : sys.engine().team.balance_share) std::fprintf(stderr, " %.3f", b);
        std::fprintf(stderr, "\n");
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_scene: %s\n", e.what());
    return 1;
  }
  return 0;
}
