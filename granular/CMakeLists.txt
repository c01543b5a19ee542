add_library(focusjet_granular STATIC module.cpp build.cpp system.cpp restart.cpp forces.cpp
                                     pair_batch.cpp integrate_simd.cpp)
target_link_libraries(focusjet_granular PUBLIC focusjet_common OpenMP::OpenMP_CXX)
# Triangle-mesh walls are their own library (granular/mesh/), used by the DEM core.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh/CMakeLists.txt)
  add_subdirectory(mesh)
endif()
# The pore gas of the bed (granular/gas/) builds on the DEM core.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gas/CMakeLists.txt)
  add_subdirectory(gas)
endif()
# The granular jet protocol builds on the DEM core (and the mesh walls when present).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/protocol/CMakeLists.txt)
  add_subdirectory(protocol)
endif()
# The vectorised pair kernel (pair_batch.cpp) must give bitwise the scalar kernel's numbers: no
# FMA contraction; sqrt without errno and FP ops without traps so both sides of a branch can be
# evaluated in a vector loop (none of the three changes a result; see pair_batch.cpp).
# integrate_simd.cpp (the velocity-Verlet grain loops) likewise gives bitwise the scalar loops.
set_source_files_properties(pair_batch.cpp integrate_simd.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-math-errno;-fno-trapping-math")
