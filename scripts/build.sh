#!/usr/bin/env bash
# Configures and builds osclab (Release: -O2, NDEBUG not defined; see CMakeLists.txt) in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.configure.log 2>&1 || { cat build.configure.log >&2; exit 1; }
rm -f build.configure.log
cmake --build build -j "$(nproc)"
