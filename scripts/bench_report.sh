#!/usr/bin/env bash
# Report benchmark (issue 6): simulates a traversal of SECONDS (default 3600: an hour, ~54 000 pings)
# and of a tenth of it, then times with /usr/bin/time -v, for each length:
#   - the analysis alone: `pipescan inspect` (parse, ranges, centre, sections, metrics; no figures);
#   - the full report with figures and PDF: `pipescan report`.
# Prints wall seconds and peak resident memory (max RSS): flat memory = about the same at both lengths.
# Usage: scripts/bench_report.sh [SECONDS] [path/to/pipescan]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-3600}
pipescan=${2:-$root/build/release/app/pipescan/pipescan}
work=$(mktemp -d "${TMPDIR:-/tmp}/pipescan-bench.XXXXXX")
measure() {  # label, command...
  local label=$1; shift
  /usr/bin/time -v "$@" >/dev/null 2>"$work/time.txt" || { cat "$work/time.txt" >&2; exit 1; }
  local wall rss
  wall=$(grep "Elapsed (wall clock)" "$work/time.txt" | awk '{print $NF}')
  rss=$(grep "Maximum resident set size" "$work/time.txt" | awk '{print $NF}')
  printf '%-34s wall %-9s max RSS %6d MiB\n' "$label" "$wall" $((rss / 1024))
}
for duration in $((seconds / 10)) "$seconds"; do
  length=$(( duration / 4 + 20 ))
  sed -e "s/@DURATION@/$duration.0/" -e "s/@LENGTH@/$length.0/" "$root/bench/scenarios/traversal.toml.in" \
    >"$work/traversal_$duration.toml"
  "$pipescan" simulate "$work/traversal_$duration.toml" --out "$work/sim_$duration" >/dev/null
  pings=$("$pipescan" info --json "$work/sim_$duration/ping360.bin" | grep -o '"2300": [0-9]*' | awk '{print $2}')
  echo "== ${duration} s traversal: $pings Ping360 pings"
  measure "analysis (inspect, no figures)" "$pipescan" inspect "$work/sim_$duration" --out "$work/inspect_$duration"
  measure "full report (figures + PDF)" "$pipescan" report "$work/sim_$duration" --out "$work/report_$duration" --force
done
rm -rf "$work"
