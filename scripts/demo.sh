#!/usr/bin/env bash
# The main job on the bundled sample data: install what is missing, build, run.
# Usage: bash scripts/demo.sh        (from the repository root, as root on Debian 12)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPIPESCAN_TESTS=OFF -DPIPESCAN_BENCH=OFF
cmake --build build/release --target pipescan
./build/release/app/pipescan/pipescan info datasets/sim/straight_clean/ping360.bin datasets/sim/straight_clean/ping1d.bin
