# Free-surface potential-flow jet (axisymmetric boundary-integral method).
add_library(focusjet_jet STATIC bem.cpp surface.cpp jet.cpp module.cpp)
target_link_libraries(focusjet_jet PUBLIC focusjet_common GSL::gsl Eigen3::Eigen)
# Every liquid run kind reports the cavitation check (Ca, St) of its case.
target_link_libraries(focusjet_jet PUBLIC focusjet_cavitation)
