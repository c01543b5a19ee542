// Generator of tests/granular/data/restart_format1_box3.bin, a DEM restart in format 1 written by
// the session-1/2 engine (git e777bd7). Not built by CMake. To regenerate, put that commit's
// granular/{system,forces}.cpp and headers in DIR/granular, box() of engine_test.cpp in box.inc:
//   g++ -O3 -fopenmp -std=c++20 -IDIR -I. -Ibuild/generated -isystem /usr/include/hdf5/serial \
//     make_restart_format1.cpp DIR/granular/system.cpp DIR/granular/forces.cpp \
//     build/common/libfocusjet_common.a -lhdf5_serial -ltomlplusplus -lgomp
//   OMP_NUM_THREADS=1 ./a.out restart_format1_box3.bin
// Its output at that commit: contacts 13 (6 with walls), steps 600, x0 2.2399274942927078e-05.
#include <cstdio>
#include <memory>
#include <random>
#include "granular/system.hpp"
#include "granular/walls.hpp"
using namespace fj::granular;
Material glass(double E, double e, double mu, double mur) {
  Material m;
  m.youngs_modulus_Pa = E;
  m.restitution = e;
  m.friction = mu;
  m.rolling_friction = mur;
  return m;
}
double trayleigh(const Material& m, double r) {
  return rayleigh_time_s(m, r);
}
#include "box.inc"
int main(int, char** argv) {
  const Material m = glass(630e6, 0.2, 0.5, 0.05);
  auto a = box(3, m, 22.5e-6, "hertz/mindlin/epsd2/jkr", {0, 0, -9.81}, 11, 0.3);
  a->materials[0].work_of_adhesion_J_per_m2 = 1e-3;
  a->init();
  a->run(600);
  a->save(argv[1]);
  const Energies e = a->energies();
  std::printf(
      "contacts %zu steps %ld dissipated n %.17g t %.17g s %.17g r %.17g c %.17g x0 %.17g\n",
      a->n_contacts(), (long)a->steps, e.dissipated.normal_damping, e.dissipated.tangential_damping,
      e.dissipated.sliding, e.dissipated.rolling, e.dissipated.cohesion, a->p.x_m[0].x);
  std::size_t wall = 0;
  for (auto& w : a->engine().wall_hist) wall += w.n;
  std::printf("wall contacts %zu\n", wall);
}
