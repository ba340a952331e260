# Minimal consumers of an installed wavebuoy: find_package(wavebuoy), then one program on
# wavebuoy::core (the umbrella header) and one on wavebuoy::model alone (no optimizer libraries).
# Driven by run_install_test.cmake (ctest: install_find_package, label "install").
cmake_minimum_required(VERSION 3.25)
project(wavebuoy_install_consumer LANGUAGES CXX)

find_package(wavebuoy 0.1 REQUIRED)

# Must have found the freshly installed package, not a build tree or another install.
if(DEFINED WAVEBUOY_EXPECTED_PREFIX)
  file(REAL_PATH "${WAVEBUOY_EXPECTED_PREFIX}" expected)
  file(REAL_PATH "${wavebuoy_DIR}" found)
  string(FIND "${found}/" "${expected}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "found wavebuoy in ${found}, expected it under ${expected}")
  endif()
endif()
message(STATUS "wavebuoy ${wavebuoy_VERSION} from ${wavebuoy_DIR}")

foreach(target core model design)
  if(NOT TARGET wavebuoy::${target})
    message(FATAL_ERROR "find_package(wavebuoy) did not define wavebuoy::${target}")
  endif()
endforeach()
get_target_property(model_links wavebuoy::model INTERFACE_LINK_LIBRARIES)
foreach(lib IN LISTS model_links)
  if(lib MATCHES "nlopt|pagmo|Pagmo|Eigen")
    message(FATAL_ERROR "wavebuoy::model links ${lib}: the model must not need the optimizers")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wavebuoy::core)
add_executable(model_consumer model_main.cpp)
target_link_libraries(model_consumer PRIVATE wavebuoy::model)
set_target_properties(consumer model_consumer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  RUNTIME_OUTPUT_DIRECTORY_DEBUG ${CMAKE_BINARY_DIR}/bin
  RUNTIME_OUTPUT_DIRECTORY_RELEASE ${CMAKE_BINARY_DIR}/bin
  RUNTIME_OUTPUT_DIRECTORY_RELWITHDEBINFO ${CMAKE_BINARY_DIR}/bin
  RUNTIME_OUTPUT_DIRECTORY_MINSIZEREL ${CMAKE_BINARY_DIR}/bin)
