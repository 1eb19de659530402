#!/usr/bin/env bash
# Centre-tracking accuracy of `pipescan track` on simulated logs (docs/centre-estimation.md, "Tracking
# on logs"): every bundled case in datasets/sim/ plus re-seeded copies of some, each run with and without
# the Ping1D and the telemetry, for ours and the paper's estimator. Error = estimated minus true pipe
# centre (truth_pings.csv e_x_m, e_z_m) per Ping360 ping, after the first warm_up_s (one sweep and a bit).
# Prints one markdown table (per run and summed over cases). Deterministic: the simulator is seeded.
# Usage: scripts/evaluate_tracking.sh [path/to/pipescan] [extra track options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
pipescan=${1:-${PIPESCAN:-$root/build-track/app/pipescan/pipescan}}
shift || true
extra=("$@")
if [[ ! -x "$pipescan" ]]; then
  echo "evaluate_tracking.sh: no pipescan executable at $pipescan" >&2
  exit 2
fi
work=${TRACK_EVAL_DIR:-$(mktemp -d)}
warm_up_s=${TRACK_WARM_UP_S:-3.0}
seeds=${TRACK_SEEDS:-"11 12"}
reseeded=${TRACK_RESEEDED:-"straight_clean oval_and_bend dent_and_constriction"}

cases=()
for config in "$root"/datasets/sim/*.toml; do
  name=$(basename "$config" .toml)
  cases+=("$root/datasets/sim/$name")
done
for name in $reseeded; do
  for seed in $seeds; do
    out="$work/${name}_seed$seed"
    [[ -f "$out/telemetry.tlog" ]] || "$pipescan" simulate "$root/datasets/sim/$name.toml" --out "$out" --seed "$seed" >/dev/null
    cases+=("$out")
  done
done

results="$work/results.csv"
echo "case,estimator,ping1d,telemetry,csv" >"$results"
for dir in "${cases[@]}"; do
  name=$(basename "$dir")
  r=$(python3 -c "import json;print(json.load(open('$dir/scenario.json'))['sim']['pipe']['radius_m'])")
  for est in ours paper; do
    for p1d in yes no; do
      for tel in yes no; do
        [[ $est == paper && $p1d == no ]] && continue
        args=("$dir/ping360.bin" --radius "$r" --estimator "$est")
        [[ $p1d == yes ]] && args+=(--ping1d "$dir/ping1d.bin")
        [[ $tel == yes ]] && args+=(--telemetry "$dir/telemetry.tlog")
        csv="$work/${name}_${est}_p1d-${p1d}_tel-${tel}.csv"
        "$pipescan" track "${args[@]}" "${extra[@]}" --csv "$csv" 2>"$csv.log"
        echo "$dir,$est,$p1d,$tel,$csv" >>"$results"
      done
    done
  done
done

python3 - "$results" "$warm_up_s" <<'PY'
import csv, math, sys, collections
results, warm = sys.argv[1], float(sys.argv[2])
def load(path):
    with open(path) as f:
        return list(csv.DictReader(f))
rows = load(results)
agg = collections.defaultdict(lambda: [0.0, 0.0, 0.0, 0, 0])
print("| case | estimator | Ping1D | telemetry | RMSE (m) | RMSE x / z (m) | max (m) | rows with a centre |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    truth = load(r["case"] + "/truth_pings.csv")
    track = load(r["csv"])
    se = sx = sz = 0.0; n = 0; worst = 0.0; eligible = 0
    for t, k in zip(truth, track):
        if float(t["time_s"]) < warm:
            continue
        eligible += 1
        if k["e_x_m"] == "":
            continue
        dx = float(k["e_x_m"]) - float(t["e_x_m"]); dz = float(k["e_z_m"]) - float(t["e_z_m"])
        sx += dx * dx; sz += dz * dz; se += dx * dx + dz * dz; n += 1; worst = max(worst, math.hypot(dx, dz))
    name = r["case"].rstrip("/").split("/")[-1]
    if n:
        print(f"| {name} | {r['estimator']} | {r['ping1d']} | {r['telemetry']} | {math.sqrt(se/n):.4f} | "
              f"{math.sqrt(sx/n):.4f} / {math.sqrt(sz/n):.4f} | {worst:.3f} | {n}/{eligible} |")
    else:
        print(f"| {name} | {r['estimator']} | {r['ping1d']} | {r['telemetry']} | - | - | - | 0/{eligible} |")
    a = agg[(r["estimator"], r["ping1d"], r["telemetry"])]
    a[0] += se; a[1] += sx; a[2] += sz; a[3] += n; a[4] += eligible
print()
print("| estimator | Ping1D | telemetry | RMSE over all cases (m) | x / z (m) | rows with a centre |")
print("|---|---|---|---|---|---|")
for (est, p1d, tel), a in sorted(agg.items()):
    if a[3]:
        print(f"| {est} | {p1d} | {tel} | {math.sqrt(a[0]/a[3]):.4f} | {math.sqrt(a[1]/a[3]):.4f} / "
              f"{math.sqrt(a[2]/a[3]):.4f} | {a[3]}/{a[4]} |")
PY
