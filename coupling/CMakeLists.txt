# coupling/: maps one comparison case onto both solvers (see issue "Comparison study").
add_library(focusjet_coupling STATIC mapping.cpp study.cpp study_module.cpp)
target_link_libraries(focusjet_coupling PUBLIC focusjet_common focusjet_analysis
                      focusjet_granular_protocol)
