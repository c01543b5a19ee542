# focusjet_add_gtest(NAME <name> SOURCES <files...> LABELS <labels...> [TIMEOUT <s>]
#                    [PROCESSORS <n>] [LIBS <libs...>])
# Builds a GoogleTest executable linked with every focusjet module and registers each of its
# tests with ctest, labelled and with a timeout (default 300 s). Label `slow` keeps a test out of
# the default suite (see CMakePresets.json).
#
# Each test runs with OMP_NUM_THREADS=PROCESSORS (default 1) and ctest keeps that many of its
# `-j N` slots for it, so that N slots put N threads on N cores. Two OpenMP teams on one core make
# each barrier of a step wait for a scheduler time slice: a 200k-step test of a small bed then
# runs a hundred times slower. An executable whose tests use several threads or processes (
# omp_set_num_threads, --threads, mpiexec -np) names how many in PROCESSORS.
function(focusjet_add_gtest)
  cmake_parse_arguments(T "" "NAME;TIMEOUT;PROCESSORS" "SOURCES;LABELS;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(NOT T_PROCESSORS)
    set(T_PROCESSORS 1)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE focusjet_modules GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${T_NAME} PRIVATE FOCUSJET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             FOCUSJET_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # gtest_discover_tests (CMake 3.25) forwards PROPERTIES as a flat list, so a second label would
  # be read as a property name. Labels are therefore joined into one label, "validation+slow":
  # ctest -L / -LE take regular expressions, so `-L validation` and `-LE slow` both still match.
  string(REPLACE ";" "+" _labels "${T_LABELS}")
  gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                       PROPERTIES LABELS "${_labels}" TIMEOUT ${T_TIMEOUT}
                                  PROCESSORS ${T_PROCESSORS} ENVIRONMENT OMP_NUM_THREADS=${T_PROCESSORS}
                       DISCOVERY_TIMEOUT 60)
endfunction()
