# Liquid pressure-impulse FEM: verification (manufactured solutions, Bessel series, collocation)
# and the stiff/extreme cases.
focusjet_add_gtest(NAME liquid_fem_verification_test SOURCES fem_verification_test.cpp
                   LABELS verification TIMEOUT 300)
focusjet_add_gtest(NAME liquid_geometry_test SOURCES geometry_test.cpp LABELS unit TIMEOUT 120)
focusjet_add_gtest(NAME liquid_extreme_test SOURCES extreme_test.cpp LABELS regression
                   TIMEOUT 900)
if(FOCUSJET_WITH_PETSC)
  focusjet_add_gtest(NAME liquid_petsc_test SOURCES petsc_test.cpp LABELS verification TIMEOUT 300)
endif()
focusjet_add_gtest(NAME liquid_extreme_slow_test SOURCES extreme_slow_test.cpp
                   LABELS verification slow TIMEOUT 1800)
