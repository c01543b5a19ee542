focusjet_add_gtest(NAME analysis_coarse_grain_test SOURCES coarse_grain_test.cpp LABELS unit verification TIMEOUT 60)
focusjet_add_gtest(NAME analysis_field_compare_test SOURCES field_compare_test.cpp LABELS unit verification TIMEOUT 60)
