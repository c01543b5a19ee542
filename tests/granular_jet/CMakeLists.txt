# Tests of the granular jet protocol (granular/protocol/, issue 7).

focusjet_add_gtest(NAME granular_jet_observables_test SOURCES observables_test.cpp
                   LABELS unit TIMEOUT 60)
focusjet_add_gtest(NAME granular_jet_protocol_test SOURCES protocol_test.cpp
                   LABELS verification TIMEOUT 300)
# ~40 s on one loaded core (settled beds cut from the baseline packing, 0.1-0.4 ms windows)
focusjet_add_gtest(NAME granular_jet_validation_test SOURCES validation_test.cpp
                   LABELS validation TIMEOUT 600)
# The paper's size (N = 10000, 20000, 35000 from the baseline packings, 3 ms windows): ~5e9
# particle-steps, 20-40 min on one core; not in the default suite.
focusjet_add_gtest(NAME granular_jet_paper_size_test SOURCES paper_size_test.cpp
                   LABELS validation slow TIMEOUT 7200)
# The granular.jet run kind through the focusjet binary (tiny beds, a few seconds)
focusjet_add_gtest(NAME granular_jet_cli_test SOURCES cli_test.cpp LABELS verification TIMEOUT 300)
if(TARGET focusjet)
  add_dependencies(granular_jet_cli_test focusjet)
endif()
# Golden trajectory hashes of the protocol at 1 and 2 threads (~10 s)
focusjet_add_gtest(NAME granular_jet_golden_test SOURCES golden_test.cpp LABELS verification
                   TIMEOUT 300)
