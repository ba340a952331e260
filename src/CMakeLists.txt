add_library(wavebuoy_core
  config.cpp
  hydro.cpp
  waves.cpp
  buoy_system.cpp
  simulate.cpp
  summary.cpp
  bench_system.cpp
  bench.cpp
  io.cpp
  calibrate.cpp
  sweep.cpp
  problem.cpp
  optimize.cpp
  study.cpp
  batch.cpp
  batch_kernel_baseline.cpp
  batch_kernel_avx2.cpp
  spectra.cpp
  ndbc.cpp
  matrix.cpp
)
add_library(wavebuoy::core ALIAS wavebuoy_core)
set_target_properties(wavebuoy_core PROPERTIES EXPORT_NAME core OUTPUT_NAME wavebuoy
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(wavebuoy_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wavebuoy_core PUBLIC cxx_std_20)
target_link_libraries(wavebuoy_core
  PUBLIC nlohmann_json::nlohmann_json Boost::headers Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
# The paper's prototype measurements, compiled in (data/prototype_measurements.csv).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/data/prototype_measurements.csv)
file(READ ${PROJECT_SOURCE_DIR}/data/prototype_measurements.csv WAVEBUOY_PROTOTYPE_CSV)
configure_file(prototype_data.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/prototype_data.inc @ONLY)
target_include_directories(wavebuoy_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(wavebuoy_core PRIVATE NLopt::nlopt Eigen3::Eigen Pagmo::pagmo)
target_compile_options(wavebuoy_core PRIVATE ${WAVEBUOY_WARNINGS} -fno-math-errno)
configure_file(${PROJECT_SOURCE_DIR}/include/wavebuoy/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/wavebuoy/version.hpp @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/wavebuoy/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wavebuoy)
install(TARGETS wavebuoy_core EXPORT wavebuoyTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The batch kernel is compiled twice and chosen at run time (batch_kernel.hpp): AVX2 where the
# CPU has it. -mavx2 without -mfma: no contraction, the same results as the baseline build.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(batch_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
endif()
