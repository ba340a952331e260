add_executable(bench_simulate bench_simulate.cpp)
target_link_libraries(bench_simulate PRIVATE wavebuoy::core benchmark::benchmark)
target_compile_options(bench_simulate PRIVATE ${WAVEBUOY_WARNINGS})
target_compile_definitions(bench_simulate PRIVATE WAVEBUOY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# The loads statistics (docs/performance.md "Loads statistics").
add_executable(bench_stats bench_stats.cpp)
target_link_libraries(bench_stats PRIVATE wavebuoy::core benchmark::benchmark)
target_compile_options(bench_stats PRIVATE ${WAVEBUOY_WARNINGS})
target_compile_definitions(bench_stats PRIVATE WAVEBUOY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(convergence convergence.cpp)
target_link_libraries(convergence PRIVATE wavebuoy::core fmt::fmt)
target_compile_options(convergence PRIVATE ${WAVEBUOY_WARNINGS})

add_executable(design_study design_study.cpp)
target_link_libraries(design_study PRIVATE wavebuoy::core fmt::fmt)
target_compile_options(design_study PRIVATE ${WAVEBUOY_WARNINGS})

# The MPC solve (docs/performance.md "Control: MPC solve"), and the same QPs by other solvers for
# docs/dependencies.md: NLopt's SLSQP always; Ipopt (coinor-libipopt-dev) and ALGLIB
# (libalglib-dev, GPL: measured, not linked by the library) when installed.
add_executable(bench_mpc bench_mpc.cpp)
target_link_libraries(bench_mpc PRIVATE wavebuoy::core benchmark::benchmark NLopt::nlopt)
target_compile_options(bench_mpc PRIVATE ${WAVEBUOY_WARNINGS})
target_include_directories(bench_mpc PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_mpc PRIVATE WAVEBUOY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
pkg_check_modules(WAVEBUOY_BENCH_IPOPT QUIET ipopt)
if(WAVEBUOY_BENCH_IPOPT_FOUND)
  target_compile_definitions(bench_mpc PRIVATE WAVEBUOY_BENCH_IPOPT HAVE_CSTDDEF)
  target_include_directories(bench_mpc SYSTEM PRIVATE ${WAVEBUOY_BENCH_IPOPT_INCLUDE_DIRS})
  target_link_libraries(bench_mpc PRIVATE ${WAVEBUOY_BENCH_IPOPT_LINK_LIBRARIES})
endif()
find_library(WAVEBUOY_BENCH_ALGLIB alglib)
find_path(WAVEBUOY_BENCH_ALGLIB_INCLUDE libalglib/optimization.h)
if(WAVEBUOY_BENCH_ALGLIB AND WAVEBUOY_BENCH_ALGLIB_INCLUDE)
  target_compile_definitions(bench_mpc PRIVATE WAVEBUOY_BENCH_ALGLIB)
  target_link_libraries(bench_mpc PRIVATE ${WAVEBUOY_BENCH_ALGLIB})
endif()
