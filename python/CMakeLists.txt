# The Python package `wavebuoy`: the pybind11 extension wavebuoy._core (linked with
# wavebuoy::core) plus the pure-Python modules, laid out as an importable package in the build tree
#   ${PROJECT_BINARY_DIR}/python/wavebuoy/{__init__.py, plot.py, _core*.so}
# so that `PYTHONPATH=<build>/python python3 -c "import wavebuoy"` works, and installed to
#   <prefix>/${WAVEBUOY_PYTHON_INSTALL_DIR}/wavebuoy   (default lib/python3/dist-packages).
# Python3 and pybind11 were found by python/deps.cmake.

set(WAVEBUOY_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the wavebuoy Python package (relative to the prefix)")
set(WAVEBUOY_PYTHON_BUILD_DIR "${PROJECT_BINARY_DIR}/python")
set(WAVEBUOY_PYTHON_PACKAGE_DIR "${WAVEBUOY_PYTHON_BUILD_DIR}/wavebuoy")

# NO_EXTRAS: no LTO (its serial-compilation warning) and no stripping.
pybind11_add_module(wavebuoy_python MODULE NO_EXTRAS src/module.cpp src/stats.cpp)
target_link_libraries(wavebuoy_python PRIVATE wavebuoy::core fmt::fmt)
target_compile_options(wavebuoy_python PRIVATE ${WAVEBUOY_WARNINGS})
set_target_properties(wavebuoy_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${WAVEBUOY_PYTHON_PACKAGE_DIR}")
# wavebuoy::core is static by default (BUILD_SHARED_LIBS off; setup.py sets it so for the wheel):
# linked into the module, no run path. A shared build finds it in <prefix>/lib from
# <prefix>/lib/python3/dist-packages/wavebuoy.
get_target_property(WAVEBUOY_MODEL_TYPE wavebuoy_model TYPE)
if(WAVEBUOY_MODEL_TYPE STREQUAL "SHARED_LIBRARY")
  set_target_properties(wavebuoy_python PROPERTIES INSTALL_RPATH "$ORIGIN/../../..")
endif()

# The pure-Python modules, copied into the build-tree package (reconfigured when they change).
set(WAVEBUOY_PYTHON_SOURCES wavebuoy/__init__.py wavebuoy/plot.py)
foreach(f IN LISTS WAVEBUOY_PYTHON_SOURCES)
  configure_file(${f} "${WAVEBUOY_PYTHON_BUILD_DIR}/${f}" COPYONLY)
endforeach()

install(TARGETS wavebuoy_python LIBRARY DESTINATION "${WAVEBUOY_PYTHON_INSTALL_DIR}/wavebuoy")
install(FILES ${WAVEBUOY_PYTHON_SOURCES} DESTINATION "${WAVEBUOY_PYTHON_INSTALL_DIR}/wavebuoy")

# ---- pytest, one ctest entry per test file (label `python`) ----
if(WAVEBUOY_BUILD_TESTS AND (WAVEBUOY_SANITIZE OR WAVEBUOY_BUILD_FUZZ))
  # An instrumented extension module cannot be loaded by a plain interpreter (no ASan runtime).
  message(STATUS "wavebuoy: sanitizer build, the Python tests are not registered")
elseif(WAVEBUOY_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, numpy"
                  RESULT_VARIABLE WAVEBUOY_HAVE_PYTEST OUTPUT_QUIET ERROR_QUIET)
  if(NOT WAVEBUOY_HAVE_PYTEST EQUAL 0)
    message(WARNING "wavebuoy: ${Python3_EXECUTABLE} has no pytest/numpy: the Python tests are "
                    "not registered (apt-get install python3-pytest python3-numpy)")
  else()
    set(WAVEBUOY_PYTHON_TEST_ENV "PYTHONPATH=${WAVEBUOY_PYTHON_BUILD_DIR}"
        "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
    if(TARGET wavebuoy)
      list(APPEND WAVEBUOY_PYTHON_TEST_ENV "WAVEBUOY_CLI=$<TARGET_FILE:wavebuoy>")
    endif()
    list(APPEND WAVEBUOY_PYTHON_TEST_ENV "WAVEBUOY_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    file(GLOB WAVEBUOY_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(test_file IN LISTS WAVEBUOY_PYTHON_TESTS)
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME python_${test_name}
        COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                --rootdir "${CMAKE_CURRENT_SOURCE_DIR}/tests" "${test_file}"
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
      set_tests_properties(python_${test_name} PROPERTIES
        LABELS python TIMEOUT 120 ENVIRONMENT "${WAVEBUOY_PYTHON_TEST_ENV}")
    endforeach()
  endif()
endif()
