# Liquid FEM benchmark: a script-like executable printing dofs / time / error in f (not a test).
add_executable(bench_liquid_fem bench_liquid_fem.cpp)
target_link_libraries(bench_liquid_fem PRIVATE focusjet_modules)
# focusjet side of the FreeFEM comparison (bench/liquid/run_freefem_compare.sh).
add_executable(bench_liquid_compare bench_liquid_compare.cpp)
target_link_libraries(bench_liquid_compare PRIVATE focusjet_liquid)
# Diagnostic of the surface-velocity profile error (vertex / mid-node oscillation of the P2 flux).
add_executable(bench_liquid_profile bench_liquid_profile.cpp)
target_link_libraries(bench_liquid_profile PRIVATE focusjet_liquid)
