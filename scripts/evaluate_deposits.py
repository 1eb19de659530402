#!/usr/bin/env python3
"""Silted-culvert evaluation: simulated 0.60 m culverts with a settled deposit on the invert (5-25 % of
D high, on round and oval pipes, with and without the Ping1D) at the Ping360's real pace, each run
through `pipescan inspect` and scored against the simulator's deposit: found as a deposit, its height
within 3 pp of D, its volume within 20 %, and no other flag (an oval pipe's own oval excepted).

Usage: scripts/evaluate_deposits.py PIPESCAN [--work DIR] [--json OUT] [--check]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import evaluate_deformations as ev  # noqa: E402  (one simulate and one reader for both suites)

RADIUS_M = 0.30
HEIGHTS = (0.05, 0.10, 0.15, 0.20, 0.25)  # of D
SHAPES = {"round": 1.0, "oval": round(1.06 ** 2, 4)}  # aspect a/b of an equal-area oval, major at 3 h
DEPOSIT = {"start_m": 5.0, "end_m": 11.0, "ramp_m": 0.5}
HEIGHT_GOAL_PP, VOLUME_GOAL_PCT = 3.0, 20.0


def scenario(height_frac, aspect, seed):
    """A 16 m culvert at 10-gradian steps, the emulator's real ping rate at 1 m range, 0.1 m/s."""
    rate = 1.0 / (ev.MOTOR_S_PER_GRAD * 10 + 2.0 / ev.SOUND_M_S + ev.OVERHEAD_S)
    lines = ["[sim]", f"seed = {seed}", "duration_s = 125.0", "", "[sim.pipe]", f"radius_m = {RADIUS_M}",
             "length_m = 16.0", "", "[[sim.pipe.deposit]]"]
    lines += [f"{k} = {v}" for k, v in DEPOSIT.items()] + [f"height_m = {height_frac * 2 * RADIUS_M:.4f}", ""]
    if aspect > 1.0:
        lines += ["[[sim.pipe.ellipse]]", "start_m = 0.0", "end_m = 16.0", "ramp_m = 0.0",
                  f"aspect_ratio = {aspect}", "major_axis_clock_h = 3.0", ""]
    lines += ["[sim.trajectory]", "start_station_m = 1.0", "forward_speed_m_s = 0.1", "speed_wander_m_s = 0.01",
              "lateral_wander_m = 0.04", "vertical_wander_m = 0.03", "max_offset_m = 0.08",
              "wander_min_period_s = 2.0", "wander_max_period_s = 6.0", "roll_wander_rad = 0.03",
              "pitch_wander_rad = 0.02", "yaw_wander_rad = 0.02", "", "[sim.ping360]", "range_m = 1.0",
              "number_of_samples = 666", "step_grad = 10", f"ping_rate_hz = {rate:.3f}", "", "[sim.nav]",
              "rate_hz = 10.0", "depth_noise_m = 0.002", ""]
    return "\n".join(lines)


def truth_volume_m3(height_m, aspect):
    """The pipe's cross-section below the top, integrated over the deposit's smootherstep ramps."""
    a, b = RADIUS_M * math.sqrt(aspect), RADIUS_M / math.sqrt(aspect)

    def below(h):  # area of the oval under the level z = -b + h (x half-width a sqrt(1 - z^2 / b^2))
        n, area = 400, 0.0
        for k in range(n):
            z = -b + (k + 0.5) * h / n
            area += 2 * a * math.sqrt(max(0.0, 1 - (z / b) ** 2)) * h / n
        return area

    def smootherstep(u):
        u = min(max(u, 0.0), 1.0)
        return u * u * u * (u * (u * 6 - 15) + 10)

    s0, s1, ramp, ds = DEPOSIT["start_m"], DEPOSIT["end_m"], DEPOSIT["ramp_m"], 0.01
    steps = int((s1 - s0) / ds)
    return sum(below(height_m * min(smootherstep((s0 + (k + 0.5) * ds - s0) / ramp),
                                    smootherstep((s1 - s0 - (k + 0.5) * ds) / ramp))) * ds for k in range(steps))


def score(defects, height_frac, aspect):
    deposits = [d for d in defects if d["type"] == "deposit_settled" and d["status"] == "flagged"]
    others = [d for d in defects if d["type"] != "deposit_settled" and d["status"] == "flagged"
              and not (aspect > 1.0 and d["type"] == "deformation_elliptical")]
    row = {"found": bool(deposits), "other_flags": len(others),
           "others": ";".join(f"{d['code'] or d['type']}@{d['start_m']:.1f}" for d in others)}
    if deposits:
        d = max(deposits, key=lambda x: x["volume_m3"])
        truth = truth_volume_m3(height_frac * 2 * RADIUS_M, aspect)
        row.update(height_err_pp=d["height_pct"] - 100 * height_frac,
                   volume_err_pct=100 * (d["volume_m3"] - truth) / truth, volume_m3=d["volume_m3"], truth_m3=truth)
    row["ok"] = (row["found"] and row["other_flags"] == 0 and abs(row["height_err_pp"]) <= HEIGHT_GOAL_PP
                 and abs(row["volume_err_pct"]) <= VOLUME_GOAL_PCT)
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pipescan")
    parser.add_argument("--work", default=None)
    parser.add_argument("--json", default=None)
    parser.add_argument("--check", type=int, default=None, metavar="N",
                        help="exit 1 unless at least N cases meet the goals (the CI test holds the measured level)")
    args = parser.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="pipescan-deposits-")
    rows = []
    print(f"{'shape':6s} {'height':>6s} {'sensors':10s} {'found':>5s} {'height err':>10s} {'volume err':>10s} "
          f"{'others':>6s}")
    for shape, aspect in SHAPES.items():
        for k, frac in enumerate(HEIGHTS):
            folder = os.path.join(work, f"{shape}_{int(100 * frac)}")
            sim = ev.simulate(args.pipescan, folder, scenario(frac, aspect, 3000 + k))
            for variant in ("all sensors", "no Ping1D"):
                source = os.path.join(folder, "sim_" + variant.replace(" ", "_"))
                shutil.rmtree(source, ignore_errors=True)
                shutil.copytree(sim, source)
                if variant == "no Ping1D":
                    os.remove(os.path.join(source, "ping1d.bin"))
                out = os.path.join(folder, "inspect_" + variant.replace(" ", "_"))
                shutil.rmtree(out, ignore_errors=True)
                subprocess.run([args.pipescan, "inspect", source, "--out", out, "--radius", str(RADIUS_M),
                                "--station", "truth", "--station-table", os.path.join(sim, "truth_pings.csv")],
                               check=True, capture_output=True)
                row = {"shape": shape, "height_pct": 100 * frac, "sensors": variant}
                row.update(score(ev.read_defects(out), frac, aspect))
                rows.append(row)
                print(f"{shape:6s} {100 * frac:5.0f}% {variant:10s} {str(row['found']):>5s} "
                      f"{ev.fmt(row.get('height_err_pp', float('nan'))):>8s}pp "
                      f"{ev.fmt(row.get('volume_err_pct', float('nan'))):>9s}% {row['other_flags']:6d} {row['others']}",
                      flush=True)
    met = sum(r["ok"] for r in rows)
    print(f"\n{met} of {len(rows)} cases meet the goals (found, height within {HEIGHT_GOAL_PP} pp, volume within "
          f"{VOLUME_GOAL_PCT} %, no other flag); work folder {work}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    if args.check is not None and met < args.check:
        print(f"CHECK FAILED: {met} cases meet the goals, bound {args.check}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
