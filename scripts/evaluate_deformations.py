#!/usr/bin/env python3
"""End-to-end deformation evaluation: seeded simulated traversals through deformed pipes, each run
through every stage as `pipescan inspect` runs it (rendered profiles -> ranges -> centre -> sections
-> metrics -> defects, stations from the simulator's truth table), scored against the simulator's
geometry at each section's station.

Usage: scripts/evaluate_deformations.py PIPESCAN [--cases N] [--work DIR] [--json OUT] [--config TOML]
Prints one row per seeded defect and a summary against the goals of docs/inspection.md.
"""
import argparse
import csv
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

GRAD_PER_TURN = 400.0
MAX_PITCH_M = 1.2  # the longest helix pitch (pipe per head turn) a traversal is planned with


PACE = "quick"  # "quick" or "real" (main sets it from --pace)
# The emulator's calibrated Ping360 timing (sim/devices/ping360_device.h): the head's motion per
# grad, the listening time there and back, and the device's overhead per ping.
MOTOR_S_PER_GRAD, OVERHEAD_S, SOUND_M_S = 0.0059, 0.034, 1500.0


def ping_rate_hz(range_m, step_grad):
    if PACE == "real":
        return 1.0 / (MOTOR_S_PER_GRAD * step_grad + 2.0 * range_m / SOUND_M_S + OVERHEAD_S)
    # Quick turns: about 15 Hz at 1 m whatever the step (slower at longer ranges).
    return {1.0: 15.0, 2.0: 10.0, 3.0: 7.0}[range_m]


def scenario(case, rng):
    """One traversal: pipe, deformations, vehicle and sonar settings drawn from the goal's ranges."""
    radius = rng.choice([0.15, 0.23, 0.30, 0.40, 0.50])
    range_m = 1.0 if radius <= 0.3 else rng.choice([2.0, 3.0])
    if radius <= 0.3 and rng.random() < 0.3:
        range_m = 2.0
    samples = rng.choice([666, 1200]) if range_m == 1.0 else 1200
    step = rng.choice([2, 4, 5, 8, 10, 20])
    # An inspection sweeps at least a turn per MAX_PITCH_M of pipe: the speed is capped by the turn time.
    turn_s = (GRAD_PER_TURN / step) / ping_rate_hz(range_m, step)
    speed = min(rng.choice([0.1, 0.2, 0.3, 0.4, 0.5]), round(MAX_PITCH_M / turn_s, 3))
    kind = ["oval", "dent", "constriction"][case % 3]
    length = 16.0
    defects = []
    if kind == "oval":
        ovality = rng.choice([0.05, 0.08, 0.12, 0.20])
        # ASTM ovality of an equal-area ellipse with a / b = k is close to (sqrt(k) - 1): k = (1 + q)^2.
        k = (1.0 + ovality) ** 2
        defects.append({"table": "ellipse", "start_m": 4.0, "end_m": 12.0, "ramp_m": 1.0,
                        "aspect_ratio": round(k, 4), "major_axis_clock_h": rng.choice([12.0, 1.0, 2.0, 3.0, 4.0, 5.0])})
    elif kind == "dent":
        depth_frac = rng.choice([0.10, 0.20, 0.30, 0.40])
        width_deg = rng.choice([30, 45, 60, 90])
        defects.append({"table": "dent", "station_m": 8.0, "depth_m": round(depth_frac * radius, 4),
                        "axial_width_m": rng.choice([1.0, 1.5, 2.0]), "angular_width_rad": round(math.radians(width_deg), 4),
                        "clock_h": float(rng.choice(range(1, 13)))})
    else:
        defects.append({"table": "constriction", "start_m": 6.0, "end_m": 6.0 + rng.choice([1.5, 2.0, 3.0]),
                        "ramp_m": 0.3, "radius_loss_fraction": rng.choice([0.05, 0.10, 0.15, 0.25, 0.40])})
    bend = rng.random() < 0.4
    wander = rng.choice([0.02, 0.04, 0.06, 0.08]) * min(1.0, radius / 0.23)
    start = 1.0
    duration = (length - 2.5 - start) / speed
    lines = ["[sim]", f"seed = {1000 + case}", f"duration_s = {duration:.1f}", "",
             "[sim.pipe]", f"radius_m = {radius}", f"length_m = {length}", ""]
    for d in defects:
        lines.append(f"[[sim.pipe.{d['table']}]]")
        lines += [f"{k} = {v}" for k, v in d.items() if k != "table"]
        lines.append("")
    if bend:
        lines += ["[[sim.pipe.bend]]", "start_m = 2.0", "end_m = 14.0", f"lateral_offset_m = {0.5 * radius:.3f}",
                  "vertical_offset_m = 0.0", ""]
    lines += ["[sim.trajectory]", f"start_station_m = {start}", f"forward_speed_m_s = {speed}",
              f"speed_wander_m_s = {0.1 * speed:.3f}", f"lateral_wander_m = {wander:.3f}",
              f"vertical_wander_m = {0.75 * wander:.3f}", f"max_offset_m = {min(0.08, 2 * wander):.3f}",
              "roll_wander_rad = 0.03", "pitch_wander_rad = 0.02", "yaw_wander_rad = 0.02", "",
              "[sim.ping360]", f"range_m = {range_m}", f"number_of_samples = {samples}", f"step_grad = {step}",
              f"ping_rate_hz = {ping_rate_hz(range_m, step):.3f}", f"gain_setting = {rng.choice([0, 1])}", ""]
    meta = {"case": case, "kind": kind, "radius_m": radius, "range_m": range_m, "samples": samples,
            "step_grad": step, "speed_m_s": speed, "pitch_m": speed * turn_s, "bend": bend, "wander_m": wander, "defect": defects[0],
            "travel_m": speed * duration}
    return "\n".join(lines), meta


# The named traversals at the real pace (--suite named): the paper's pool set-up, a slow fine scan and a
# wobbly vehicle, each run with the tlog and the Ping1D, without the tlog, and without the Ping1D.
NAMED = {
    # 46 cm pipe, 10-gradian steps at 8.89 Hz (a 4.5 s turn), 0.1 m/s, 4 cm sway of 2-4 s periods; a
    # 90-degree-wide inward bend at 9 o'clock, 25 % of r (58 mm) deep, 2 m long.
    "paper_dent": {"radius": 0.23, "step": 10, "rate": 8.89, "speed": 0.1, "wander": 0.04, "periods": (2.0, 4.0),
                   "attitude": (0.03, 0.02, 0.02),
                   "defect": {"table": "dent", "station_m": 8.0, "depth_m": 0.058, "axial_width_m": 2.0,
                              "angular_width_rad": 1.5708, "clock_h": 9.0}},
    # r 0.30 m, 4-gradian steps, 8.3 s a turn, 0.08 m/s; a 10 % oval at 2 o'clock over 7 m.
    "fine_oval": {"radius": 0.30, "step": 4, "rate": 12.05, "speed": 0.08, "wander": 0.04, "periods": (2.0, 8.0),
                  "attitude": (0.03, 0.02, 0.02),
                  "defect": {"table": "ellipse", "start_m": 4.0, "end_m": 11.0, "ramp_m": 1.0,
                             "aspect_ratio": round(1.10 ** 2, 4), "major_axis_clock_h": 5.0}},
    # The same scan through a 15 % ring (27.75 % area) over 2 m.
    "fine_ring": {"radius": 0.30, "step": 4, "rate": 12.05, "speed": 0.08, "wander": 0.04, "periods": (2.0, 8.0),
                  "attitude": (0.03, 0.02, 0.02),
                  "defect": {"table": "constriction", "start_m": 6.0, "end_m": 8.0, "ramp_m": 0.3,
                             "radius_loss_fraction": 0.15}},
    # A wobbly vehicle: 6 cm wander, 4-5 degrees of roll and pitch, at the Ping360's real pace (10 grad,
    # 1 m), through a 10 % ring.
    "wobbly_ring": {"radius": 0.23, "step": 10, "rate": None, "speed": 0.15, "wander": 0.06, "periods": (2.0, 6.0),
                    "attitude": (0.08, 0.07, 0.03),
                    "defect": {"table": "constriction", "start_m": 6.0, "end_m": 8.0, "ramp_m": 0.3,
                               "radius_loss_fraction": 0.10}},
}
VARIANTS = ("all sensors", "no tlog", "no Ping1D")
# What the CI test holds of the named suite (--check): (traversal, sensors) -> bounds on its row, at the
# goal where met, else the measured level plus a margin (docs/inspection.md).
NAMED_BOUNDS = {
    ("paper_dent", "all sensors"): {"false_per_100m": 1.0, "p95": 35.0, "coverage_pct": 88.0},
    ("fine_oval", "all sensors"): {"false_per_100m": 1.0, "p95": 1.0, "coverage_pct": 90.0},
    ("fine_ring", "all sensors"): {"false_per_100m": 1.0, "p95": 2.5, "coverage_pct": 90.0},
    ("wobbly_ring", "all sensors"): {"false_per_100m": 6.0, "p95": 2.5, "coverage_pct": 75.0},
}


def check_named(table):
    """The named rows past their bounds, as messages (coverage is a lower bound, the rest upper)."""
    broken = []
    for row in table:
        for key, bound in NAMED_BOUNDS.get((row["traversal"], row["sensors"]), {}).items():
            value = row[key]
            ok = value >= bound if key == "coverage_pct" else value <= bound
            if not ok:
                broken.append(f"{row['traversal']} ({row['sensors']}): {key} = {fmt(value)}, bound {bound}")
    return broken


def named_scenario(name, seed):
    n = NAMED[name]
    kind = {"dent": "dent", "ellipse": "oval", "constriction": "constriction"}[n["defect"]["table"]]
    rate = n["rate"] or ping_rate_hz(1.0, n["step"])
    length, start = 16.0, 1.0
    duration = (length - 2.5 - start) / n["speed"]
    roll, pitch, yaw = n["attitude"]
    lines = ["[sim]", f"seed = {seed}", f"duration_s = {duration:.1f}", "", "[sim.pipe]",
             f"radius_m = {n['radius']}", f"length_m = {length}", "", f"[[sim.pipe.{n['defect']['table']}]]"]
    lines += [f"{k} = {v}" for k, v in n["defect"].items() if k != "table"]
    lines += ["", "[sim.trajectory]", f"start_station_m = {start}", f"forward_speed_m_s = {n['speed']}",
              f"speed_wander_m_s = {0.1 * n['speed']:.3f}", f"lateral_wander_m = {n['wander']}",
              f"vertical_wander_m = {0.75 * n['wander']:.3f}", f"max_offset_m = {2 * n['wander']:.3f}",
              f"wander_min_period_s = {n['periods'][0]}", f"wander_max_period_s = {n['periods'][1]}",
              f"roll_wander_rad = {roll}", f"pitch_wander_rad = {pitch}", f"yaw_wander_rad = {yaw}", "",
              "[sim.ping360]", "range_m = 1.0", "number_of_samples = 666", f"step_grad = {n['step']}",
              f"ping_rate_hz = {rate:.3f}", "", "[sim.nav]", "rate_hz = 10.0", "depth_noise_m = 0.002", ""]
    turn_s = GRAD_PER_TURN / n["step"] / rate
    meta = {"case": seed, "kind": kind, "radius_m": n["radius"], "range_m": 1.0, "samples": 666,
            "step_grad": n["step"], "speed_m_s": n["speed"], "pitch_m": n["speed"] * turn_s, "bend": False,
            "wander_m": n["wander"], "defect": dict(n["defect"]), "travel_m": n["speed"] * duration}
    return "\n".join(lines), meta


def run_named(pipescan, work, name, seed, extra):
    """One named traversal simulated once and inspected with each sensor variant: rows per variant."""
    text, meta = named_scenario(name, seed)
    folder = os.path.join(work, f"{name}_{seed}")
    sim = simulate(pipescan, folder, text)
    rows = {}
    for variant in VARIANTS:
        source = os.path.join(folder, "sim_" + variant.replace(" ", "_"))
        shutil.rmtree(source, ignore_errors=True)
        shutil.copytree(sim, source)
        dropped = {"no tlog": "telemetry.tlog", "no Ping1D": "ping1d.bin"}.get(variant)
        if dropped:
            os.remove(os.path.join(source, dropped))
        out = os.path.join(folder, "inspect_" + variant.replace(" ", "_"))
        rows[variant] = inspect_and_score(pipescan, source, out, sim, meta, extra)
    return rows, meta


def named_suite(pipescan, work, extra, seeds):
    """Each named traversal x variant over the seeds: its figure's p95 error, flags and coverage."""
    figure = {"dent": ("depth_err_pct", "%"), "oval": ("ovality_err_pp", "pp"),
              "constriction": ("area_loss_err_pp", "pp")}
    print(f"{'traversal':12s} {'sensors':12s} {'figure':18s} {'p95':>7s} {'D_mean p95':>10s} {'found':>6s} "
          f"{'false/100m':>10s} {'possible':>8s} {'2-sigma cov.':>12s}")
    table = []
    for name in NAMED:
        per_variant = {v: [] for v in VARIANTS}
        travel = 0.0
        for seed in seeds:
            rows, meta = run_named(pipescan, work, name, seed, extra)
            travel += meta["travel_m"]
            for v in VARIANTS:
                per_variant[v].append(rows[v])
        for v in VARIANTS:
            rs = per_variant[v]
            column, unit = figure[rs[0]["kind"]]
            z = [x for r in rs for f in ("d_mean", "d_min", "d_max", "ovality", "area_loss") for x in r["z"].get(f, [])]
            entry = {"traversal": name, "sensors": v, "figure": column, "p95": p95_abs([r.get(column, float("nan")) for r in rs]),
                     "round_d_mean_p95_pct": p95_abs([e for r in rs for e in r["round_d_mean_err_pct"]]),
                     "found": sum(r["detected"] for r in rs), "runs": len(rs),
                     "false_per_100m": 100 * sum(r["false_flags"] for r in rs) / travel,
                     "possible_away": sum(r["possible_away"] for r in rs),
                     "coverage_pct": 100 * sum(abs(x) <= 2 for x in z) / len(z) if z else float("nan")}
            table.append(entry)
            print(f"{name:12s} {v:12s} {column[:14] + ' ' + unit:18s} {fmt(entry['p95']):>7s} "
                  f"{fmt(entry['round_d_mean_p95_pct']):>10s} {entry['found']:3d}/{entry['runs']:<2d} "
                  f"{fmt(entry['false_per_100m']):>10s} {entry['possible_away']:8d} {fmt(entry['coverage_pct']):>12s}",
                  flush=True)
    return table


def read_sections(folder):
    with open(os.path.join(folder, "sections.csv")) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def read_defects(folder):
    with open(os.path.join(folder, "defects.json")) as f:
        j = json.load(f)
    return j if isinstance(j, list) else j.get("defects", [])


def ellipse_truth(radius, k):
    a, b = radius * math.sqrt(k), radius / math.sqrt(k)
    n = 3600
    rs = [a * b / math.sqrt((b * math.cos(t)) ** 2 + (a * math.sin(t)) ** 2) for t in
          (2 * math.pi * i / n for i in range(n))]
    d_mean = 2 * sum(rs) / n
    return 2 * b, 2 * a, 100 * max(d_mean - 2 * b, 2 * a - d_mean) / d_mean


def clock_error_h(a, b):
    d = abs(a - b) % 12
    return min(d, 12 - d)


def median(values):
    v = sorted(values)
    return v[len(v) // 2] if v else float("nan")


def raised_cosine(u, width):
    return 0.0 if abs(u) >= width / 2 else 0.5 * (1 + math.cos(2 * math.pi * u / width))


def sampled_dent_depth(d, truth_pings):
    """The deepest point of the dent any ping's beam centre looked at: what sampling allows."""
    best = 0.0
    for row in truth_pings:
        dc = math.remainder(float(row["beam_clock_rad"]) - d["clock_h"] * math.pi / 6, 2 * math.pi)
        best = max(best, d["depth_m"] * raised_cosine(dc, d["angular_width_rad"]) *
                   raised_cosine(float(row["y_m"]) - d["station_m"], d["axial_width_m"]))
    return best


def grade(value_pct):
    return 1 + sum(value_pct >= limit for limit in (5.0, 10.0, 20.0, 30.0))


def round_sections(meta, reliable):
    """The reliable sections away from the seeded defect: round pipe."""
    d = meta["defect"]
    lo = d.get("start_m", d.get("station_m", 0) - d.get("axial_width_m", 0) / 2)
    hi = d.get("end_m", d.get("station_m", 0) + d.get("axial_width_m", 0) / 2)
    return [s for s in reliable if float(s["station_end_m"]) < lo - 0.5 or float(s["station_start_m"]) > hi + 0.5]


def round_errors(meta, reliable):
    """D_mean error (%) of the round sections: the round-pipe goal."""
    return [100 * (float(s["d_mean_m"]) / (2 * meta["radius_m"]) - 1) for s in round_sections(meta, reliable)]


def z_scores(sections, column, truth):
    """(value - truth) / its standard uncertainty, for the sections that state one."""
    return [(float(s[column]) - truth) / float(s[SD_COLUMN[column]]) for s in sections
            if s.get(SD_COLUMN[column]) and float(s[SD_COLUMN[column]]) > 0]


# Each scored figure's uncertainty column in sections.csv.
SD_COLUMN = {"d_mean_m": "d_mean_sd_m", "d_min_m": "d_min_sd_m", "d_max_m": "d_max_sd_m",
             "ovality_pct": "ovality_sd_pct", "area_loss_pct": "area_loss_sd_pct"}


def score_oval(row, meta, inside):
    """Shape on the plateau; returns the defect types that detect it and its extent."""
    d, r = meta["defect"], meta["radius_m"]
    d_min, d_max, q = ellipse_truth(r, d["aspect_ratio"])
    plateau = inside(d["start_m"] + d["ramp_m"] + 0.5, d["end_m"] - d["ramp_m"] - 0.5)
    row["z"].update(d_min=z_scores(plateau, "d_min_m", d_min), d_max=z_scores(plateau, "d_max_m", d_max),
                    ovality=z_scores(plateau, "ovality_pct", q))
    row.update(truth=f"q {q:.1f} % Dmin {d_min:.3f} Dmax {d_max:.3f}",
               d_min_err_pct=100 * (median([float(s["d_min_m"]) for s in plateau]) / d_min - 1),
               d_max_err_pct=100 * (median([float(s["d_max_m"]) for s in plateau]) / d_max - 1),
               ovality_err_pp=median([float(s["ovality_pct"]) for s in plateau]) - q)
    return {"deformation_elliptical"}, d["start_m"], d["end_m"]


def score_dent(row, meta, inside, truth_pings):
    """The deepest inward deviation over the dent, against the truth and what the beams sampled."""
    d = meta["defect"]
    half = d["axial_width_m"] / 2
    near = inside(d["station_m"] - half, d["station_m"] + half)
    depth = max([float(s["max_inward_deviation_m"]) for s in near], default=0.0)
    best = max(near, key=lambda s: float(s["max_inward_deviation_m"]), default=None)
    sampled = sampled_dent_depth(d, truth_pings)
    row.update(truth=f"depth {d['depth_m']:.3f} m at {d['clock_h']:.0f} h",
               depth_m=round(depth, 4), sampled_m=round(sampled, 4),
               beams=round(math.degrees(d["angular_width_rad"]) / (0.9 * meta["step_grad"]), 1),
               pitches=round(d["axial_width_m"] / meta["pitch_m"], 1),
               depth_err_pct=100 * (depth / d["depth_m"] - 1),
               depth_vs_sampled_pct=100 * (depth / sampled - 1) if sampled > 0 else float("nan"),
               clock_err_h=clock_error_h(float(best["max_inward_clock"]), d["clock_h"]) if best else float("nan"))
    row["resolvable"] = row["beams"] >= 3.0
    return {"deformation_inward_bulge", "constriction"}, d["station_m"] - half, d["station_m"] + half


def score_constriction(row, meta, inside):
    d = meta["defect"]
    loss = 100 * (1 - (1 - d["radius_loss_fraction"]) ** 2)
    plateau = inside(d["start_m"] + d["ramp_m"] + 0.3, d["end_m"] - d["ramp_m"] - 0.3)
    row["z"]["area_loss"] = z_scores(plateau, "area_loss_pct", loss)
    row.update(truth=f"area loss {loss:.1f} %",
               area_loss_err_pp=median([float(s["area_loss_pct"]) for s in plateau]) - loss,
               plateau_sections=len(plateau))
    return {"constriction"}, d["start_m"], d["end_m"]


def score_flags(row, meta, defects, kinds, lo, hi):
    """Detection, the flagged extent and clock, the grade, and the flags away from the defect. A
    "possible" defect (within its uncertainty of the threshold) is counted apart, never as a flag."""
    d, r = meta["defect"], meta["radius_m"]
    flagged = [f for f in defects if f.get("status", "flagged") != "possible"]
    possible = [f for f in defects if f.get("status") == "possible"]
    row["possible_near"] = sum(1 for f in possible if f["type"] in kinds and f["start_m"] <= hi + 0.5
                               and f["end_m"] >= lo - 0.5)
    row["possible_away"] = sum(1 for f in possible if f["end_m"] < lo - 1.0 or f["start_m"] > hi + 1.0)
    hits = [f for f in flagged if f["type"] in kinds and f["start_m"] <= hi + 0.5 and f["end_m"] >= lo - 0.5]
    row["detected"] = bool(hits)
    if meta["kind"] == "constriction" and hits:
        row["start_err_m"] = min(abs(h["start_m"] - d["start_m"]) for h in hits)
        row["end_err_m"] = min(abs(h["end_m"] - d["end_m"]) for h in hits)
    if meta["kind"] == "oval" and hits:
        minor = d["major_axis_clock_h"] + 3  # an axis: either end, 6 h apart
        row["oval_clock_err_h"] = min(min(clock_error_h(h["clock"], minor), clock_error_h(h["clock"], minor + 6))
                                      for h in hits)
    if meta["kind"] == "dent":
        bulges = [h for h in hits if h["type"] == "deformation_inward_bulge"]
        row["grade_right"] = any(h["severity"] == grade(100 * d["depth_m"] / (2 * r)) for h in bulges)
    row["false_flags"] = sum(1 for f in flagged if f["end_m"] < lo - 1.0 or f["start_m"] > hi + 1.0)


def score(meta, sections, flagged, truth_pings, wall_hidden):
    reliable = [s for s in sections if s["reliable"] == "1"]
    row = {"case": meta["case"], "kind": meta["kind"], "r": meta["radius_m"], "step": meta["step_grad"],
           "v": meta["speed_m_s"], "pitch": meta["pitch_m"], "range": meta["range_m"], "samples": meta["samples"],
           "sections": len(sections), "reliable": len(reliable), "wall_hidden": wall_hidden,
           "round_d_mean_err_pct": round_errors(meta, reliable),
           "z": {"d_mean": z_scores(round_sections(meta, reliable), "d_mean_m", 2 * meta["radius_m"]),
                 "ovality": z_scores(round_sections(meta, reliable), "ovality_pct", 0.0)}}

    def inside(lo, hi):
        return [s for s in reliable if lo <= float(s["station_m"]) <= hi]
    if meta["kind"] == "oval":
        kinds, lo, hi = score_oval(row, meta, inside)
    elif meta["kind"] == "dent":
        kinds, lo, hi = score_dent(row, meta, inside, truth_pings)
    else:
        kinds, lo, hi = score_constriction(row, meta, inside)
    score_flags(row, meta, flagged, kinds, lo, hi)
    return row


def simulate(pipescan, folder, text):
    """The scenario written into folder and simulated there: the sim folder's path."""
    os.makedirs(folder, exist_ok=True)
    config = os.path.join(folder, "scenario.toml")
    with open(config, "w") as f:
        f.write(text)
    sim = os.path.join(folder, "sim")
    subprocess.run([pipescan, "simulate", config, "--out", sim], check=True, capture_output=True)
    return sim


def inspect_and_score(pipescan, source, out, truth_sim, meta, extra):
    """`pipescan inspect` of source into out, stations from truth_sim's table, scored against meta."""
    shutil.rmtree(out, ignore_errors=True)
    truth_table = os.path.join(truth_sim, "truth_pings.csv")
    done = subprocess.run([pipescan, "inspect", source, "--out", out, "--radius", str(meta["radius_m"]), "--station",
                           "truth", "--station-table", truth_table] + extra, capture_output=True, text=True)
    # An inspection that measured nothing fails (exit 1) but writes its files: scored as it is.
    if done.returncode != 0 and not (done.returncode == 1 and "failed: no " in done.stderr):
        raise subprocess.CalledProcessError(done.returncode, done.args, done.stdout, done.stderr)
    with open(truth_table) as f:
        truth_pings = list(csv.DictReader(f))
    hidden = "ring-down" in done.stderr  # the inspection's own warning: the wall is inside it
    return score(meta, read_sections(out), read_defects(out), truth_pings, hidden)


def run_case(pipescan, work, case, rng, extra):
    text, meta = scenario(case, rng)
    folder = os.path.join(work, f"case_{case:02d}")
    sim = simulate(pipescan, folder, text)
    return inspect_and_score(pipescan, sim, os.path.join(folder, "inspect"), sim, meta, extra), meta


def fmt(v):
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.2f}"
    return str(v)


def p95_abs(values):
    v = sorted(abs(x) for x in values if not math.isnan(x))
    return v[min(len(v) - 1, int(math.ceil(0.95 * len(v))) - 1)] if v else float("nan")


def dent_within_goal(row):
    """Depth within 15 % of the truth or 5 mm."""
    depth_m = row["depth_m"]
    truth_m = depth_m / (1 + row["depth_err_pct"] / 100) if row["depth_err_pct"] > -100 else float("inf")
    return abs(row["depth_err_pct"]) <= 15.0 or abs(depth_m - truth_m) <= 0.005


# (label, which rows, column, goal, unit): p95 of |column| over the rows (docs/inspection.md).
GOALS = [("oval D_min", "oval", "d_min_err_pct", 1.5, "%"),
         ("oval D_max", "oval", "d_max_err_pct", 1.5, "%"),
         ("oval ovality", "oval", "ovality_err_pp", 1.0, "pp"),
         ("oval clock", "oval", "oval_clock_err_h", 1.0, "h"),
         ("dent depth (>= 3 beams)", "dent3", "depth_err_pct", 15.0, "%"),
         ("dent depth vs sampled (>= 3 beams)", "dent3", "depth_vs_sampled_pct", 15.0, "%"),
         ("dent clock (>= 3 beams)", "dent3", "clock_err_h", 1.0, "h"),
         ("constriction area loss", "constriction", "area_loss_err_pp", 2.0, "pp"),
         ("constriction start", "constriction", "start_err_m", 0.25, "m"),
         ("constriction end", "constriction", "end_err_m", 0.25, "m")]


def goal_rows(rows, which):
    measured = [r for r in rows if not r["wall_hidden"]]
    if which == "dent3":
        return [r for r in measured if r["kind"] == "dent" and r["resolvable"]]
    return [r for r in measured if r["kind"] == which]


def summarise(rows, travel_m):
    """Each goal's measured value, its target, and whether it is met."""
    out = []
    for label, which, column, goal, unit in GOALS:
        values = [r[column] for r in goal_rows(rows, which) if column in r]
        out.append((label, p95_abs(values), goal, unit, len(values)))
    measured = [r for r in rows if not r["wall_hidden"]]
    round_errors = [e for r in measured for e in r["round_d_mean_err_pct"]]
    out.append(("round D_mean", p95_abs(round_errors), 1.0, "%", len(round_errors)))
    detected = sum(r["detected"] for r in measured)
    out.append(("missed defects", 100 * (1 - detected / max(1, len(measured))), 5.0, "%", len(measured)))
    out.append(("false flags per 100 m", 100 * sum(r["false_flags"] for r in measured) / travel_m, 1.0, "", len(measured)))
    out.append(("possible, away from defects, per 100 m", 100 * sum(r["possible_away"] for r in measured) / travel_m,
                float("inf"), "", len(measured)))
    dents = goal_rows(rows, "dent3")
    out.append(("dents off depth goal", 100 * sum(not dent_within_goal(r) for r in dents) / max(1, len(dents)),
                5.0, "%", len(dents)))
    out.append(("dents graded wrong", 100 * sum(not r["grade_right"] for r in dents) / max(1, len(dents)), 5.0, "%",
                len(dents)))
    return out


def coverage(rows):
    """Per figure: the share of sections whose error is within 2 standard uncertainties (goal 90-98 %)."""
    out = []
    for figure in ("d_mean", "d_min", "d_max", "ovality", "area_loss"):
        z = [v for r in rows if not r["wall_hidden"] for v in r["z"].get(figure, [])]
        within = sum(abs(v) <= 2.0 for v in z)
        out.append((figure, 100.0 * within / len(z) if z else float("nan"), len(z)))
    return out


def print_coverage(rows):
    print(f"\n{'2-sigma coverage (goal 90-98 %)':38s} {'%':>9s}  sections")
    for figure, share, n in coverage(rows):
        print(f"{figure:38s} {fmt(share):>9s}  {n:8d}")


def print_goals(summary, rows):
    print(f"\n{'goal':38s} {'p95/value':>9s}  {'goal':>6s}  cases")
    for label, value, goal, unit, n in summary:
        print(f"{label:38s} {fmt(value):>9s} {unit:2s} {goal:6.2f} {n:5d}  {'met' if value <= goal else 'NOT met'}")
    for kind in ("oval", "dent", "constriction"):
        of = [r for r in rows if r["kind"] == kind and not r["wall_hidden"]]
        print(f"detected {kind}: {sum(r['detected'] for r in of)} of {len(of)}")
    hidden = [r["case"] for r in rows if r["wall_hidden"]]
    if hidden:
        print(f"not measurable (wall inside the ring-down, the inspection warns): cases {hidden}")


# What the CI test holds (--check), per pace: each goal's bound, the goal itself where it is met, else
# the level measured when it was last changed plus a margin (docs/inspection.md has the measured table).
BOUNDS = {
    "quick": {"oval D_min": 2.0, "oval D_max": 2.0, "oval ovality": 1.3, "oval clock": 1.0,
              "dent depth (>= 3 beams)": 80.0, "dent depth vs sampled (>= 3 beams)": 80.0,
              "dent clock (>= 3 beams)": 4.0, "constriction area loss": 2.0, "constriction start": 0.45,
              "constriction end": 1.8, "round D_mean": 2.0, "missed defects": 18.0, "false flags per 100 m": 1.0,
              "dents off depth goal": 75.0, "dents graded wrong": 86.0},
    "real": {"oval D_min": 1.5, "oval D_max": 7.0, "oval ovality": 5.0, "oval clock": 1.0,
             "dent depth (>= 3 beams)": 95.0, "dent depth vs sampled (>= 3 beams)": 95.0,
             "dent clock (>= 3 beams)": 3.0, "constriction area loss": 4.6, "constriction start": 0.45,
             "constriction end": 1.4, "round D_mean": 1.8, "missed defects": 14.0, "false flags per 100 m": 1.0,
             "dents off depth goal": 86.0, "dents graded wrong": 100.0},
}
# Every figure's 2-sigma coverage is held inside this band (%); the goal is 90-98.
COVERAGE_BOUNDS = {"quick": (85.0, 99.5), "real": (80.0, 100.0)}


def check(summary, rows, pace):
    """The goals and coverages past their bounds, as messages."""
    bounds = BOUNDS[pace]
    broken = [f"{label} = {fmt(value)}, bound {bounds[label]}" for label, value, _, _, _ in summary
              if label in bounds and not value <= bounds[label]]
    lo, hi = COVERAGE_BOUNDS[pace]
    broken += [f"2-sigma coverage of {figure} = {fmt(share)} %, bounds {lo}-{hi}"
               for figure, share, n in coverage(rows) if n > 0 and not lo <= share <= hi]
    return broken


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pipescan")
    parser.add_argument("--cases", type=int, default=24)
    parser.add_argument("--work", default=None)
    parser.add_argument("--json", default=None)
    parser.add_argument("--config", default=None, help="a pipescan config for inspect (to compare settings)")
    parser.add_argument("--pace", choices=["quick", "real"], default="quick",
                        help="quick turns, or the Ping360's real timing (the emulator's calibrated model)")
    parser.add_argument("--suite", choices=["seeded", "named"], default="seeded",
                        help="the 24 seeded traversals, or the named ones at the real pace with sensor variants")
    parser.add_argument("--seeds", type=int, default=3, help="seeds per named traversal")
    parser.add_argument("--check", action="store_true", help="exit 1 if a goal is worse than its bound (BOUNDS)")
    args = parser.parse_args()
    global PACE
    PACE = args.pace
    work = args.work or tempfile.mkdtemp(prefix="pipescan-deform-")
    if args.suite == "named":
        PACE = "real"
        table = named_suite(args.pipescan, work, ["--config", args.config] if args.config else [],
                            [2000 + k for k in range(args.seeds)])
        if args.json:
            with open(args.json, "w") as f:
                json.dump(table, f, indent=1)
        broken = check_named(table) if args.check else []
        for message in broken:
            print(f"CHECK FAILED: {message}", file=sys.stderr)
        return 1 if broken else 0
    rng = random.Random(20261218)
    rows, travel = [], 0.0
    for case in range(args.cases):
        row, meta = run_case(args.pipescan, work, case, rng, ["--config", args.config] if args.config else [])
        rows.append(row)
        travel += meta["travel_m"]
        print(" ".join(f"{k}={fmt(v)}" for k, v in row.items() if k not in ("round_d_mean_err_pct", "z")), flush=True)
    summary = summarise(rows, travel)
    print_goals(summary, rows)
    print_coverage(rows)
    print(f"\n{travel:.0f} m traversed; work folder {work}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "travel_m": travel, "summary": summary, "coverage": coverage(rows)}, f, indent=1)
    if args.check:
        broken = check(summary, rows, args.pace)
        for message in broken:
            print(f"CHECK FAILED: {message}", file=sys.stderr)
        return 1 if broken else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
