#!/usr/bin/env bash
# Sets up what is missing, builds rteb in Release and runs the main program.
# Until the closed-loop simulator lands, the main program reads every MRPB map shipped in
# data/maps/mrpb and reports what each holds and whether the benchmark's start and goal poses
# are free for the Hunter 2.0 footprint.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DRTEB_BUILD_TESTS=OFF -DRTEB_BUILD_BENCHMARKS=OFF
cmake --build build/release --parallel "${RTEB_JOBS:-2}" --target rteb_map_info
build/release/tools/rteb_map_info data/maps/mrpb/*/map.yaml
