focusjet_add_gtest(NAME foundation_schema_test SOURCES schema_test.cpp LABELS unit TIMEOUT 60)
focusjet_add_gtest(NAME foundation_output_test SOURCES output_test.cpp LABELS unit TIMEOUT 60)
add_dependencies(foundation_output_test focusjet)
focusjet_add_gtest(NAME foundation_bad_cases_test SOURCES bad_cases_test.cpp LABELS unit regression
                   TIMEOUT 120)
add_dependencies(foundation_bad_cases_test focusjet)
focusjet_add_gtest(NAME foundation_sweep_test SOURCES sweep_test.cpp LABELS regression TIMEOUT 180)
add_dependencies(foundation_sweep_test focusjet)
