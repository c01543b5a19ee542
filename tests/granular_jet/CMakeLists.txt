# Tests of the granular jet protocol (granular/protocol/).

focusjet_add_gtest(NAME granular_jet_observables_test SOURCES observables_test.cpp
                   LABELS unit TIMEOUT 60)
focusjet_add_gtest(NAME granular_jet_protocol_test SOURCES protocol_test.cpp
                   LABELS verification TIMEOUT 300)
# Beds of 2572 to 10000 grains filled and settled by the protocol, 0.1-0.4 ms windows: 20-50 s
# per test on one core (most of it the soft settle)
focusjet_add_gtest(NAME granular_jet_validation_test SOURCES validation_test.cpp
                   LABELS validation TIMEOUT 600)
# The paper's size from the LIGGGHTS baseline's packings (N = 10000, 20000, 35000, 3 ms windows;
# FOCUSJET_DEM_BASELINE): ~5e9 particle-steps, 20-40 min on one core; label `anchor` keeps it out
# of the default suite (ctest --preset anchor runs it).
focusjet_add_gtest(NAME granular_jet_paper_size_test SOURCES paper_size_test.cpp
                   LABELS validation anchor TIMEOUT 7200)
# The granular.jet run kind through the focusjet binary (tiny beds, a few seconds)
focusjet_add_gtest(NAME granular_jet_cli_test SOURCES cli_test.cpp LABELS verification TIMEOUT 300)
if(TARGET focusjet)
  add_dependencies(granular_jet_cli_test focusjet)
endif()
# Golden trajectory hashes of the protocol at 1 and 2 threads (~10 s)
focusjet_add_gtest(NAME granular_jet_golden_test SOURCES golden_test.cpp LABELS verification
                   TIMEOUT 300 PROCESSORS 2)
# The trend of V_jet/U0 with the grains across the tube that the study of cases/granular/gap/
# measured (14 against 20 d, three packings each, through the focusjet binary): ~8 CPU-minutes
focusjet_add_gtest(NAME granular_jet_gap_trend_test SOURCES gap_trend_test.cpp
                   LABELS validation slow TIMEOUT 3600)
if(TARGET focusjet)
  add_dependencies(granular_jet_gap_trend_test focusjet)
endif()
# The granular.jet run kind with the pore gas through the binary (the tiny bed, ~10 s)
focusjet_add_gtest(NAME granular_jet_gas_test SOURCES gas_jet_test.cpp LABELS verification
                   TIMEOUT 300)
if(TARGET focusjet)
  add_dependencies(granular_jet_gas_test focusjet)
endif()
