#!/usr/bin/env bash
# The whole test suite: install what is missing, then
#   1. a Release build with GCC, warnings as errors, and every test (ctest);
#   2. a Clang build with AddressSanitizer + UndefinedBehaviorSanitizer, and every test again;
#   3. the libFuzzer targets, each for PIPESCAN_FUZZ_SECONDS (default 60) seconds.
# Usage: bash scripts/test.sh        (from the repository root, as root on Debian 12)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
[ -d ../shared/datasets/public ] || { echo "test: ../shared/datasets/public is missing; the real-data tests need it" >&2; }

echo "== Release build (GCC, -Werror) and tests"
cmake -S . -B build/ci-release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPIPESCAN_WERROR=ON
cmake --build build/ci-release -j "$jobs"
(cd build/ci-release && ctest --no-tests=error --output-on-failure -j "$jobs")

echo "== Sanitizer build (Clang, ASan + UBSan) and tests"
CC=clang CXX=clang++ cmake -S . -B build/ci-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPIPESCAN_WERROR=ON -DPIPESCAN_SANITIZE=ON -DPIPESCAN_BENCH=OFF
cmake --build build/ci-asan -j "$jobs"
(cd build/ci-asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$PWD/../../scripts/lsan.supp" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --no-tests=error --output-on-failure -j "$jobs")

echo "== Fuzzers"
BUILD_DIR=build/ci-fuzz JOBS="$jobs" bash scripts/run_fuzzers.sh "${PIPESCAN_FUZZ_SECONDS:-60}"
