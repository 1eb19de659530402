#!/usr/bin/env bash
# The main job on the bundled data: install what is missing, build, then a report of the bundled
# simulated inspections into out/demo-report/ (report.pdf, figures, CSV, JSON, PLY per inspection,
# index.html over them).
# Usage: bash scripts/demo.sh        (from the repository root, as root on Debian 12)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPIPESCAN_TESTS=OFF -DPIPESCAN_BENCH=OFF
cmake --build build/release --target pipescan
./build/release/app/pipescan/pipescan info datasets/sim/dent_and_constriction
./build/release/app/pipescan/pipescan report datasets/sim --out out/demo-report -j "$(nproc)"
echo "demo: the reports are in out/demo-report/ (open out/demo-report/index.html)"
