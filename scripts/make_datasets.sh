#!/usr/bin/env bash
# Rebuilds the bundled simulated datasets: datasets/sim/<name>.toml -> datasets/sim/<name>/
# (ping360.bin, ping1d.bin, truth_*.csv, defects.{csv,json}, scenario.json; docs/simulator.md).
# The simulator is deterministic, so a rebuild reproduces the committed files byte for byte
# unless the simulator or a config changed.
# Usage: scripts/make_datasets.sh [path/to/pipescan]   (default: build/app/pipescan/pipescan,
#        or $PIPESCAN). Builds nothing itself.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
pipescan=${1:-${PIPESCAN:-$root/build/app/pipescan/pipescan}}
if [[ ! -x "$pipescan" ]]; then
  echo "make_datasets.sh: no pipescan executable at $pipescan (build it, or pass its path)" >&2
  exit 2
fi
shopt -s nullglob
configs=("$root"/datasets/sim/*.toml)
if (( ${#configs[@]} == 0 )); then
  echo "make_datasets.sh: no configs in $root/datasets/sim" >&2
  exit 1
fi
for config in "${configs[@]}"; do
  name=$(basename "$config" .toml)
  out="$root/datasets/sim/$name"
  echo "simulate $name -> ${out#"$root"/}"
  "$pipescan" simulate "$config" --out "$out"
done
du -sh "$root"/datasets/sim/*/ | sed "s|$root/||"
