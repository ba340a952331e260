# wavebuoy_cli_test(NAME lib...): a GoogleTest executable NAME.cpp that runs the wavebuoy program
# (WAVEBUOY_CLI), linked with the listed libraries, registered with ctest under the label cli.
function(wavebuoy_cli_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARGN})
  target_compile_options(${name} PRIVATE ${WAVEBUOY_WARNINGS})
  target_compile_definitions(${name} PRIVATE WAVEBUOY_CLI="$<TARGET_FILE:wavebuoy>"
    WAVEBUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} wavebuoy)
  gtest_discover_tests(${name} PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
endfunction()

wavebuoy_cli_test(test_cli wavebuoy::core)

# optimize, pareto, study paper, and (with MPI) a sweep shared by two ranks.
wavebuoy_cli_test(test_cli_design nlohmann_json::nlohmann_json)
if(WAVEBUOY_WITH_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_cli_design PRIVATE WAVEBUOY_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()

# wavebuoy hydro: BEM databases and the radiation fit.
wavebuoy_cli_test(test_cli_hydro nlohmann_json::nlohmann_json)

# wavebuoy report and the commands' --report.
wavebuoy_cli_test(test_cli_report)

# Issue #23: the optimizer's crashes and hangs, bounded time, locks across commands, SIGPIPE.
wavebuoy_cli_test(test_cli_round2)

# wavebuoy contour, extremes --series, loads --series (docs/guide/loads.md).
wavebuoy_cli_test(test_cli_loads nlohmann_json::nlohmann_json)

# wavebuoy survival and site-loads (issue #26): threads, ranks, resume, bad input.
wavebuoy_cli_test(test_cli_survival nlohmann_json::nlohmann_json)
if(WAVEBUOY_WITH_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_cli_survival PRIVATE WAVEBUOY_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
