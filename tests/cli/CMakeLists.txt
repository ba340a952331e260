add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE wavebuoy::core GTest::gtest_main)
target_compile_options(test_cli PRIVATE ${WAVEBUOY_WARNINGS})
target_compile_definitions(test_cli PRIVATE WAVEBUOY_CLI="$<TARGET_FILE:wavebuoy>"
  WAVEBUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli wavebuoy)
gtest_discover_tests(test_cli PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
