focusjet_add_gtest(NAME analysis_coarse_grain_test SOURCES coarse_grain_test.cpp LABELS unit verification TIMEOUT 60)
focusjet_add_gtest(NAME analysis_field_compare_test SOURCES field_compare_test.cpp LABELS unit verification TIMEOUT 60)
# analysis/figures.py's claims and analysis/fig_gas.py's table on synthetic rows
add_test(NAME analysis_claims COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/claims_test.py
                                      ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis_claims PROPERTIES LABELS unit TIMEOUT 120)
