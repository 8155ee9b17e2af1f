#!/usr/bin/env bash
# The test suite and a fuzz campaign under AddressSanitizer and UBSan, in build-sanitize/:
#   bash scripts/sanitize.sh [FUZZ_CASES]   (default 2000 cases per front door)
# Any sanitizer report fails its test. The study tests run too (slower: about 3x).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cases="${1:-2000}"
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOSCLAB_SANITIZE=ON \
    -DOSCLAB_BUILD_BENCH=OFF > build-sanitize.configure.log 2>&1 ||
    { cat build-sanitize.configure.log >&2; exit 1; }
rm -f build-sanitize.configure.log
cmake --build build-sanitize -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The fuzzer runs below with its own budget (the allocation test is not built: ASan owns new).
ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)" -E "Fuzz"
build-sanitize/tests/osclab_fuzz shell --cases "$cases" --seed 21 | tr '\r' '\n' | grep -v '^case '
build-sanitize/tests/osclab_fuzz model --cases "$cases" --seed 21 | tr '\r' '\n' | grep -v '^case '
