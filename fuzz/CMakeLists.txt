# libFuzzer targets. Configure with clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DWAVEBUOY_BUILD_FUZZ=ON \
#         -DWAVEBUOY_BUILD_TESTS=OFF -DWAVEBUOY_BUILD_BENCH=OFF -DWAVEBUOY_BUILD_APPS=OFF
#   cmake --build build-fuzz --target fuzz_config   (or fuzz_stdmet, fuzz_swden, fuzz_record,
#                                                    fuzz_tension, fuzz_experiments, fuzz_power_matrix, fuzz_wamit,
#                                                    fuzz_radiation_fit, fuzz_load_table,
#                                                    fuzz_csv_columns)
#   cp -r fuzz/corpus/config /tmp/corpus && build-fuzz/fuzz/fuzz_config -max_total_time=60 /tmp/corpus
# The top-level CMakeLists.txt compiles everything (wavebuoy::core too) with
# -fsanitize=fuzzer-no-link,address,undefined when WAVEBUOY_BUILD_FUZZ is ON.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WAVEBUOY_BUILD_FUZZ needs clang with libFuzzer "
                      "(-DCMAKE_CXX_COMPILER=clang++; Debian: clang libclang-rt-14-dev); "
                      "the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()

set(WAVEBUOY_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)

foreach(target fuzz_config fuzz_stdmet fuzz_swden fuzz_record fuzz_tension fuzz_experiments
               fuzz_power_matrix fuzz_wamit fuzz_radiation_fit fuzz_load_table
               fuzz_csv_columns)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE wavebuoy::core)
  target_compile_options(${target} PRIVATE ${WAVEBUOY_FUZZ_FLAGS} ${WAVEBUOY_WARNINGS})
  target_link_options(${target} PRIVATE ${WAVEBUOY_FUZZ_FLAGS})
endforeach()
