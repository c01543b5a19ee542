# focusjet liquid: pressure-impulse FEM (geometry, FEM, series, run kinds).
add_library(focusjet_liquid STATIC module.cpp geometry.cpp fem.cpp series.cpp impulse.cpp
            petsc_backend.cpp)
target_link_libraries(focusjet_liquid PUBLIC focusjet_common GSL::gsl SuiteSparse::CHOLMOD)
target_include_directories(focusjet_liquid SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR})
if(FOCUSJET_WITH_PETSC)
  target_link_libraries(focusjet_liquid PUBLIC PkgConfig::PETSC)
endif()
# Sub-modules owned separately: cavitation/ (compressibility, bubbles), jet/ (free-surface flow).
foreach(sub cavitation jet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
# Every liquid run kind reports the cavitation check (Ca, St) of its case.
target_link_libraries(focusjet_liquid PUBLIC focusjet_cavitation)
