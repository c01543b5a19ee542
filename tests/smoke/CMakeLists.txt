# One smoke test per documented case under cases/ (shrunk by its `# smoke:` line), so no case rots;
# each also runs its case.resolved.toml again and compares the two summaries (same_numbers.py).
# One OpenMP thread each, as the gtest tests (cmake/FocusjetTesting.cmake).
file(GLOB_RECURSE _cases CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/*.toml)
foreach(_case IN LISTS _cases)
  file(RELATIVE_PATH _rel ${PROJECT_SOURCE_DIR}/cases ${_case})
  string(REGEX REPLACE "[/.]" "_" _name "${_rel}")
  add_test(NAME smoke_${_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh $<TARGET_FILE:focusjet> ${_case}
                   ${CMAKE_BINARY_DIR}/test-scratch/smoke/${_name})
  set_tests_properties(smoke_${_name} PROPERTIES LABELS smoke TIMEOUT 240
                                               ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()
