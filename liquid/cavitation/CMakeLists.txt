# Compressibility, cavitation number and bubble dynamics of the liquid column.
add_library(focusjet_cavitation STATIC impact.cpp acoustics.cpp bubble.cpp params.cpp check.cpp simulate.cpp
            module.cpp tube_impact.cpp)
target_link_libraries(focusjet_cavitation PUBLIC focusjet_common GSL::gsl)
target_include_directories(focusjet_cavitation SYSTEM PUBLIC ${GSL_INCLUDE_DIRS})
