add_executable(bench_simulate bench_simulate.cpp)
target_link_libraries(bench_simulate PRIVATE wavebuoy::core benchmark::benchmark)
target_compile_options(bench_simulate PRIVATE ${WAVEBUOY_WARNINGS})
target_compile_definitions(bench_simulate PRIVATE WAVEBUOY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(convergence convergence.cpp)
target_link_libraries(convergence PRIVATE wavebuoy::core fmt::fmt)
target_compile_options(convergence PRIVATE ${WAVEBUOY_WARNINGS})

add_executable(design_study design_study.cpp)
target_link_libraries(design_study PRIVATE wavebuoy::core fmt::fmt)
target_compile_options(design_study PRIVATE ${WAVEBUOY_WARNINGS})
