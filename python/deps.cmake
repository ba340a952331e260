# Included from the top-level CMakeLists.txt before option(WAVEBUOY_WITH_PYTHON): finds Python 3
# (interpreter + development files for extension modules) and Debian's pybind11 (CONFIG package),
# and sets WAVEBUOY_PYTHON_FOUND and WAVEBUOY_PYTHON_DEFAULT, the option's default (off for
# sanitizer and fuzzing builds: an instrumented extension cannot be loaded by a plain python3).
#
# The interpreter: /usr/bin/python3 unless the user names one (-DPython3_EXECUTABLE=...). On a
# machine with a pyenv/conda python3 first on PATH, the Debian packages python3-numpy,
# -matplotlib, -pandas and -pytest belong to /usr/bin/python3, so that is the one the extension
# module is built for and the tests are run with.
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter of the wavebuoy Python package")
elseif(NOT DEFINED Python3_EXECUTABLE AND DEFINED PYTHON_EXECUTABLE)
  set(Python3_EXECUTABLE "${PYTHON_EXECUTABLE}" CACHE FILEPATH "Python 3 interpreter of the wavebuoy Python package")
endif()
set(WAVEBUOY_PYTHON_FOUND OFF)
find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  # Python3_FOUND makes pybind11 use FindPython3's interpreter (pybind11NewTools).
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(WAVEBUOY_PYTHON_FOUND ON)
  endif()
endif()
set(WAVEBUOY_PYTHON_DEFAULT ${WAVEBUOY_PYTHON_FOUND})
if(WAVEBUOY_SANITIZE OR WAVEBUOY_BUILD_FUZZ)
  set(WAVEBUOY_PYTHON_DEFAULT OFF)
endif()
if(WAVEBUOY_PYTHON_FOUND)
  message(STATUS "wavebuoy Python package: Python ${Python3_VERSION} (${Python3_EXECUTABLE}), "
                 "pybind11 ${pybind11_VERSION}")
else()
  message(STATUS "wavebuoy Python package: off (needs python3-dev and pybind11-dev)")
endif()
