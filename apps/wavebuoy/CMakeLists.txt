add_executable(wavebuoy main.cpp cli_common.cpp cmd_simulate.cpp cmd_bench.cpp cmd_calibrate.cpp plot.cpp cmd_sweep.cpp)
target_link_libraries(wavebuoy PRIVATE wavebuoy::core CLI11::CLI11 fmt::fmt)
target_compile_options(wavebuoy PRIVATE ${WAVEBUOY_WARNINGS})
install(TARGETS wavebuoy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
