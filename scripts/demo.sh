#!/usr/bin/env bash
# Sets up what is missing, builds rteb in Release and runs the main program: the paper's
# obstacle-density experiment at 30 % density, RTEB against plain TEB (the same planner with
# recovery off), 3 worlds (seeds) each, 2 runs in parallel. Prints the results table and the
# paths of the pictures. Under 2 minutes on 2 cores once built. The other experiments and every
# flag: docs/evaluation.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DRTEB_BUILD_TESTS=OFF -DRTEB_BUILD_BENCHMARKS=OFF
cmake --build build/release --parallel "${RTEB_JOBS:-2}" --target rteb_sim rteb_eval
start=$(date +%s)
build/release/tools/rteb_eval --experiment density --scenarios 30 --planner rteb,teb --runs 3 --seed 1 \
  --jobs 2 --svg first --out build/eval/demo
echo "demo: $(( $(date +%s) - start )) s; one run on its own: build/release/tools/rteb_sim --world density:0.3 --svg run.svg"
