cmake_minimum_required(VERSION 3.25)
project(wavebuoy VERSION 0.1.0 DESCRIPTION "Wave power buoy with mechanical PTO: simulation and design"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WAVEBUOY_BUILD_APPS "Build the wavebuoy command-line program" ON)
option(WAVEBUOY_BUILD_TESTS "Build the unit and validation tests" ON)
option(WAVEBUOY_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(WAVEBUOY_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(WAVEBUOY_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# The Python package (python/): on by default when Python 3 + pybind11 are found (python/deps.cmake
# also makes /usr/bin/python3 the interpreter unless -DPython3_EXECUTABLE=... is given).
include(python/deps.cmake)
option(WAVEBUOY_WITH_PYTHON "Build the Python package wavebuoy (pybind11, python/)"
       ${WAVEBUOY_PYTHON_DEFAULT})

# Multi-process sweeps under mpirun (Open MPI): on by default when MPI is found.
find_package(MPI COMPONENTS CXX QUIET)
option(WAVEBUOY_WITH_MPI "Share sweeps between MPI ranks (mpirun -np N wavebuoy sweep ...)"
       ${MPI_CXX_FOUND})
if(WAVEBUOY_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "WAVEBUOY_WITH_MPI needs MPI (Debian: libopenmpi-dev openmpi-bin)")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(WAVEBUOY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WAVEBUOY_BUILD_FUZZ)
  # Instrument everything (wavebuoy::core too) for libFuzzer coverage + ASan/UBSan; the fuzz
  # targets themselves add -fsanitize=fuzzer (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only.
set(WAVEBUOY_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)

find_package(Boost 1.74 REQUIRED)           # header-only: numeric/odeint
find_package(tomlplusplus 3.3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(Threads REQUIRED)             # parallel sweeps (std::thread)
find_package(NLopt 2.7 REQUIRED)           # calibration and design optimization
find_package(Eigen3 3.4 REQUIRED NO_MODULE) # small dense linear algebra (identifiability)
find_package(Pagmo 2.18 REQUIRED)          # NSGA-II Pareto fronts
# BEMIO .h5 hydrodynamic databases (HDF5 C API). FindHDF5 test-compiles C, hence C enabled here;
# wavebuoy::model links the library files it finds (absolute paths: consumers of an installed
# static wavebuoy::model need no FindHDF5, which needs C too).
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
# gzip-compressed data inputs (io/csv_columns.cpp: `wavebuoy contour --input FILE.csv.gz`); linked
# by its library file (absolute path, as HDF5).
find_package(ZLIB REQUIRED)
find_package(netCDF REQUIRED)              # Capytaine NetCDF hydrodynamic databases (C API)
# The MPC's QP solver (control/mpc.cpp, docs/dependencies.md): COIN-OR Clp, by its pkg-config
# file. wavebuoy::model links the library files it names (absolute paths, as for HDF5: consumers
# of an installed static wavebuoy::model need no pkg-config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED clp)

add_subdirectory(src)
if(WAVEBUOY_BUILD_APPS)
  find_package(CLI11 2.1 REQUIRED)
  add_subdirectory(apps/wavebuoy)
endif()
if(WAVEBUOY_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()
if(WAVEBUOY_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED)
  add_subdirectory(bench)
endif()
if(WAVEBUOY_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(WAVEBUOY_WITH_PYTHON)
  if(NOT WAVEBUOY_PYTHON_FOUND)
    message(FATAL_ERROR "WAVEBUOY_WITH_PYTHON needs Python 3 development files and pybind11 "
                        "(apt-get install python3-dev pybind11-dev)")
  endif()
  add_subdirectory(python)
endif()

# ---- install / export: find_package(wavebuoy) gives wavebuoy::core ----
install(DIRECTORY include/wavebuoy DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
install(EXPORT wavebuoyTargets NAMESPACE wavebuoy:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wavebuoy)
configure_package_config_file(cmake/wavebuoyConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wavebuoyConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wavebuoy)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wavebuoyConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wavebuoyConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/wavebuoyConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wavebuoy)
