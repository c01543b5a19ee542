# Tests of the cavitation module (liquid/cavitation/, docs/cavitation.md).
focusjet_add_gtest(NAME cavitation_bubble_verification SOURCES test_bubble.cpp
                   LABELS verification TIMEOUT 120)
focusjet_add_gtest(NAME cavitation_gilmore_verification SOURCES test_gilmore.cpp
                   LABELS verification TIMEOUT 120)
focusjet_add_gtest(NAME cavitation_column_verification SOURCES test_column.cpp
                   LABELS verification TIMEOUT 120)
focusjet_add_gtest(NAME cavitation_stiff SOURCES test_stiff.cpp LABELS unit TIMEOUT 120)
# Validation against the paper: the cavitation number of the paper grid (fast)
# and the coupled cavitating jet against the incompressible one (slow, minutes per run).
focusjet_add_gtest(NAME cavitation_validation_ca SOURCES test_validation_ca.cpp
                   LABELS validation TIMEOUT 120)
focusjet_add_gtest(NAME cavitation_validation SOURCES test_validation.cpp
                   LABELS validation slow TIMEOUT 7200)
focusjet_add_gtest(NAME cavitation_tube_impact_verification SOURCES test_tube_impact.cpp
                   LABELS verification TIMEOUT 120)
