// focusjet side of the FreeFEM comparison (run by
// bench/liquid/run_freefem_compare.sh): P2 pressure-impulse solves of the hemispherical meniscus
// (theta = 0) at the given mesh sizes, one thread, best of `repeats`. Prints the Bessel
// collocation reference (liquid/series.hpp, 200 modes) and one machine-readable line per level:
//   FJRESULT h=<h/R> dofs=<n> f=<f> mesh_s=<s> assembly_s=<s> solve_s=<s> recovery_s=<s>
// Usage: bench_liquid_compare depth_over_R repeats h1 [h2 ...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "liquid/impulse.hpp"
#include "liquid/series.hpp"

using namespace fj::liquid;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s depth_over_R repeats h1 [h2 ...]\n", argv[0]);
    return 2;
  }
  const double depth = std::atof(argv[1]);
  const int repeats = std::max(1, std::atoi(argv[2]));
  auto prof = spherical_cap(1.0, 0.0);
  Column col{prof.get(), depth};
  std::printf("FJREFERENCE f_collocation=%.12f\n", MeniscusCollocation(col, 200).focusing_factor());
  SolverOptions so;
  so.threads = 1;
  for (int a = 3; a < argc; ++a) {
    const double h = std::atof(argv[a]);
    const MeshParams mp{2, h, 0.99, 0.15};
    double tm = 1e300, ta = 1e300, ts = 1e300, tr = 1e300, f = 0;
    std::size_t dofs = 0;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const Mesh m = build_mesh(col, mp);
      tm = std::min(tm,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      LaplaceData d;
      d.bottom_flux = [](double, double) { return 1.0; };
      const FemSolution s = solve_laplace(m, d, so);
      ta = std::min(ta, s.assembly_s);
      ts = std::min(ts, s.solve_s);
      tr = std::min(tr, s.recovery_s);
      f = -s.surface_flux.front();
      dofs = s.dofs;
    }
    std::printf(
        "FJRESULT h=%g dofs=%zu f=%.14f mesh_s=%.6f assembly_s=%.6f solve_s=%.6f "
        "recovery_s=%.6f\n",
        h, dofs, f, tm, ta, ts, tr);
    std::fflush(stdout);
  }
}
