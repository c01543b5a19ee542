focusjet_add_gtest(NAME foundation_schema_test SOURCES schema_test.cpp LABELS unit TIMEOUT 60)
focusjet_add_gtest(NAME foundation_format_test SOURCES format_test.cpp LABELS unit TIMEOUT 60)
focusjet_add_gtest(NAME foundation_output_test SOURCES output_test.cpp LABELS unit TIMEOUT 60)
add_dependencies(foundation_output_test focusjet)
focusjet_add_gtest(NAME foundation_bad_cases_test SOURCES bad_cases_test.cpp LABELS unit regression
                   TIMEOUT 120)
add_dependencies(foundation_bad_cases_test focusjet)
focusjet_add_gtest(NAME foundation_sweep_test SOURCES sweep_test.cpp LABELS regression TIMEOUT 180)
add_dependencies(foundation_sweep_test focusjet)
focusjet_add_gtest(NAME foundation_converge_plot_test SOURCES converge_plot_test.cpp LABELS unit
                   TIMEOUT 120)
add_dependencies(foundation_converge_plot_test focusjet)
# Every module a tracked *.py imports is the standard library's, the repository's or from a Debian
# package that scripts/install-deps.sh installs (run by Debian's interpreter, as the scripts are).
add_test(NAME foundation_python_imports
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_imports_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(foundation_python_imports PROPERTIES LABELS unit TIMEOUT 120)
# No tracked file outside bench/ names the folder beside the clone or an absolute data path.
add_test(NAME foundation_no_outside_paths
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/no_outside_paths_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(foundation_no_outside_paths PROPERTIES LABELS unit TIMEOUT 60)
# The generator of docs/results/*.md and of the key tables, and docs/ itself: every key table of
# docs/*.md and docs/keys.md are what `focusjet keys` prints.
add_test(NAME foundation_docs_results
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_results_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(foundation_docs_results PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME foundation_docs_keys_current
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/analysis/docs_results.py keys
                 ${CMAKE_BINARY_DIR} --check)
set_tests_properties(foundation_docs_keys_current PROPERTIES LABELS unit TIMEOUT 60)
