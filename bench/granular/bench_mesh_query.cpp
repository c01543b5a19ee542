// Query cost of the triangle-mesh wall: ns per sphere query of the baseline tube (tube.stl, 4608
// triangles, 64-gon) for (a) the grains of the settled N = 20000 packing (most far from the wall,
// as the DEM engine queries every grain every step) and (b) grains placed touching the wall.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/lammps_data.hpp"
#include "granular/mesh/stl.hpp"
#include "granular/mesh/triangle_mesh_wall.hpp"

namespace {
using namespace fj::granular;
using namespace fj::granular::mesh;

/// The LIGGGHTS baseline folder (meshes/tube.stl, data/settled_N20000.data.gz), given by
/// FOCUSJET_DEM_BASELINE (not part of the repository); exit 2 saying what to set without it.
std::string anchor() {
  const char* a = std::getenv("FOCUSJET_DEM_BASELINE");
  if (a == nullptr || *a == '\0') {
    std::fprintf(stderr,
                 "bench_mesh_query: set FOCUSJET_DEM_BASELINE=/path/to/dem-baseline (the LIGGGHTS "
                 "baseline folder with meshes/tube.stl and data/settled_N20000.data.gz)\n");
    std::exit(2);
  }
  return a;
}

// arg = cell size in um (0 = automatic)
const TriangleMeshWall& tube_wall(int cell_um) {
  static std::vector<std::unique_ptr<TriangleMeshWall>> cache(1000);
  auto& w = cache.at(static_cast<std::size_t>(cell_um));
  if (!w) {
    MeshWallOptions o;
    o.name = "tube.stl";
    o.cell_size_m = cell_um * 1e-6;
    w = std::make_unique<TriangleMeshWall>(read_stl(anchor() + "/meshes/tube.stl"), o);
  }
  return *w;
}

std::vector<Vec3> packing_points() {
  const Packing p = read_lammps_data(anchor() + "/data/settled_N20000.data.gz");
  return p.position_m;
}

std::vector<Vec3> wall_points() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> x;
  for (int k = 0; k < 20000; ++k) {
    const double phi = 2 * 3.14159265358979 * u(rng), r = 450e-6 - 22.5e-6 + 0.3e-6 * u(rng);
    x.push_back({r * std::cos(phi), r * std::sin(phi), 6e-3 * u(rng)});
  }
  return x;
}

void run(benchmark::State& st, const std::vector<Vec3>& pts) {
  const TriangleMeshWall& w = tube_wall(static_cast<int>(st.range(0)));
  st.counters["cells"] = w.info().grid_cells[0] * w.info().grid_cells[1] * w.info().grid_cells[2];
  std::vector<WallHit> hits;
  std::size_t i = 0, n_hits = 0;
  for (auto _ : st) {
    hits.clear();
    w.contacts(pts[i], 22.5e-6, 0.0, hits);
    n_hits += hits.size();
    benchmark::DoNotOptimize(hits.data());
    if (++i == pts.size()) i = 0;
  }
  st.counters["hits_per_query"] =
      benchmark::Counter(static_cast<double>(n_hits) / static_cast<double>(st.iterations()));
}

void BM_TubeQuery_SettledPacking(benchmark::State& st) {
  static const std::vector<Vec3> pts = packing_points();
  run(st, pts);
}
void BM_TubeQuery_TouchingWall(benchmark::State& st) {
  static const std::vector<Vec3> pts = wall_points();
  run(st, pts);
}
BENCHMARK(BM_TubeQuery_SettledPacking)->Arg(0)->Arg(90)->Arg(45)->Arg(30)->Arg(20);
BENCHMARK(BM_TubeQuery_TouchingWall)->Arg(0)->Arg(90)->Arg(45)->Arg(30)->Arg(20);

void BM_TubeBuild(benchmark::State& st) {
  const TriangleList t = read_stl(anchor() + "/meshes/tube.stl");
  for (auto _ : st) {
    TriangleMeshWall w(t);
    benchmark::DoNotOptimize(w.info().n_patches);
  }
}
BENCHMARK(BM_TubeBuild)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
