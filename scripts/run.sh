#!/usr/bin/env bash
# Runs the main job: installs the Debian dependencies, builds wavebuoy (Release, in build/) and
# simulates the paper's Table 1 case on the embedded defaults. Extra arguments go to
# `wavebuoy simulate`, e.g.  bash scripts/run.sh --set pto.gear_ratio=2.2
# Works from any directory.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build"
jobs=$(nproc 2>/dev/null || echo 2)

bash "$root/scripts/deps.sh" >&2

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DWAVEBUOY_BUILD_APPS=ON -DWAVEBUOY_BUILD_TESTS=ON >&2
cmake --build "$build" --target wavebuoy -j"$jobs" >&2

exec "$build/apps/wavebuoy/wavebuoy" simulate "$@"
