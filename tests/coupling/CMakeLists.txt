focusjet_add_gtest(NAME coupling_mapping_test SOURCES mapping_test.cpp LABELS unit TIMEOUT 60)
focusjet_add_gtest(NAME coupling_comparison_test SOURCES comparison_test.cpp LABELS regression
                   TIMEOUT 600 PROCESSORS 2)
add_dependencies(coupling_comparison_test focusjet)
if(FOCUSJET_WITH_MPI)
  find_program(FOCUSJET_MPIEXEC NAMES mpiexec mpirun)
  if(FOCUSJET_MPIEXEC)
    target_compile_definitions(coupling_comparison_test
                               PRIVATE FOCUSJET_TEST_MPIEXEC="${FOCUSJET_MPIEXEC}")
  endif()
endif()
focusjet_add_gtest(NAME coupling_figures_quick_test SOURCES figures_quick_test.cpp
                   LABELS regression slow TIMEOUT 3600 PROCESSORS 2)
add_dependencies(coupling_figures_quick_test focusjet)
focusjet_add_gtest(NAME coupling_study_test SOURCES study_test.cpp LABELS unit TIMEOUT 60)
