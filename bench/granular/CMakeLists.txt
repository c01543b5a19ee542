# Granular benchmarks (never part of ctest):
#  bench_mesh_query   Google Benchmark: ns per sphere query of the tube mesh wall
#  bench_dem_scene    the tube-scene driver of run_bench.sh (focusjet vs LIGGGHTS, see there)
#  bench_dem_rebuild  CPU time of a list rebuild and a near-wall build against a step
#  bench_granular_kernels  Google Benchmark: ns per pair interaction of the contact kernels
# Scripts: run_bench.sh (the table), ab_compare.sh (two drivers alternated side by side),
#  vcpu_check.sh (what two cores give: two 1-thread runs at once against one 2-thread run),
#  callgrind_step.sh (instruction counts of the step, per function or per thread).
if(TARGET focusjet_granular_mesh)
  add_executable(bench_mesh_query bench_mesh_query.cpp)
  target_link_libraries(bench_mesh_query PRIVATE focusjet_granular_mesh benchmark::benchmark)
  add_executable(bench_dem_scene bench_dem_scene.cpp)
  target_link_libraries(bench_dem_scene PRIVATE focusjet_granular_mesh focusjet_granular)
  add_executable(bench_dem_rebuild bench_rebuild.cpp)
  target_link_libraries(bench_dem_rebuild PRIVATE focusjet_granular_mesh focusjet_granular)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_kernels.cpp)
  add_executable(bench_granular_kernels bench_kernels.cpp)
  target_link_libraries(bench_granular_kernels PRIVATE focusjet_granular benchmark::benchmark)
endif()
# bench_gas: the pore gas's cost against the DEM step (granular/gas/coupling.hpp)
if(TARGET focusjet_granular_gas)
  add_executable(bench_gas bench_gas.cpp)
  target_link_libraries(bench_gas PRIVATE focusjet_granular_gas focusjet_granular)
endif()
