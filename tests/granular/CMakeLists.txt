# DEM core tests: contact kernels, engine (history, neighbours, restart, threads, energy), Chung &
# Ooi verification cases through the focusjet binary, stiff/extreme cases, golden trajectories.
focusjet_add_gtest(NAME granular_unit_tests SOURCES kernels_test.cpp LABELS unit TIMEOUT 60)
focusjet_add_gtest(NAME granular_engine_tests SOURCES engine_test.cpp LABELS verification
                   TIMEOUT 300 PROCESSORS 2)
focusjet_add_gtest(NAME granular_chung_ooi_tests SOURCES chung_ooi_test.cpp LABELS verification
                   TIMEOUT 300)
focusjet_add_gtest(NAME granular_converge_tests SOURCES converge_test.cpp LABELS verification
                   TIMEOUT 120)
if(TARGET focusjet)
  add_dependencies(granular_chung_ooi_tests focusjet)
  add_dependencies(granular_converge_tests focusjet)
endif()
# Golden trajectory hashes of a small bench scene (recorded constants, 1 and 2 threads).
focusjet_add_gtest(NAME granular_golden_tests SOURCES golden_test.cpp LABELS regression
                   TIMEOUT 120 PROCESSORS 2)
# Pore gas (granular/gas/): kernel, drag law, action and reaction, mass balance, Ergun (unit);
# Terzaghi consolidation with the grid and step orders, the case through the binary (verification).
focusjet_add_gtest(NAME granular_gas_exchange_tests SOURCES gas_exchange_test.cpp LABELS unit
                   TIMEOUT 60)
focusjet_add_gtest(NAME granular_gas_terzaghi_tests SOURCES gas_terzaghi_test.cpp
                   LABELS verification TIMEOUT 120)
if(TARGET focusjet)
  add_dependencies(granular_gas_terzaghi_tests focusjet)
endif()
# Pore gas coupled to the DEM: a falling grain's terminal velocity; granular.jet with the gas.
focusjet_add_gtest(NAME granular_gas_coupling_tests SOURCES gas_coupling_test.cpp
                   LABELS verification TIMEOUT 600)
if(TARGET focusjet)
  add_dependencies(granular_gas_coupling_tests focusjet)
endif()
# Pore gas: the axial momentum over an impact (grains, walls, gravity, gas; the gas against the tube)
focusjet_add_gtest(NAME granular_gas_momentum_tests SOURCES gas_momentum_test.cpp
                   LABELS verification TIMEOUT 300)
# Pore gas: a DEM bed fluidised by gas blown in from below, against Ergun (~1-2 CPU-minutes)
focusjet_add_gtest(NAME granular_gas_fluidisation_tests SOURCES gas_fluidisation_test.cpp
                   LABELS verification TIMEOUT 300)
# Pore gas: hindered settling of a suspension (Richardson-Zaki) through the coupled gas
focusjet_add_gtest(NAME granular_gas_settling_tests SOURCES gas_settling_test.cpp
                   LABELS verification TIMEOUT 300)
