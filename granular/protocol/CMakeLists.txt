# The impact-induced granular jet protocol and its observables.
add_library(focusjet_granular_protocol STATIC observables.cpp schedule_wall.cpp lattice_fill.cpp jet.cpp
            jet_stages.cpp jet_impact.cpp repose.cpp
            module.cpp)
target_link_libraries(focusjet_granular_protocol PUBLIC focusjet_granular)
if(TARGET focusjet_granular_mesh)
  target_link_libraries(focusjet_granular_protocol PUBLIC focusjet_granular_mesh)
endif()
# The pore gas (granular.gas = "darcy") enters the protocol's steps from the meniscus stage on.
if(TARGET focusjet_granular_gas)
  target_link_libraries(focusjet_granular_protocol PUBLIC focusjet_granular_gas)
endif()
