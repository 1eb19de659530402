#!/usr/bin/env bash
# Accuracy of every range detector on every simulated case (issue 3): runs
# `pipescan evaluate CASE/ping360.bin --labels CASE/truth_pings.csv --json` per case and prints the
# markdown table of docs/range-extraction.md (errors on each ping's raw range; mm).
# Usage: scripts/evaluate_sim_cases.sh [path/to/pipescan] [extra evaluate options, e.g. --config F]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exe="${1:-$root/build/app/pipescan/pipescan}"
shift || true
cases=(straight_clean dent_and_constriction oval_and_bend low_snr_interference specular_close)
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for c in "${cases[@]}"; do
  "$exe" evaluate "$root/datasets/sim/$c/ping360.bin" --labels "$root/datasets/sim/$c/truth_pings.csv" --json "$@" \
    >"$tmp/$c.json"
done
python3 - "$tmp" "${cases[@]}" <<'PY'
import json, sys
tmp, cases = sys.argv[1], sys.argv[2:]
mm = lambda v: "-" if v is None else "%.1f" % (v * 1000)
print("| detector | case | pings | detection | false | RMSE mm | MAE mm | p95 mm | bias mm | filtered RMSE mm |")
print("|---|---|---|---|---|---|---|---|---|---|")
results = {c: json.load(open(f"{tmp}/{c}.json")) for c in cases}
names = [d["name"] for d in results[cases[0]]["detectors"]]
for name in names:
    for c in cases:
        d = next(x for x in results[c]["detectors"] if x["name"] == name)
        r, f = d["raw"], d["filtered"]
        goal = r["rmse_m"] is not None and r["rmse_m"] <= 0.010 and r["detection_rate"] >= 0.98
        print(f"| {name} | {c} | {r['with_wall']} | {100 * r['detection_rate']:.1f} % | {r['false_detections']} | "
              f"{mm(r['rmse_m'])} | {mm(r['mae_m'])} | {mm(r['p95_abs_error_m'])} | {mm(r['mean_error_m'])} | "
              f"{mm(f['rmse_m'])} |" + (" **goal**" if goal else ""))
PY
