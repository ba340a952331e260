add_executable(wavebuoy main.cpp cli_common.cpp cmd_simulate.cpp cmd_bench.cpp cmd_calibrate.cpp plot.cpp cmd_sweep.cpp cmd_optimize.cpp cmd_study.cpp cmd_matrix.cpp cmd_hydro.cpp cmd_hull.cpp cmd_report.cpp
  cmd_contour.cpp cmd_extremes.cpp cmd_loads.cpp stats_input.cpp cmd_survival.cpp
  mpi_transport.cpp)
target_link_libraries(wavebuoy PRIVATE wavebuoy::core CLI11::CLI11 fmt::fmt)
target_compile_options(wavebuoy PRIVATE ${WAVEBUOY_WARNINGS})
if(WAVEBUOY_WITH_MPI)
  target_link_libraries(wavebuoy PRIVATE MPI::MPI_CXX)
  target_compile_definitions(wavebuoy PRIVATE WAVEBUOY_WITH_MPI)
endif()
install(TARGETS wavebuoy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
