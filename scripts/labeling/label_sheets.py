#!/usr/bin/python3
"""Labeling sheets for real Ping360 logs: pick profiles, draw each with its neighbours, merge answers.

  label_sheets.py select --ranges DIR --out DIR LOG...   picks profiles (every log, every setting)
                                                        and draws one PNG sheet per profile
  label_sheets.py merge --sheets DIR --answers CSV --labeler NAME --out labels.csv
                                                        turns a labeller's answers into a labels CSV
A sheet shows the profile's A-scan and the waterfall of the pings around it, as the desktop app's
labeling mode does, without the detector's pick (labels must not lean on it). An answer is the
range of the leading edge of the first return from a solid boundary, `none` or `unsure`; `merge`
snaps a range to the half-height point of the rise it marks (docs/range-extraction.md).
Needs Debian's python3-matplotlib.
"""
import argparse
import collections
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pvlog  # noqa: E402

NEIGHBOURS = 25          # pings either side in the waterfall
WATERFALL_COLUMNS = 1200
ZOOM_M = 4.0             # near-range panel for logs longer than this
TARGET_SHEETS = 340
MIN_PER_SETTING = 4
SHORT_RANGE_M = 2.1      # the settings a pipe is inspected at: sampled more densely
SHORT_RANGE_WEIGHT = 2.5
SNAP_HALF_WIDTH = 0.012  # fraction of the panel's span searched around a mark
SNAP_MIN_M = 0.01


def setting_key(p):
    return (len(p["samples"]), round(p["step_m"] * 1e6), p["gain"], p["transmit_us"], p["frequency_khz"])


def read_ranges(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r["ping_index"] != ""]


def checked_profiles(log, ranges_dir):
    ps = list(pvlog.profiles(log))
    name = os.path.splitext(os.path.basename(log))[0]
    rows = read_ranges(os.path.join(ranges_dir, name + ".csv"))
    if len(rows) != len(ps):
        sys.exit(f"{log}: {len(ps)} profiles here, {len(rows)} in its ranges CSV")
    for i, (p, r) in enumerate(zip(ps, rows)):
        if int(r["ping_index"]) != i or int(r["angle_grad"]) != p["angle_grad"] or \
                abs(float(r["time_s"]) - p["time_s"]) > 0.0015:
            sys.exit(f"{log}: profile {i} differs from its ranges CSV row")
    return ps


def allocate(groups, range_m, total):
    weights = {k: math.sqrt(len(v)) * (SHORT_RANGE_WEIGHT if range_m[k] <= SHORT_RANGE_M else 1.0)
               for k, v in groups.items()}
    s = sum(weights.values())
    return {k: min(len(groups[k]), max(MIN_PER_SETTING, round(total * w / s))) for k, w in weights.items()}


def pick_indices(indices, n):
    if n >= len(indices):
        return list(indices)
    return [indices[int((j + 0.5) * len(indices) / n)] for j in range(n)]


def profile_range_m(p):
    return len(p["samples"]) * p["step_m"]


def waterfall(ax, ps, i, span_m):
    lo, hi = max(0, i - NEIGHBOURS), min(len(ps), i + NEIGHBOURS + 1)
    grid = np.linspace(0, span_m, WATERFALL_COLUMNS, endpoint=False)
    img = np.zeros((hi - lo, WATERFALL_COLUMNS))
    for row, k in enumerate(range(lo, hi)):
        s = np.frombuffer(ps[k]["samples"], dtype=np.uint8)
        idx = np.floor(grid / ps[k]["step_m"]).astype(int)
        ok = idx < len(s)
        img[row, ok] = s[idx[ok]]
    ax.imshow(img, aspect="auto", cmap="viridis", vmin=0, vmax=255, interpolation="nearest",
              extent=(0, span_m, hi - lo - 0.5 + lo - i, lo - i - 0.5))
    ax.set_ylabel("ping - this")
    ax.annotate("", xy=(0, 0), xytext=(-0.03 * span_m, 0), annotation_clip=False,
                arrowprops=dict(arrowstyle="->", color="red", lw=2))
    ax.set_xlim(0, span_m)


def ascan(ax, p, span_m):
    s = np.frombuffer(p["samples"], dtype=np.uint8)
    r = np.arange(len(s)) * p["step_m"]
    ax.plot(r, s, lw=0.8, color="black")
    ax.set_xlim(0, span_m)
    ax.set_ylim(0, 260)
    major = nice_step(span_m / 10)
    ax.set_xticks(np.arange(0, span_m + 1e-9, major))
    ax.set_xticks(np.arange(0, span_m + 1e-9, major / 5), minor=True)
    ax.grid(which="major", color="0.55", lw=0.8)
    ax.grid(which="minor", color="0.85", lw=0.5)
    ax.set_xlabel("range (m)")
    ax.set_ylabel("intensity")


def nice_step(x):
    e = 10 ** math.floor(math.log10(x))
    for m in (1, 2, 5, 10):
        if m * e >= x:
            return m * e
    return 10 * e


def draw_sheet(path, title, ps, i):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    p = ps[i]
    full = profile_range_m(p)
    zoom = full > ZOOM_M + 1e-9
    rows = 4 if zoom else 2
    fig, axes = plt.subplots(rows, 1, figsize=(15, 4.2 * rows if zoom else 10),
                             gridspec_kw={"height_ratios": [1, 1.3] * (rows // 2)})
    waterfall(axes[0], ps, i, full)
    axes[0].set_title(f"waterfall, whole range {full:.2f} m")
    ascan(axes[1], p, full)
    axes[1].set_title(f"A-scan, whole range")
    if zoom:
        waterfall(axes[2], ps, i, ZOOM_M)
        axes[2].set_title(f"waterfall, first {ZOOM_M:g} m")
        ascan(axes[3], p, ZOOM_M)
        axes[3].set_title(f"A-scan, first {ZOOM_M:g} m")
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(path, dpi=100)
    plt.close(fig)


def select(args):
    os.makedirs(args.out, exist_ok=True)
    logs = {log: checked_profiles(log, args.ranges) for log in args.logs}
    groups = collections.OrderedDict()
    range_m = {}
    for log, ps in logs.items():
        for i, p in enumerate(ps):
            key = (os.path.basename(log),) + setting_key(p)
            groups.setdefault(key, []).append(i)
            range_m[key] = profile_range_m(p)
    quota = allocate(groups, range_m, args.count)
    manifest = []
    by_name = {os.path.basename(log): log for log in logs}
    for key, indices in groups.items():
        log = by_name[key[0]]
        for i in pick_indices(indices, quota[key]):
            manifest.append((log, i))
    with open(os.path.join(args.out, "manifest.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["sheet", "log_path", "log", "ping_index", "time_s", "angle_grad", "gain", "range_setting_m"])
        for n, (log, i) in enumerate(manifest):
            p = logs[log][i]
            sheet = f"s{n:04d}"
            w.writerow([sheet, log, os.path.basename(log), i, f"{p['time_s']:.3f}", p["angle_grad"], p["gain"],
                        f"{profile_range_m(p):.2f}"])
            title = (f"{sheet}: profile {i}, head {p['angle_grad']} grad, gain {p['gain']}, "
                     f"{p['transmit_us']} us, {p['frequency_khz']} kHz, range {profile_range_m(p):.2f} m")
            draw_sheet(os.path.join(args.out, sheet + ".png"), title, logs[log], i)
    print(f"{len(manifest)} sheets over {len(groups)} log settings in {args.out}")


def snap(p, mark_m, span_m):
    """The half-height point of the rise nearest the mark, interpolated; the mark when none is there."""
    s = np.convolve(np.frombuffer(p["samples"], dtype=np.uint8).astype(float), np.ones(3) / 3, "same")
    step = p["step_m"]
    half = max(SNAP_MIN_M, SNAP_HALF_WIDTH * span_m)
    lo = max(1, int((mark_m - half) / step))
    hi = min(len(s) - 1, int(math.ceil((mark_m + half) / step)))
    if hi <= lo:
        return mark_m
    peak = lo + int(np.argmax(s[lo:hi + 1]))
    start = max(0, peak - int(math.ceil(2 * half / step)))
    base = start + int(np.argmin(s[start:peak + 1]))
    level = 0.5 * (s[base] + s[peak])
    k = peak
    while k > base and s[k - 1] >= level:
        k -= 1
    if k == base or s[k] == s[k - 1]:
        return k * step
    return (k - 1 + (level - s[k - 1]) / (s[k] - s[k - 1])) * step


def merge(args):
    with open(os.path.join(args.sheets, "manifest.csv"), newline="") as f:
        manifest = {r["sheet"]: r for r in csv.DictReader(f)}
    cache = {}
    rows, unsure = [], []
    with open(args.answers, newline="") as f:
        for a in csv.DictReader(f):
            m = manifest[a["sheet"]]
            answer = a["answer"].strip().lower()
            row = [m["log"], m["ping_index"], m["time_s"], m["angle_grad"], "", args.labeler,
                   m["range_setting_m"], answer, a.get("note", "")]
            if answer == "unsure":
                unsure.append(row)
                continue
            if answer != "none":
                log = m["log_path"]
                if log not in cache:
                    cache[log] = list(pvlog.profiles(log))
                p = cache[log][int(m["ping_index"])]
                full = profile_range_m(p)
                span = ZOOM_M if float(answer) <= ZOOM_M and full > ZOOM_M else full
                row[4] = f"{snap(p, float(answer), span):.4f}"
            rows.append(row)
    for path, data in ((args.out, rows), (args.out + ".unsure.csv", unsure)):
        data.sort(key=lambda r: (r[0], int(r[1])))
        tmp = path + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["log", "ping_index", "time_s", "angle_grad", "range_m", "labeler", "range_setting_m", "mark",
                        "note"])
            w.writerows(data)
        os.replace(tmp, path)
    print(f"{len(rows)} labels ({sum(1 for r in rows if r[4])} walls), {len(unsure)} unsure -> {args.out}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("select")
    s.add_argument("--ranges", required=True, help="folder of `pipescan ranges` CSVs, one per log (LOG stem.csv)")
    s.add_argument("--out", required=True)
    s.add_argument("--count", type=int, default=TARGET_SHEETS)
    s.add_argument("logs", nargs="+")
    m = sub.add_parser("merge")
    m.add_argument("--sheets", required=True)
    m.add_argument("--answers", required=True)
    m.add_argument("--labeler", required=True)
    m.add_argument("--out", required=True)
    args = ap.parse_args()
    select(args) if args.cmd == "select" else merge(args)


if __name__ == "__main__":
    main()
