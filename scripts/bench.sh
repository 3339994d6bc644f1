#!/usr/bin/env bash
# Sets up what is missing, builds the Google Benchmark binaries in Release and runs them all,
# writing one JSON file per binary into build/bench/.
#   scripts/bench.sh [--benchmark_filter=REGEX] [other Google Benchmark flags]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build/release-bench -DCMAKE_BUILD_TYPE=Release -DRTEB_BUILD_TESTS=OFF -DRTEB_BUILD_BENCHMARKS=ON \
      -DRTEB_BUILD_EXAMPLES=OFF -DRTEB_BUILD_TOOLS=OFF
cmake --build build/release-bench --parallel "${RTEB_JOBS:-2}"
mkdir -p build/bench
for bin in build/release-bench/benchmarks/*; do
  [ -x "$bin" ] && [ -f "$bin" ] || continue
  name=$(basename "$bin")
  echo "== $name"
  "$bin" --benchmark_out="build/bench/$name.json" --benchmark_out_format=json "$@"
done
echo "JSON results in build/bench/"
