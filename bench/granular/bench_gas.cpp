// Cost of the pore gas (granular/gas/coupling.hpp) against the DEM step, on a bed of N grains
// (default 20000) of 45 um in a tube 20 grains across (a touching simple-cubic lattice with 1 %
// jitter, moving onto the bottom at 0.77 m/s: the impact): wall seconds per DEM step without the
// gas, and with it at the coupling interval n (default 100): the gas's time per DEM step, split
// into its gas steps (deposit, drag law, CHOLMOD solve, forces) and the per-step impulse; the grid
// nr x nz (default 5 x one cell per 2 grains of twice the bed height). The two runs alternate in
// blocks, so their ratios are what counts on a shared machine.
//   bench_gas [N] [n] [nr] [nz]   (OMP_NUM_THREADS sets the DEM threads)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "granular/gas/coupling.hpp"
#include "granular/lattice_bed.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"

using namespace fj::granular;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::unique_ptr<System> make_bed(int n, double d, double R) {
  return falling_lattice_bed(n, d, R, -0.77, 1, 30);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int every = argc > 2 ? std::atoi(argv[2]) : 100;
  const int nr = argc > 3 ? std::atoi(argv[3]) : 5, nz_arg = argc > 4 ? std::atoi(argv[4]) : 0;
  if (n < 1 || every < 1 || nr < 1 || nz_arg < 0) {
    std::fprintf(stderr, "usage: bench_gas [N] [interval] [nr] [nz]\n");
    return 2;
  }
  const double d = 45e-6, R = 10 * d;
  auto dry = make_bed(n, d, R), wet = make_bed(n, d, R);
  double top = 0;
  for (const Vec3& x : wet->p.x_m) top = std::max(top, x.z);
  gas::CouplingParams cp;
  const double H = 2 * top;
  const int nz = nz_arg > 0 ? nz_arg : static_cast<int>(H / (2 * d));
  cp.grid = gas::AxiGrid(nr, nz, R, 0.0, H);
  cp.exchange.grain_diameter_m = d;
  cp.interval_steps = every;
  gas::GasCoupling gc(cp);
  double dem_s = 0, wet_s = 0, gas_s = 0, exch_s = 0;
  std::int64_t exch = 0;
  int steps = 0;
  for (int block = 0; block < 4; ++block) {
    auto t0 = Clock::now();
    dry->run(every);
    dem_s += since(t0);
    t0 = Clock::now();
    for (int k = 0; k < every; ++k) {
      wet->step();
      const auto t1 = Clock::now();
      const std::int64_t e0 = gc.exchanges();
      gc.after_step(*wet);
      const double t = since(t1);
      gas_s += t;
      if (gc.exchanges() > e0 && e0 > 0) {  // (the first exchange only deposits)
        exch_s += t;
        ++exch;
      }
    }
    wet_s += since(t0);
    steps += every;
  }
  dem_s /= steps;
  wet_s /= steps;
  gas_s /= steps;
  const double imp_s = gas_s - exch_s / steps;
  std::printf(
      "N %zu, grid %d x %d, interval %d steps, %zu contacts: DEM step %.3f ms (dry), "
      "%.3f ms (with gas); gas %.3f ms per DEM step = %.1f %% of the dry step (of it the "
      "per-step impulse %.3f ms), one gas step %.3f ms\n",
      wet->p.size(), nr, nz, every, wet->n_contacts(), 1e3 * dem_s, 1e3 * wet_s, 1e3 * gas_s,
      100 * gas_s / dem_s, 1e3 * imp_s, exch > 0 ? 1e3 * exch_s / static_cast<double>(exch) : 0.0);
}
