include(GoogleTest)

# wavebuoy_test(NAME LABEL source...) : one GoogleTest executable, registered with ctest under LABEL.
function(wavebuoy_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE wavebuoy::core GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${WAVEBUOY_WARNINGS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    WAVEBUOY_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    WAVEBUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

wavebuoy_test(test_config unit unit/test_config.cpp)
wavebuoy_test(test_hydro unit unit/test_hydro.cpp)
wavebuoy_test(test_hull unit unit/test_hull.cpp)
wavebuoy_test(test_drivetrain unit unit/test_drivetrain.cpp)
wavebuoy_test(test_integrators unit unit/test_integrators.cpp)
wavebuoy_test(test_simulate unit unit/test_simulate.cpp)
wavebuoy_test(test_io unit unit/test_io.cpp)
wavebuoy_test(test_alloc unit unit/test_alloc.cpp)
wavebuoy_test(test_bench unit unit/test_bench.cpp)
wavebuoy_test(test_generator unit unit/test_generator.cpp)
wavebuoy_test(test_chain unit unit/test_chain.cpp)
wavebuoy_test(test_chain_control unit unit/test_chain_control.cpp)
wavebuoy_test(test_calibrate unit unit/test_calibrate.cpp)
wavebuoy_test(test_sweep unit unit/test_sweep.cpp)
wavebuoy_test(test_optimize unit unit/test_optimize.cpp)
wavebuoy_test(test_batch unit unit/test_batch.cpp)
target_include_directories(test_batch PRIVATE ${PROJECT_SOURCE_DIR}/src/run)
wavebuoy_test(test_batch_cummins unit unit/test_batch_cummins.cpp)
target_include_directories(test_batch_cummins PRIVATE ${PROJECT_SOURCE_DIR}/src/run)
wavebuoy_test(test_sea_kernel unit unit/test_sea_kernel.cpp)
target_include_directories(test_sea_kernel PRIVATE ${PROJECT_SOURCE_DIR}/src/model)
wavebuoy_test(test_validation validation validation/test_energy_convergence.cpp)
wavebuoy_test(test_oes_sphere validation validation/test_oes_sphere.cpp)
wavebuoy_test(test_control_sphere validation validation/test_control_sphere.cpp)
wavebuoy_test(test_hull_hydrostatics validation validation/test_hull_hydrostatics.cpp)
wavebuoy_test(test_hull_dynamics validation validation/test_hull_dynamics.cpp)
target_include_directories(test_hull_dynamics PRIVATE ${PROJECT_SOURCE_DIR}/src/run)
wavebuoy_test(test_spectra unit unit/test_spectra.cpp)
wavebuoy_test(test_ndbc unit unit/test_ndbc.cpp)
wavebuoy_test(test_matrix unit unit/test_matrix.cpp)
wavebuoy_test(test_site unit unit/test_site.cpp)
wavebuoy_test(test_survival unit unit/test_survival.cpp)
wavebuoy_test(test_engine unit unit/test_engine.cpp)
wavebuoy_test(test_readers unit unit/test_readers.cpp)
wavebuoy_test(test_cummins unit unit/test_cummins.cpp)
wavebuoy_test(test_control unit unit/test_control.cpp)
target_include_directories(test_cummins PRIVATE ${PROJECT_SOURCE_DIR}/src/run)
wavebuoy_test(test_report unit unit/test_report.cpp)
wavebuoy_test(test_controls_study unit unit/test_controls_study.cpp)
wavebuoy_test(test_mpc unit unit/test_mpc.cpp)
wavebuoy_test(test_stats_fatigue unit unit/test_stats_fatigue.cpp)
wavebuoy_test(test_stats_extremes unit unit/test_stats_extremes.cpp)
wavebuoy_test(test_stats_contour unit unit/test_stats_contour.cpp)
wavebuoy_test(test_bem unit unit/test_bem.cpp)
# The test writes small bad .h5 files with the HDF5 C API.
target_include_directories(test_bem SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(test_bem PRIVATE ${HDF5_C_LIBRARIES} netCDF::netcdf)
wavebuoy_test(test_bem_hulls unit unit/test_bem_hulls.cpp)
target_link_libraries(test_bem_hulls PRIVATE netCDF::netcdf)
wavebuoy_test(test_mesh unit unit/test_mesh.cpp)
wavebuoy_test(test_hull_bem validation validation/test_hull_bem.cpp)
target_link_libraries(test_hull_bem PRIVATE netCDF::netcdf)

if(WAVEBUOY_BUILD_APPS)
  add_subdirectory(cli)
  # The HTML reports opened offline in headless Chromium (label browser): no console error, every
  # plot drawn with its traces, a screenshot that is not blank. Skipped (77) without Chromium,
  # ChromeDriver or Selenium; scripts/deps.sh installs them. The screenshots stay in
  # <build>/tests/report_screenshots/ to be looked at.
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND AND NOT WAVEBUOY_SANITIZE AND NOT WAVEBUOY_BUILD_FUZZ)
    add_test(NAME browser_reports
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/browser/check_reports.py"
              --wavebuoy $<TARGET_FILE:wavebuoy> --source-dir "${PROJECT_SOURCE_DIR}"
              --shots "${CMAKE_CURRENT_BINARY_DIR}/report_screenshots")
    set_tests_properties(browser_reports PROPERTIES LABELS browser TIMEOUT 900
                         SKIP_RETURN_CODE 77)
  endif()
endif()
# (infra) install / find_package consumer test goes below this line.
# Installs this build into a scratch prefix, then builds and runs tests/install/ (a consumer
# doing find_package(wavebuoy 0.1) + wavebuoy::core) against it.
add_test(NAME install_find_package
  COMMAND ${CMAKE_COMMAND}
    "-DSRC=${CMAKE_CURRENT_SOURCE_DIR}/install"
    "-DBIN=${CMAKE_CURRENT_BINARY_DIR}/install"
    "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
    "-DCONFIG=$<CONFIG>"
    "-DCXX=${CMAKE_CXX_COMPILER}"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
    "-DSANITIZE=${WAVEBUOY_SANITIZE}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake")
set_tests_properties(install_find_package PROPERTIES LABELS install TIMEOUT 300)
