# Two libraries, by layer (README "Layout"):
#   wavebuoy::model   the physics and one run: model/ (pieces, hybrid systems, integrators), sea/
#                     (spectra, records, NDBC), config/ (schema, TOML/JSON, validation), run/
#                     (simulate, summary, bench, SIMD batch) and io/. Links no optimizer.
#   wavebuoy::design  studies above it: study/ (evaluation engine, problem, sweep, optimize,
#                     pareto, matrix and AEP, calibrate, study paper) and stats/ (the loads
#                     statistics: contours, extremes, rainflow; knows no model); links NLopt,
#                     pagmo, Eigen.
#   wavebuoy::core    both (what the program, the Python package and most users link).
add_library(wavebuoy_model
  model/types.cpp
  model/drivetrain.cpp
  model/waves.cpp
  model/hydro.cpp
  model/hull.cpp
  model/sea_kernel.cpp
  model/sea_kernel_baseline.cpp
  model/sea_kernel_avx2.cpp
  model/sea_kernel_avx512.cpp
  model/buoy_system.cpp
  model/buoy_system_cummins.cpp
  model/radiation.cpp
  model/bench_system.cpp
  model/chain_system.cpp
  model/chain_bench.cpp
  model/chain_actuated.cpp
  sea/spectra.cpp
  sea/ndbc.cpp
  config/schema.cpp
  config/text.cpp
  config/suggest.cpp
  config/load.cpp
  config/layers.cpp
  config/validate.cpp
  config/write.cpp
  config/hull_config.cpp
  control/chain_policy.cpp
  run/inputs.cpp
  run/hull_report.cpp
  run/simulate.cpp
  run/simulate_cummins.cpp
  run/simulate_chain.cpp
  run/simulate_control.cpp
  run/simulate_chain_control.cpp
  run/summary.cpp
  run/responses.cpp
  run/bench.cpp
  run/batch.cpp
  run/batch_kernel_baseline.cpp
  run/batch_kernel_avx2.cpp
  run/batch_kernel_avx512.cpp
  run/batch_cummins.cpp
  run/batch_cummins_kernel_baseline.cpp
  run/batch_cummins_kernel_avx2.cpp
  run/batch_cummins_kernel_avx512.cpp
  io/io.cpp
  io/csv_columns.cpp
  io/mesh.cpp
  bem/database.cpp
  bem/read_h5.cpp
  bem/read_nc.cpp
  bem/read_wamit.cpp
  bem/hulme.cpp
  bem/fit.cpp
  control/mpc.cpp
)
add_library(wavebuoy::model ALIAS wavebuoy_model)
set_target_properties(wavebuoy_model PROPERTIES EXPORT_NAME model OUTPUT_NAME wavebuoy_model
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(wavebuoy_model PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wavebuoy_model PUBLIC cxx_std_20)
target_link_libraries(wavebuoy_model
  PUBLIC nlohmann_json::nlohmann_json Boost::headers Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt ${HDF5_C_LIBRARIES} netCDF::netcdf
          ${CLP_LINK_LIBRARIES} ${ZLIB_LIBRARIES})
# Eigen (header-only) for the radiation fit's SVD and eigenvalues (bem/fit.cpp) and the MPC's
# matrix exponential (control/mpc.cpp): its include directory only, so that nothing of it appears in the model's link interface (no optimizer
# stack; tests/install checks it).
target_include_directories(wavebuoy_model SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${CLP_INCLUDE_DIRS} ${ZLIB_INCLUDE_DIRS}
  $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(wavebuoy_model PRIVATE ${CLP_CFLAGS_OTHER})
target_compile_options(wavebuoy_model PRIVATE ${WAVEBUOY_WARNINGS} -fno-math-errno)

add_library(wavebuoy_design
  study/engine.cpp
  study/problem.cpp
  study/sweep.cpp
  study/sweep_files.cpp
  study/optimize.cpp
  study/study.cpp
  study/controls.cpp
  study/matrix.cpp
  study/site.cpp
  study/calibrate.cpp
  study/survival.cpp
  stats/detail.cpp
  stats/fatigue.cpp
  stats/extremes.cpp
  stats/contour.cpp
)
add_library(wavebuoy::design ALIAS wavebuoy_design)
set_target_properties(wavebuoy_design PROPERTIES EXPORT_NAME design OUTPUT_NAME wavebuoy_design
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(wavebuoy_design PUBLIC wavebuoy_model
  PRIVATE fmt::fmt NLopt::nlopt Eigen3::Eigen Pagmo::pagmo)
target_compile_options(wavebuoy_design PRIVATE ${WAVEBUOY_WARNINGS} -fno-math-errno)

# HTML reports (report/, docs/guide/report.md): above the studies, knows only the documents the
# commands write (JSON, CSV). Embeds plotly.js from Debian's python3-plotly (MIT licence) and the
# page's own style and script, byte for byte (report/assets.cpp, .incbin).
find_file(WAVEBUOY_PLOTLY_JS NAMES plotly.min.js plotly.js
  PATHS /usr/share/python3-plotly /usr/share/javascript/plotly NO_DEFAULT_PATH
  DOC "plotly.js embedded in wavebuoy's HTML reports (Debian: python3-plotly)")
if(NOT WAVEBUOY_PLOTLY_JS)
  message(FATAL_ERROR "wavebuoy's HTML reports embed plotly.js: apt-get install python3-plotly "
                      "(or -DWAVEBUOY_PLOTLY_JS=/path/to/plotly.min.js)")
endif()
file(READ ${WAVEBUOY_PLOTLY_JS} WAVEBUOY_PLOTLY_HEAD LIMIT 200)
string(REGEX MATCH "plotly\\.js v[0-9.]+" WAVEBUOY_PLOTLY_VERSION "${WAVEBUOY_PLOTLY_HEAD}")
message(STATUS "wavebuoy reports embed ${WAVEBUOY_PLOTLY_VERSION} (${WAVEBUOY_PLOTLY_JS})")
add_library(wavebuoy_report report/report.cpp report/builders.cpp report/assets.cpp)
add_library(wavebuoy::report ALIAS wavebuoy_report)
set_target_properties(wavebuoy_report PROPERTIES EXPORT_NAME report OUTPUT_NAME wavebuoy_report
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(wavebuoy_report PUBLIC nlohmann_json::nlohmann_json wavebuoy_model
  PRIVATE fmt::fmt)
target_compile_options(wavebuoy_report PRIVATE ${WAVEBUOY_WARNINGS})
set(WAVEBUOY_REPORT_CSS ${CMAKE_CURRENT_SOURCE_DIR}/report/report.css)
set(WAVEBUOY_REPORT_JS ${CMAKE_CURRENT_SOURCE_DIR}/report/report.js)
set_source_files_properties(report/assets.cpp PROPERTIES
  OBJECT_DEPENDS "${WAVEBUOY_PLOTLY_JS};${WAVEBUOY_REPORT_CSS};${WAVEBUOY_REPORT_JS}"
  COMPILE_DEFINITIONS
  "WAVEBUOY_REPORT_PLOTLY_JS=\"${WAVEBUOY_PLOTLY_JS}\";WAVEBUOY_REPORT_CSS=\"${WAVEBUOY_REPORT_CSS}\";WAVEBUOY_REPORT_JS=\"${WAVEBUOY_REPORT_JS}\"")

add_library(wavebuoy_core INTERFACE)
add_library(wavebuoy::core ALIAS wavebuoy_core)
set_target_properties(wavebuoy_core PROPERTIES EXPORT_NAME core)
target_link_libraries(wavebuoy_core INTERFACE wavebuoy_model wavebuoy_design wavebuoy_report)

# The paper's prototype measurements, compiled in (data/prototype_measurements.csv).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/data/prototype_measurements.csv)
file(READ ${PROJECT_SOURCE_DIR}/data/prototype_measurements.csv WAVEBUOY_PROTOTYPE_CSV)
configure_file(study/prototype_data.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/prototype_data.inc @ONLY)
# The OES Task 10 sphere's WAMIT report, compiled in for `study controls` (data/README.md).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/sphere.out)
file(READ ${PROJECT_SOURCE_DIR}/data/sphere.out WAVEBUOY_SPHERE_OUT)
configure_file(study/sphere_out.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sphere_out.inc @ONLY)
target_include_directories(wavebuoy_design PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(${PROJECT_SOURCE_DIR}/include/wavebuoy/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/wavebuoy/version.hpp @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/wavebuoy/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wavebuoy)
install(TARGETS wavebuoy_model wavebuoy_design wavebuoy_report wavebuoy_core EXPORT wavebuoyTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The batch kernel is compiled three times and chosen at run time (batch_kernel.hpp): AVX-512
# (8 lanes) or AVX2 (4 lanes) where the CPU has it. No FMA (-mno-fma, -ffp-contract=off): no
# contraction, the same results as the baseline build.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(run/batch_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx2;-mno-fma;-ffp-contract=off")
  set_source_files_properties(run/batch_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512dq;-mavx512vl;-mno-fma;-ffp-contract=off")
  # The Cummins batch kernel (batch_cummins_kernel.hpp), with the same flags.
  set_source_files_properties(run/batch_cummins_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx2;-mno-fma;-ffp-contract=off")
  set_source_files_properties(run/batch_cummins_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512dq;-mavx512vl;-mno-fma;-ffp-contract=off")
endif()
# The sea kernels (model/sea_kernel.hpp), likewise: baseline, AVX2 and AVX-512, chosen at run time,
# all without contraction (-ffp-contract=off everywhere, so that no target fuses a * b + c), the
# same bits as the scalar reference in sea_kernel.cpp; and hydro.cpp's hydro::expm1_large, whose
# operations the batch kernels repeat (docs/model.md §3).
set_source_files_properties(model/sea_kernel.cpp model/sea_kernel_baseline.cpp model/hydro.cpp
  PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(model/sea_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx2;-mno-fma;-ffp-contract=off;-Wno-psabi")
  set_source_files_properties(model/sea_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512dq;-mno-fma;-ffp-contract=off;-Wno-psabi")
else()
  set_source_files_properties(model/sea_kernel_avx2.cpp model/sea_kernel_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
endif()
# docs/model.md §14: the Cummins runs instantiate the integrators four times in one translation
# unit; a larger inlining budget there keeps the right-hand side and the forces inlined into the
# stepping loops as they are for the paper's system (simulate.cpp).
set_source_files_properties(run/simulate_cummins.cpp model/buoy_system_cummins.cpp PROPERTIES
  COMPILE_OPTIONS "--param=inline-unit-growth=400;--param=large-function-growth=400")
