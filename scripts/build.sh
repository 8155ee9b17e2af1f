#!/usr/bin/env bash
# Configures and builds osclab (Release: -O2, NDEBUG not defined; see CMakeLists.txt) in build/.
#
#   bash scripts/build.sh          everything: library, programs, tests, benchmarks
#   bash scripts/build.sh --main   what the main job runs: study_lab4 (and the libraries it needs)
#                                  and the Python module
#                                  (a build folder configured before keeps its options)
set -euo pipefail
cd "$(dirname "$0")/.."
main_only=0
case "${1:-}" in
    --main) main_only=1 ;;
    "") ;;
    *) echo "usage: bash scripts/build.sh [--main]" >&2; exit 2 ;;
esac
if [ "$main_only" -eq 1 ]; then
    bash scripts/setup.sh --main
    options=()
    # A first configure for the main job leaves out what it does not run (and whose packages it
    # did not install); the test command turns them on.
    [ -f build/CMakeCache.txt ] || options=(-DOSCLAB_BUILD_TESTS=OFF -DOSCLAB_BUILD_BENCH=OFF)
    targets=(--target study_lab4)
else
    bash scripts/setup.sh
    options=(-DOSCLAB_BUILD_TESTS=ON -DOSCLAB_BUILD_BENCH=ON)
    targets=()
fi
# A new build folder is made for Ninja, which keeps both cores busy across targets; one
# configured before keeps its generator.
[ -f build/CMakeCache.txt ] || options+=(-G Ninja)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${options[@]}" > build.configure.log 2>&1 ||
    { cat build.configure.log >&2; exit 1; }
rm -f build.configure.log
if [ "$main_only" -eq 1 ] && grep -q '^OSCLAB_BUILD_PYTHON:BOOL=ON' build/CMakeCache.txt; then
    targets+=(osclab_python)
fi
cmake --build build -j "$(nproc)" "${targets[@]}"

# `import osclab` for Debian's /usr/bin/python3 in any new terminal: a .pth file naming
# build/python in its site directory (as root: /usr/local/lib/python3.X/dist-packages; else the
# user's site directory). docs/python.md.
if [ -d build/python/osclab ]; then
    site=$(/usr/bin/python3 - <<'PY'
import os, site
for d in site.getsitepackages() + [site.getusersitepackages()]:
    try:
        os.makedirs(d, exist_ok=True)
        if os.access(d, os.W_OK):
            print(d)
            break
    except OSError:
        pass
PY
)
    if [ -n "$site" ]; then
        echo "$PWD/build/python" > "$site/osclab.pth"
        echo "build: import osclab registered for /usr/bin/python3 ($site/osclab.pth)"
    else
        echo "build: no writable site directory; use PYTHONPATH=$PWD/build/python" >&2
    fi
fi
