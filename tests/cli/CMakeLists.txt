add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE wavebuoy::core GTest::gtest_main)
target_compile_options(test_cli PRIVATE ${WAVEBUOY_WARNINGS})
target_compile_definitions(test_cli PRIVATE WAVEBUOY_CLI="$<TARGET_FILE:wavebuoy>"
  WAVEBUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli wavebuoy)
gtest_discover_tests(test_cli PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# optimize, pareto, study paper, and (with MPI) a sweep shared by two ranks.
add_executable(test_cli_design test_cli_design.cpp)
target_link_libraries(test_cli_design PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_options(test_cli_design PRIVATE ${WAVEBUOY_WARNINGS})
target_compile_definitions(test_cli_design PRIVATE WAVEBUOY_CLI="$<TARGET_FILE:wavebuoy>"
  WAVEBUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(WAVEBUOY_WITH_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_cli_design PRIVATE WAVEBUOY_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(test_cli_design wavebuoy)
gtest_discover_tests(test_cli_design PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# wavebuoy hydro: BEM databases and the radiation fit.
add_executable(test_cli_hydro test_cli_hydro.cpp)
target_link_libraries(test_cli_hydro PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_options(test_cli_hydro PRIVATE ${WAVEBUOY_WARNINGS})
target_compile_definitions(test_cli_hydro PRIVATE WAVEBUOY_CLI="$<TARGET_FILE:wavebuoy>"
  WAVEBUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli_hydro wavebuoy)
gtest_discover_tests(test_cli_hydro PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
