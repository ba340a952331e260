#!/usr/bin/env bash
# The single list of Debian 12 packages that wavebuoy needs to build, test, fuzz and run its
# Python/optimizer parts. Installs with apt-get only what is missing.
#
#   bash scripts/deps.sh         # install what is missing
#   source scripts/deps.sh       # same, from another script; defines WAVEBUOY_APT_PACKAGES
#   WAVEBUOY_DEPS_CHECK_ONLY=1 bash scripts/deps.sh   # list what is missing, exit 1 if any
#
# To add a dependency: add its Debian package name to WAVEBUOY_APT_PACKAGES below.

WAVEBUOY_APT_PACKAGES=(
  # --- toolchain ---
  build-essential
  cmake
  git
  pkg-config
  # --- C++ libraries of wavebuoy::core and the CLI ---
  libboost-dev          # Boost.Odeint (header-only)
  libtomlplusplus-dev   # TOML configuration files
  nlohmann-json3-dev    # JSON output / Python dict configs
  libfmt-dev
  libcli11-dev          # command-line parsing of apps/wavebuoy
  libhdf5-dev           # BEM databases: WEC-Sim BEMIO .h5 (HDF5 C API)
  libnetcdf-dev         # BEM databases: Capytaine NetCDF (netCDF C API)
  coinor-libclp-dev     # the MPC's QP solver (COIN-OR Clp, control/mpc.cpp)
  zlib1g-dev            # gzip-compressed data inputs (io/csv_columns.cpp: contour --input X.csv.gz)
  # --- tests and benchmarks ---
  libgtest-dev
  libbenchmark-dev
  # --- fuzzing (libFuzzer) and sanitizers with clang ---
  clang
  libclang-rt-14-dev
  clang-format          # the formatting check of .ci/run
  # --- optimizer and Python bindings / plotting ---
  libnlopt-cxx-dev
  libeigen3-dev
  libpagmo-dev          # multi-objective optimization (NSGA-II Pareto fronts)
  # --- multi-node sweeps (WAVEBUOY_WITH_MPI) ---
  libopenmpi-dev
  openmpi-bin
  pybind11-dev
  python3-dev
  python3-numpy
  python3-matplotlib
  python3-pytest
  python3-scipy         # bench/peers.py: the solve_ivp peer
  python3-pandas        # Result.to_pandas() and its test
  # --- the Python package (pip install ., python3 -m build: scripts/ci_python_package.sh) ---
  python3-setuptools    # the PEP 517 backend of setup.py (its build_ext runs CMake)
  python3-wheel
  python3-pip
  python3-venv
  python3-build
  # --- figures (wavebuoy --plot) ---
  gnuplot-nox
  # --- HTML reports (wavebuoy report): plotly.js embedded in every page, and the browser test
  #     that opens them offline (tests/browser/check_reports.py) ---
  python3-plotly        # /usr/share/python3-plotly/plotly.js (MIT), compiled into the reports
  chromium
  chromium-driver
  python3-selenium
  python3-pil
  # --- the documentation site (mkdocs.yml, scripts/ci_docs.sh) ---
  mkdocs
)

# Prints the packages of WAVEBUOY_APT_PACKAGES that are not installed, one a line.
wavebuoy_missing_packages() {
  local pkg status
  for pkg in "${WAVEBUOY_APT_PACKAGES[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
    if [[ "$status" != "install ok installed" ]]; then
      printf '%s\n' "$pkg"
    fi
  done
}

# Installs the missing packages; runs `apt-get update` once, only if something is missing.
wavebuoy_install_deps() {
  local -a missing=() sudo=()
  local pkg
  while IFS= read -r pkg; do
    [[ -n "$pkg" ]] && missing+=("$pkg")
  done < <(wavebuoy_missing_packages)

  if ((${#missing[@]} == 0)); then
    echo "deps.sh: all ${#WAVEBUOY_APT_PACKAGES[@]} Debian packages are installed"
    return 0
  fi
  echo "deps.sh: missing Debian packages: ${missing[*]}"
  if [[ -n "${WAVEBUOY_DEPS_CHECK_ONLY:-}" ]]; then
    return 1
  fi

  if ((EUID != 0)); then
    if command -v sudo >/dev/null 2>&1; then
      sudo=(sudo -E)
    else
      echo "deps.sh: not root and no sudo: install the packages above by hand" >&2
      return 1
    fi
  fi

  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -q || return 1
  "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" || return 1

  # Verify: a package name that apt resolved to something else would still be missing here.
  missing=()
  while IFS= read -r pkg; do
    [[ -n "$pkg" ]] && missing+=("$pkg")
  done < <(wavebuoy_missing_packages)
  if ((${#missing[@]} != 0)); then
    echo "deps.sh: still missing after apt-get install: ${missing[*]}" >&2
    return 1
  fi
  echo "deps.sh: installed the missing packages"
}

if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
  # Executed: strict mode is safe here, it does not leak into a caller's shell.
  set -euo pipefail
  wavebuoy_install_deps
else
  # Sourced: do not change the caller's shell options; report the status.
  wavebuoy_install_deps
fi
