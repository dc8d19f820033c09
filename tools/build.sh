#!/usr/bin/env bash
# configure and build cablesim in ./build (Release, -O2, for this machine's
# CPU unless -DCABLESIM_NATIVE=OFF is set in the build folder, see CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
