add_library(focusjet_modules STATIC modules.cpp driver.cpp figures.cpp)
target_link_libraries(focusjet_modules PUBLIC focusjet_common focusjet_granular focusjet_liquid
                      focusjet_coupling focusjet_analysis)
target_include_directories(focusjet_modules SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR} ${GSL_INCLUDE_DIRS})
target_link_libraries(focusjet_modules PUBLIC GSL::gsl SuiteSparse::CHOLMOD)
# Sub-module libraries, linked when they exist.
foreach(lib focusjet_cavitation focusjet_jet focusjet_granular_mesh focusjet_granular_protocol
            focusjet_granular_gas)
  if(TARGET ${lib})
    target_link_libraries(focusjet_modules PUBLIC ${lib})
  endif()
endforeach()

add_executable(focusjet focusjet.cpp)
target_link_libraries(focusjet PRIVATE focusjet_modules CLI11::CLI11)
# The executable sits at build/focusjet (README).
set_target_properties(focusjet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
