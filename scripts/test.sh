#!/usr/bin/env bash
# Builds wavebuoy (Release, in build/) and runs every test with ctest. Exits non-zero if the
# build or any test fails. Works from any directory.
#   bash scripts/test.sh            # all tests
#   bash scripts/test.sh -L unit    # extra arguments go to ctest
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=$(nproc 2>/dev/null || echo 2)

bash "$root/scripts/deps.sh"

cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release \
  -DWAVEBUOY_BUILD_APPS=ON -DWAVEBUOY_BUILD_TESTS=ON
cmake --build "$root/build" -j"$jobs"

# The README's test command (run from the repository root).
cd "$root"
ctest --test-dir build --output-on-failure -j2 "$@"
