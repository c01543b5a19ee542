# coupling/: what runs over both solvers: the scene mapping, the comparison study, parameter sweeps.
add_library(focusjet_coupling STATIC mapping.cpp study.cpp study_module.cpp sweep.cpp)
target_link_libraries(focusjet_coupling PUBLIC focusjet_common focusjet_analysis
                      focusjet_granular_protocol)
