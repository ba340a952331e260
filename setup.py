"""Builds the Python package `wavebuoy` through the project's CMake (PEP 517, setuptools backend).

The pybind11 cmake_example pattern: a setuptools build_ext whose one extension, wavebuoy._core,
is built by CMake, not by setuptools. It configures a minimal tree (the library and the Python
module only: no program, tests, benchmarks, fuzzing or MPI), builds the target wavebuoy_python and
copies the module into the package. wavebuoy::core is linked statically into the module
(BUILD_SHARED_LIBS=OFF), so the wheel holds one self-contained extension; it links Debian's
shared libraries (fmt, HDF5, netCDF, NLopt, pagmo, ...) from the system, like any Debian build.

Environment:
  CMAKE_BUILD_PARALLEL_LEVEL   parallel compile jobs (default: the number of CPUs)
  CMAKE_CXX_COMPILER_LAUNCHER  e.g. ccache (CMake reads it from the environment)
  WAVEBUOY_CMAKE_ARGS          extra CMake arguments, split as a shell would (shlex)
  WAVEBUOY_CMAKE_BUILD_DIR     the CMake build folder (default: build-python/cmake-<python tag>)

The metadata is in pyproject.toml; the version is the CMake project's (CMakeLists.txt).
docs/guide/python-install.md describes the installation.
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build import build
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def cmake_project_version():
    """The VERSION of CMakeLists.txt's project(): the package's version (one source)."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"project\(\s*wavebuoy\s+VERSION\s+([0-9]+(?:\.[0-9]+)*)", text)
    if m is None:
        raise RuntimeError("CMakeLists.txt: no `project(wavebuoy VERSION x.y.z` found")
    return m.group(1)


class BuildOutsideTheCMakeTree(build):
    """setuptools' folders in build-python/, not build/: build/ is the CMake build of
    scripts/test.sh and the developers' guide (its python/wavebuoy is the build-tree package)."""

    def initialize_options(self):
        super().initialize_options()
        self.build_base = "build-python"


class CMakeExtension(Extension):
    """An extension built by CMake: `target` of the project in `source_dir`, whose built file is
    `built` (a glob, relative to the CMake build folder)."""

    def __init__(self, name, target, built, source_dir=ROOT):
        super().__init__(name, sources=[])
        self.target = target
        self.built = built
        self.source_dir = Path(source_dir)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if not isinstance(ext, CMakeExtension):
            super().build_extension(ext)
            return
        cmake = shutil.which("cmake")
        if cmake is None:
            raise RuntimeError("building wavebuoy needs CMake (Debian: apt-get install cmake)")
        tag = sys.implementation.cache_tag  # e.g. cpython-311
        build_dir = Path(os.environ.get("WAVEBUOY_CMAKE_BUILD_DIR") or
                         Path(self.build_temp).parent / "cmake-{}".format(tag)).resolve()
        build_dir.mkdir(parents=True, exist_ok=True)
        config = "Debug" if self.debug else "Release"
        args = [
            "-S", str(ext.source_dir), "-B", str(build_dir),
            "-DCMAKE_BUILD_TYPE=" + config,
            # This interpreter (a venv's python3 too): the module's ABI tag is setuptools'.
            "-DPython3_EXECUTABLE=" + sys.executable,
            "-DWAVEBUOY_WITH_PYTHON=ON",
            "-DWAVEBUOY_BUILD_APPS=OFF",
            "-DWAVEBUOY_BUILD_TESTS=OFF",
            "-DWAVEBUOY_BUILD_BENCH=OFF",
            "-DWAVEBUOY_BUILD_FUZZ=OFF",
            "-DWAVEBUOY_WITH_MPI=OFF",
            # wavebuoy::core static, inside the module: a self-contained extension, and no run
            # path of the build machine in it (CMake's build RPATH, e.g. HDF5's folder).
            "-DBUILD_SHARED_LIBS=OFF",
            "-DCMAKE_SKIP_BUILD_RPATH=ON",
        ]
        args += shlex.split(os.environ.get("WAVEBUOY_CMAKE_ARGS", ""))
        subprocess.run([cmake, *args], check=True)

        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(
            self.parallel or os.cpu_count() or 1)
        subprocess.run([cmake, "--build", str(build_dir), "--config", config, "--target",
                        ext.target, "--parallel", jobs], check=True)

        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = sorted(build_dir.glob(ext.built + suffix))
        if len(built) != 1:
            raise RuntimeError("CMake built {} files {}{} in {}: {}".format(
                len(built), ext.built, suffix, build_dir, [str(p) for p in built]))
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)
        shutil.copymode(built[0], target)


setup(
    version=cmake_project_version(),
    packages=["wavebuoy"],
    package_dir={"wavebuoy": "python/wavebuoy"},
    ext_modules=[CMakeExtension("wavebuoy._core", target="wavebuoy_python",
                                built="python/wavebuoy/_core")],
    cmdclass={"build": BuildOutsideTheCMakeTree, "build_ext": CMakeBuild},
    zip_safe=False,
)
