# The pore gas of the granular bed (docs/gas.md): the r-z grid and its kernel, the drag law, the
# pore-pressure solver (CHOLMOD), the grain <-> cell exchange and the Terzaghi verification.
add_library(focusjet_granular_gas STATIC grid.cpp drag.cpp pore_pressure.cpp exchange.cpp
            terzaghi.cpp coupling.cpp module.cpp)
target_link_libraries(focusjet_granular_gas PUBLIC focusjet_granular SuiteSparse::CHOLMOD)
target_include_directories(focusjet_granular_gas SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR})
