find_package(GTest REQUIRED)
include(GoogleTest)

# One test program for the whole suite: tests/<layer>/<module>_test.cpp mirror src/.
file(GLOB_RECURSE AMBRA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER AMBRA_TEST_SOURCES EXCLUDE REGEX "/install/")
add_executable(ambra_tests ${AMBRA_TEST_SOURCES})
# src/ too: internal modules (numerics/, lti/balancing) are tested where they live.
target_include_directories(ambra_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ambra_tests PRIVATE ambra::ambra GTest::gtest GTest::gtest_main Boost::headers
                                          ambra_warnings)
target_precompile_headers(ambra_tests PRIVATE ${AMBRA_PRECOMPILED_HEADERS} <gtest/gtest.h>)
target_compile_definitions(
  ambra_tests PRIVATE AMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                      AMBRA_CLI_PATH="$<TARGET_FILE:ambra_cli>"
                      AMBRA_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output")
add_dependencies(ambra_tests ambra_cli)
if(NOT AMBRA_SANITIZE)
  gtest_discover_tests(ambra_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
else()
  # Under ASan + UBSan one start of the test program costs about half a second (mapping the
  # shadow memory, the instrumented static initializers, the leak check at exit), more than most
  # tests take, so the sanitizer pass runs the suite as a few gtest shards instead of one process
  # per test; a failing shard's output names the tests that failed. Left out there, and run only
  # in the optimized pass: the end-to-end runs of whole commands on the compressor, which take
  # 10-120 s under the sanitizers while the analyses they call are each tested under the
  # sanitizers at unit level (mu_sweep_test, worst_case_search_test, machine_report_test, ...).
  set(AMBRA_SANITIZER_SKIPS
      "RobustnessComparison.NoMethodClaimsMoreThanTheExactSearch"
      "CliReportBrowser.*"
      "CliRobustness.JsonCarriesEveryMethodWithItsTime"
      "CliSynthesize.MachineRedesignIsConfirmedByNyquist"
      "CliReport.MachineReportWritesPageFiguresDataAndVerdict"
      "EveryCommand/JsonPolicy.*/robustness")
  list(JOIN AMBRA_SANITIZER_SKIPS ":" AMBRA_SANITIZER_FILTER)
  set(AMBRA_SANITIZER_SHARDS 8)
  math(EXPR last_shard "${AMBRA_SANITIZER_SHARDS} - 1")
  foreach(shard RANGE ${last_shard})
    add_test(NAME ambra_tests_shard_${shard}
             COMMAND ambra_tests "--gtest_filter=-${AMBRA_SANITIZER_FILTER}")
    set_tests_properties(ambra_tests_shard_${shard} PROPERTIES
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${AMBRA_SANITIZER_SHARDS};GTEST_SHARD_INDEX=${shard}"
      TIMEOUT 1500)
  endforeach()
endif()

# The mutation fuzzer of the program (tests/fuzz/cli_mutation_fuzzer.cpp, issue 19): mutants of
# the bundled examples through every fast command, each run judged (exit 0 with consistent JSON,
# exit 2 with one message, exit 3 inconclusive with the failed check named; no signal, no
# internal error, no time-out). In the optimized pass only, for a bounded time: the same seed
# gives the same mutants, the number run depends on the machine's speed. Long runs:
# `build/release/tests/ambra_fuzz --mutants 100000 --seconds 1e9 ...` (README, developers).
if(NOT AMBRA_SANITIZE)
  add_executable(ambra_fuzz fuzz/cli_mutation_fuzzer.cpp)
  target_link_libraries(ambra_fuzz PRIVATE nlohmann_json::nlohmann_json ambra_warnings)
  set(AMBRA_FUZZ_SECONDS 60 CACHE STRING "Seconds the suite's mutation fuzzer runs")
  add_test(NAME cli_mutation_fuzz
           COMMAND ambra_fuzz --ambra $<TARGET_FILE:ambra_cli> --examples ${PROJECT_SOURCE_DIR}/examples
                   --work ${PROJECT_BINARY_DIR}/fuzz-work --seconds ${AMBRA_FUZZ_SECONDS} --jobs 1
                   --timeout 30)
  # One core, started first (COST), so that the rest of the suite runs beside it on the other.
  set_tests_properties(cli_mutation_fuzz PROPERTIES TIMEOUT 400 PROCESSORS 1 COST 10000)
endif()

# The libFuzzer target on the readers and analyses (tests/fuzz/reader_fuzz_target.cpp), for long
# coverage-guided runs by developers (README, "Fuzzing"): clang only, with the library built
# under the sanitizers (AMBRA_SANITIZE) so that a finding is reported where it happens.
if(AMBRA_LIBFUZZER)
  add_executable(ambra_reader_fuzz fuzz/reader_fuzz_target.cpp)
  target_link_libraries(ambra_reader_fuzz PRIVATE ambra::ambra ambra_warnings)
  target_compile_options(ambra_reader_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(ambra_reader_fuzz PRIVATE -fsanitize=fuzzer)
endif()

# The layers (cmake/ambra_layers.cmake): every include of every layer is allowed (the build runs
# the same check per layer), and the check does find an upward, a sideways and an internal
# include in a planted tree (tests/data/layers/), each reported with its file and line.
add_test(NAME layer_includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layer_includes.cmake)
add_test(NAME layer_includes_detects_violations
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/data/layers
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layer_includes.cmake)
set_tests_properties(layer_includes_detects_violations PROPERTIES
  PASS_REGULAR_EXPRESSION
  "src/analysis/upward.cpp:4 includes ambra/io/lti_file.hpp.*src/analysis/upward.cpp:5 includes lti/private.hpp, a header internal.*include/ambra/simulation/sideways.hpp:3 includes ambra/synthesis/")

# find_package(ambra) from an installed tree: install into a scratch prefix, then configure and
# build a tiny consumer against it. Skipped under the sanitizer build (the consumer would need the
# sanitizer runtime flags too).
if(NOT AMBRA_SANITIZE)
  add_test(NAME install_and_consume
           COMMAND ${CMAKE_COMMAND} -DAMBRA_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                   -DSCRATCH_DIR=${PROJECT_BINARY_DIR}/install-test
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.cmake)
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)
endif()
