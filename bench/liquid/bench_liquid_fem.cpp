// Benchmark of the pressure-impulse FEM: P2 solves of a spherical-cap
// meniscus at increasing resolution, one thread: dofs, assembly and solve wall seconds (best of
// `repeats`), error in f against the independent Bessel collocation (200 modes).
// Usage: bench_liquid_fem [theta_deg=0] [depth_over_R=4.63] [threads=1] [repeats=3]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "liquid/impulse.hpp"
#include "liquid/series.hpp"

using namespace fj::liquid;

int main(int argc, char** argv) {
  const double theta = argc > 1 ? std::atof(argv[1]) : 0.0;
  const double depth = argc > 2 ? std::atof(argv[2]) : 4.633803;  // the paper case, L_G = 40 mm
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 3;
  auto prof = spherical_cap(1.0, theta * std::numbers::pi / 180);
  Column col{prof.get(), depth};
  SolverOptions so;
  so.threads = threads;
  const double fref = MeniscusCollocation(col, 200).focusing_factor();
  std::printf("theta = %g deg, depth under apex = %g R, threads = %d, f_collocation = %.12f\n",
              theta, depth, threads, fref);
  std::printf("order  h/R      dofs      |f - f_coll|  assembly_s  solve_s  total_s\n");
  for (int order : {1, 2})
    for (double h : {0.2, 0.1, 0.05, 0.025}) {
      double ta = 1e300, ts = 1e300, f = 0;
      std::size_t dofs = 0;
      for (int k = 0; k < repeats; ++k) {
        const auto s = solve_impulse(col, MeshParams{order, h, 0.99, 0.15}, so);
        ta = std::min(ta, s.fem.assembly_s);
        ts = std::min(ts, s.fem.solve_s);
        f = s.f;
        dofs = s.fem.dofs;
      }
      std::printf("P%d     %-7.4g  %-8zu  %.3e     %.4f      %.4f   %.4f\n", order, h, dofs,
                  std::abs(f - fref), ta, ts, ta + ts);
    }
}
