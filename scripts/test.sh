#!/usr/bin/env bash
# Sets up what is missing, then builds and runs every test twice:
#   1. Debug, -Wall -Wextra -Wpedantic -Werror, every test including the consumer projects;
#   2. AddressSanitizer + UndefinedBehaviorSanitizer, every test but the consumer projects.
# Exits non-zero on any failure. Build folders: build/test-debug, build/test-sanitize.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh

jobs="${RTEB_JOBS:-2}"

echo "== rteb: Debug build with warnings as errors"
cmake -S . -B build/test-debug -DCMAKE_BUILD_TYPE=Debug -DRTEB_WARNINGS_AS_ERRORS=ON \
      -DRTEB_BUILD_BENCHMARKS=ON -DRTEB_BUILD_EXAMPLES=ON -DRTEB_BUILD_TOOLS=ON
cmake --build build/test-debug --parallel "$jobs"
ctest --test-dir build/test-debug --output-on-failure --parallel "$jobs"

echo "== rteb: AddressSanitizer + UndefinedBehaviorSanitizer build"
cmake -S . -B build/test-sanitize -DCMAKE_BUILD_TYPE=Debug -DRTEB_SANITIZE=ON -DRTEB_WARNINGS_AS_ERRORS=ON \
      -DRTEB_BUILD_BENCHMARKS=OFF -DRTEB_BUILD_EXAMPLES=OFF -DRTEB_BUILD_TOOLS=ON
cmake --build build/test-sanitize --parallel "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/test-sanitize --output-on-failure --parallel "$jobs" --label-exclude consumer

echo "== rteb: all tests passed (Debug and sanitizers)"
