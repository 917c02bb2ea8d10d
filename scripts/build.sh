#!/usr/bin/env bash
# Configures and builds roughlabel (Release, tests and benchmarks included) in ./build.
# Extra arguments go to CMake's configure step, e.g. -DROUGHLABEL_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${ROUGHLABEL_BUILD_DIR:-build}"
GENERATOR=()
if command -v ninja > /dev/null; then GENERATOR=(-G Ninja); fi
# ccache, where installed, makes a rebuild of an unchanged file a cache hit (not required).
LAUNCHER=()
if command -v ccache > /dev/null; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" "${GENERATOR[@]}" "${LAUNCHER[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
elif [ $# -gt 0 ]; then
  cmake -S . -B "$BUILD_DIR" "$@"
fi
cmake --build "$BUILD_DIR" -j2
