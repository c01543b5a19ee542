// Cost of the DEM engine's list rebuild (neighbour list + re-sort + history) and near-wall build
// against a step, on the tube scene of run_bench.sh (CPU seconds, 1 thread unless
// OMP_NUM_THREADS). The dense-bed benchmark has no rebuild in its timed loop; impact runs do.
//   bench_dem_rebuild settled_N10000.data MESH_DIR
#include <time.h>

#include <chrono>
#include <cstdio>
#include "bench/granular/anchor_material.hpp"
#include "granular/mesh/lammps_data.hpp"
#include "granular/mesh/stl.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"
#include "granular/system.hpp"
using namespace fj::granular;
double cpu() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_dem_rebuild settled_N10000.data MESH_DIR\n");
    return 2;
  }
  const mesh::Packing pk = mesh::read_lammps_data(argv[1]);
  const Material glass = anchor_glass(pk.density_kg_per_m3.at(0));
  const double d = 45e-6, r = 0.5 * d;
  SystemParams prm;
  prm.dt_s = 0.2 * rayleigh_time_s(glass, r);
  prm.skin_m = 0.1 * d;
  prm.model = "hertz/mindlin/epsd2/sjkr";
  System sys(prm);
  sys.add_material(glass);
  for (std::size_t i = 0; i < pk.size(); ++i)
    sys.add_particle(pk.id[i], pk.position_m[i], pk.velocity_m_per_s[i], pk.omega_rad_per_s[i],
                     0.5 * pk.diameter_m[i], 0);
  std::string M = argv[2];
  sys.add_wall(std::make_unique<mesh::TriangleMeshWall>(mesh::read_stl(M + "/tube.stl")));
  sys.add_wall(std::make_unique<mesh::TriangleMeshWall>(mesh::read_stl(M + "/bottom.stl")));
  sys.init();
  sys.run(20);
  double c0 = cpu();
  sys.run(50);
  double cs = (cpu() - c0) / 50;
  c0 = cpu();
  for (int k = 0; k < 10; ++k) sys.rebuild();
  double cr = (cpu() - c0) / 10;
  c0 = cpu();
  for (int k = 0; k < 10; ++k) {
    sys.invalidate_near_walls();
    sys.build_near_walls();
  }
  double cn = (cpu() - c0) / 10;
  std::printf("N %zu: step %.3f ms, rebuild %.3f ms, near-wall build %.3f ms (cpu)\n", sys.p.size(),
              cs * 1e3, cr * 1e3, cn * 1e3);
}
