#!/usr/bin/python3
"""Scores `pipescan ranges` CSVs against a labels CSV (the real-label table of docs/range-extraction.md).

  score_labels.py --labels labels.csv NAME=DIR [NAME=DIR ...]
DIR holds one ranges CSV per log, named after the log's stem. Prints one markdown row per NAME:
walls found, within 3 cm, RMSE of the found, ranges on no-wall profiles; and the same for the
profiles at range settings of at most 2 m.
"""
import argparse
import csv
import math
import os

TOLERANCE_M = 0.03
SHORT_RANGE_M = 2.1


def load_ranges(folder, log):
    path = os.path.join(folder, os.path.splitext(log)[0] + ".csv")
    with open(path, newline="") as f:
        return {int(r["ping_index"]): r for r in csv.DictReader(f) if r["ping_index"] != ""}


def score(labels, folder, keep):
    cache = {}
    walls = found = within = nowall = false = 0
    sq = 0.0
    for lab in labels:
        if not keep(lab):
            continue
        if lab["log"] not in cache:
            cache[lab["log"]] = load_ranges(folder, lab["log"])
        row = cache[lab["log"]][int(lab["ping_index"])]
        got = row["range_raw_m"]
        if lab["range_m"] == "":
            nowall += 1
            false += got != ""
            continue
        walls += 1
        if got != "":
            found += 1
            e = float(got) - float(lab["range_m"])
            sq += e * e
            within += abs(e) <= TOLERANCE_M
    rmse = math.sqrt(sq / found) if found else float("nan")
    return walls, found, within, rmse, nowall, false


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--labels", required=True, action="append")
    ap.add_argument("runs", nargs="+", help="NAME=DIR")
    args = ap.parse_args()
    labels = []
    for path in args.labels:
        with open(path, newline="") as f:
            labels += [r for r in csv.DictReader(f) if not r["log"].startswith("#")]
    ranges_m = {}
    print("| detector | profiles | walls found | within 3 cm | RMSE of found (m) | a range on a no-wall profile |")
    print("|---|---|---|---|---|---|")
    for run in args.runs:
        name, folder = run.split("=", 1)
        for title, keep in (("all", lambda l: True),
                            ("range <= 2 m", lambda l: setting_m(l) <= SHORT_RANGE_M)):
            w, fd, wi, rm, nw, fa = score(labels, folder, keep)
            print(f"| {name} ({title}) | {w + nw} | {fd} / {w} | {wi} | {rm:.3f} | {fa} / {nw} |")


def setting_m(label):
    return float(label.get("range_setting_m") or 0.0)


if __name__ == "__main__":
    main()
