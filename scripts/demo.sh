#!/usr/bin/env bash
# The main job on the bundled data: install what is missing, build every executable (pipescan,
# pipescan-view, pipescan-live, pipescan-emulator), then a report of the bundled simulated inspections
# into out/demo-report/ (report.pdf, figures, CSV, JSON, PLY per inspection, index.html over them) and
# the desktop app's picture of one of them (out/demo-report/pipescan-view.png, rendered headless).
# Usage: bash scripts/demo.sh        (from the repository root, as root on Debian 12)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPIPESCAN_TESTS=OFF -DPIPESCAN_BENCH=OFF
cmake --build build/release
./build/release/app/pipescan/pipescan info datasets/sim/dent_and_constriction
./build/release/app/pipescan/pipescan report datasets/sim --out out/demo-report -j "$(nproc)"
QT_QPA_PLATFORM=offscreen ./build/release/app/pipescan-view/pipescan-view datasets/sim/dent_and_constriction \
  --screenshot out/demo-report/pipescan-view.png --at 47 --size 1400x900 2>/dev/null
echo "demo: the reports are in out/demo-report/ (open out/demo-report/index.html)"
echo "demo: the desktop app: build/release/app/pipescan-view/pipescan-view datasets/sim/dent_and_constriction"
