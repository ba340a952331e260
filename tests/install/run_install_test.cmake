# ctest install_find_package: installs the wavebuoy build tree into a scratch prefix, then
# configures, builds and runs the consumer project in this folder against that prefix.
#   cmake -DSRC=<this folder> -DBIN=<scratch folder> -DBUILD_DIR=<wavebuoy build tree>
#         [-DCONFIG=<build type>] [-DCXX=<compiler>] [-DGENERATOR=<generator>]
#         [-DMAKE_PROGRAM=<make>] [-DSANITIZE=ON|OFF] -P run_install_test.cmake
cmake_minimum_required(VERSION 3.25)

foreach(var SRC BIN BUILD_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${BIN}/prefix")
set(consumer_build "${BIN}/consumer-build")
file(REMOVE_RECURSE "${prefix}" "${consumer_build}")

function(run step)
  string(JOIN " " shown ${ARGN})
  message(STATUS "[install test] ${step}: ${shown}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[install test] ${step} failed (${rc})")
  endif()
endfunction()

set(config_args)
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()

# 1. Install.
run("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" ${config_args})
file(GLOB_RECURSE package_config "${prefix}/*/wavebuoyConfig.cmake")
if(NOT package_config OR NOT EXISTS "${prefix}/include/wavebuoy/wavebuoy.hpp"
   OR NOT EXISTS "${prefix}/include/wavebuoy/version.hpp")
  message(FATAL_ERROR "[install test] the install under ${prefix} lacks wavebuoyConfig.cmake "
                      "or the headers")
endif()

# 2. Configure the consumer against the prefix only.
set(configure_args -S "${SRC}" -B "${consumer_build}"
  "-DCMAKE_PREFIX_PATH=${prefix}" "-DWAVEBUOY_EXPECTED_PREFIX=${prefix}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(GENERATOR)
  list(APPEND configure_args -G "${GENERATOR}")
endif()
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CXX)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX}")
endif()
if(CONFIG)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
if(SANITIZE)
  # A sanitized static wavebuoy::core needs the sanitizer runtimes at link time.
  list(APPEND configure_args "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
run("configure consumer" "${CMAKE_COMMAND}" ${configure_args})

# 3. Build and run it.
run("build consumer" "${CMAKE_COMMAND}" --build "${consumer_build}" ${config_args})
run("run consumer" "${consumer_build}/bin/consumer")
run("run model consumer" "${consumer_build}/bin/model_consumer")
message(STATUS "[install test] passed")
