#!/usr/bin/env bash
# CI of the Python package as a user installs it (docs/guide/python-install.md), offline, with
# Debian's /usr/bin/python3 and its packages:
#   1. a virtual environment with the system site packages (numpy, pytest, matplotlib, pandas);
#   2. `pip install --no-build-isolation --no-index .` from the repository root (setup.py builds
#      the extension through CMake: a minimal tree, the library and the module only);
#   3. from another folder, with no PYTHONPATH: `import wavebuoy` comes from the venv, and
#      wavebuoy.simulate() gives Table 1's 582.11 W;
#   4. the project's pytest suite (python/tests) against the installed package;
#   5. `python3 -m build --no-isolation --wheel`: a wheel that holds wavebuoy/_core*.so and the
#      pure modules, installed into a second venv and imported.
# Exits non-zero on any failure. Works from any directory.
#
#   bash scripts/ci_python_package.sh
#
# Environment: CMAKE_BUILD_PARALLEL_LEVEL (default: nproc), WAVEBUOY_CLI (the wavebuoy program for
# the tests that compare with it; default build/apps/wavebuoy/wavebuoy when it exists, else those
# tests are skipped). The CMake build of the package is kept in build-python/ (incremental, like
# build/ for scripts/test.sh); ccache is used when installed.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
python=/usr/bin/python3  # Debian's: its packages are the system site packages (not a pyenv python3)
start=$SECONDS

export CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc 2>/dev/null || echo 2)}
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
  export CMAKE_C_COMPILER_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER:-ccache}
fi
# Nothing of the caller's environment may make the package importable by another route.
unset PYTHONPATH PYTHONHOME PIP_INDEX_URL PIP_EXTRA_INDEX_URL
export PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg

tmp=$(mktemp -d "${TMPDIR:-/tmp}/wavebuoy-pypkg.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

step() { echo; echo "== $* ($((SECONDS - start)) s)"; }

step "1. venv with the system site packages ($python)"
"$python" -m venv --system-site-packages "$tmp/venv"
venv_python="$tmp/venv/bin/python"

step "2. pip install --no-build-isolation --no-index . (CMake, ${CMAKE_BUILD_PARALLEL_LEVEL} jobs)"
(cd "$root" && "$venv_python" -m pip install --no-build-isolation --no-index "$root")

step "2b. the installed extension: wavebuoy::core linked in, no run path, every library found"
so=$(ls "$tmp"/venv/lib/python3*/site-packages/wavebuoy/_core*.so)
echo "$so"
if readelf -d "$so" | grep -E '\((RPATH|RUNPATH)\)'; then
  echo "the extension carries a run path (the build machine's folders)" >&2
  exit 1
fi
if readelf -d "$so" | grep -E 'NEEDED.*libwavebuoy'; then
  echo "the extension needs a wavebuoy shared library: the wheel would not be self-contained" >&2
  exit 1
fi
if ldd "$so" | grep 'not found'; then
  echo "the extension needs libraries that are not installed" >&2
  exit 1
fi

step "3. import wavebuoy from another folder, no PYTHONPATH"
mkdir "$tmp/elsewhere"
(cd "$tmp/elsewhere" && "$venv_python" - "$tmp/venv" <<'PY'
import os
import sys

import wavebuoy
import wavebuoy._core

venv = os.path.realpath(sys.argv[1])
for module in (wavebuoy, wavebuoy._core):
    where = os.path.realpath(module.__file__)
    assert where.startswith(venv + os.sep), "{} imported from {}, not the venv".format(
        module.__name__, where)
print("wavebuoy", wavebuoy.__version__, "from", os.path.dirname(wavebuoy.__file__))
p = wavebuoy.simulate(timeseries=False).summary["mean_electrical_power_w"]
print("Table 1: mean electrical power {:.2f} W".format(p))
assert round(p, 2) == 582.11, p
PY
)

step "4. pytest python/tests against the installed package"
cli=${WAVEBUOY_CLI:-$root/build/apps/wavebuoy/wavebuoy}
if [[ -x "$cli" ]]; then
  export WAVEBUOY_CLI=$cli
else
  echo "no wavebuoy program at $cli: the tests that compare with the CLI are skipped"
  unset WAVEBUOY_CLI
fi
export WAVEBUOY_SOURCE_DIR=$root
(cd "$tmp/elsewhere" && "$venv_python" -m pytest -q -p no:cacheprovider \
  --rootdir "$root/python/tests" "$root/python/tests")

step "5. python3 -m build --no-isolation --wheel"
(cd "$root" && "$venv_python" -m build --no-isolation --wheel --outdir "$tmp/dist" "$root")
shopt -s nullglob
wheels=("$tmp"/dist/wavebuoy-*.whl)
if [[ ${#wheels[@]} -ne 1 ]]; then
  echo "expected one wheel in $tmp/dist, found ${#wheels[@]}" >&2
  exit 1
fi
"$venv_python" - "${wheels[0]}" <<'PY'
import sys
import zipfile

names = zipfile.ZipFile(sys.argv[1]).namelist()
print(sys.argv[1].rsplit("/", 1)[-1] + ":", len(names), "files")
for n in names:
    print("  " + n)
need = ["wavebuoy/__init__.py", "wavebuoy/plot.py"]
missing = [n for n in need if n not in names]
assert not missing, "missing from the wheel: {}".format(missing)
cores = [n for n in names if n.startswith("wavebuoy/_core") and n.endswith(".so")]
assert len(cores) == 1, "wavebuoy/_core*.so in the wheel: {}".format(cores)
stray = [n for n in names if not (n.startswith("wavebuoy/") or ".dist-info/" in n)]
assert not stray, "files outside the package in the wheel: {}".format(stray)
PY
"$python" -m venv --system-site-packages "$tmp/venv-wheel"
"$tmp/venv-wheel/bin/python" -m pip install --no-index --no-deps -q "${wheels[0]}"
(cd "$tmp/elsewhere" && "$tmp/venv-wheel/bin/python" -c \
  "import wavebuoy; assert '/venv-wheel/' in wavebuoy.__file__; print('wheel:', wavebuoy.__file__)")

step "done: the Python package installs, imports and passes its tests"
