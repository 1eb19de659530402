#!/usr/bin/env python3
"""Every range detector against the hand labels of the public Ping360 recordings.

  evaluate_real_labels.py PIPESCAN [--labels datasets/labels/public_ping360.csv] [--config F] [--check]
Runs `pipescan evaluate LOG --labels FILE --json` for each log the labels name (the logs are read from
../shared/datasets/public, relative to the repository) and prints the table of
docs/range-extraction.md: walls found, within 3 cm, RMSE of the found, ranges on no-wall profiles,
over all labels and over those at range settings of at most 2 m. --check exits 1 when the default
detector falls below BOUNDS (each goal where it is met, else its measured level).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PUBLIC = os.path.join(ROOT, "..", "shared", "datasets", "public")
SHORT_RANGE_M = 2.1
# The default detector on every label / on the short-range settings: the goals are >= 90 % within 3 cm,
# <= 5 % of no-wall profiles ranged, RMSE of the found <= 3 cm; none is met yet, so these hold the
# measured levels (docs/range-extraction.md).
BOUNDS = {
    "all": {"min_within": 8, "max_false_share": 0.07},
    "short": {"min_within": 1, "max_false_share": 0.09},
}


def find_log(name):
    for folder, _, files in os.walk(PUBLIC):
        if name in files:
            return os.path.join(folder, name)
    sys.exit(f"{name}: not under {PUBLIC} (the public recordings are needed)")


def evaluate(pipescan, log, labels, config):
    extra = ["--config", config] if config else []
    out = subprocess.run([pipescan, "evaluate", log, "--labels", labels, "--json"] + extra, capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out)


def totals(pipescan, rows, header, work, config):
    path = os.path.join(work, "labels.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, header)
        w.writeheader()
        w.writerows(rows)
    sums = {}
    for log in sorted({r["log"] for r in rows}):
        result = evaluate(pipescan, find_log(log), path, config)
        for d in result["detectors"]:
            s = sums.setdefault(d["name"], {"with_wall": 0, "detected": 0, "within": 0, "sq": 0.0,
                                            "no_wall": 0, "false": 0})
            r = d["raw"]
            s["with_wall"] += r["with_wall"]
            s["detected"] += r["detected"]
            s["within"] += r["within_tolerance"]
            s["sq"] += (r["rmse_m"] or 0.0) ** 2 * r["detected"]
            s["no_wall"] += r["pings"] - r["with_wall"]
            s["false"] += r["false_detections"]
    return sums


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("pipescan")
    ap.add_argument("--labels", default=os.path.join(ROOT, "datasets", "labels", "public_ping360.csv"))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--config", help="a TOML config for every run (e.g. to score a detector's options)")
    args = ap.parse_args()
    with open(args.labels, newline="") as f:
        reader = csv.DictReader(f)
        header, rows = reader.fieldnames, list(reader)
    failed = []
    print("| detector | labels | walls found | within 3 cm | RMSE of found (m) | ranged no-wall profiles |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for part, keep in (("all", lambda r: True), ("short", lambda r: float(r["range_setting_m"]) <= SHORT_RANGE_M)):
            sums = totals(args.pipescan, [r for r in rows if keep(r)], header, work, args.config)
            for name, s in sums.items():
                rmse = math.sqrt(s["sq"] / s["detected"]) if s["detected"] else float("nan")
                title = "every setting" if part == "all" else "settings <= 2 m"
                print(f"| {name} | {title} | {s['detected']} / {s['with_wall']} | {s['within']} | {rmse:.3f} | "
                      f"{s['false']} / {s['no_wall']} |")
            d = next(v for k, v in sums.items() if k.startswith("default"))
            b = BOUNDS[part]
            if d["within"] < b["min_within"] or d["false"] > b["max_false_share"] * d["no_wall"]:
                failed.append(f"{part}: {d['within']} within 3 cm (>= {b['min_within']}), {d['false']} of "
                              f"{d['no_wall']} no-wall profiles ranged (<= {b['max_false_share']:.0%})")
    if args.check and failed:
        print("\n".join(["FAILED:"] + failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
