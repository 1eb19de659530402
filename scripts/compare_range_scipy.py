#!/usr/bin/env python3
"""Reference implementation of the released range extraction (numpy/scipy) for pipescan.

The released pipeline (bluerobotics_sonar utils.py, see /work/shared/research/paper-code.md):
drop n0 bins; scipy gaussian_filter1d(sigma, mode='nearest', truncate=4) on uint8 (truncated back
to uint8); numpy convolve 'valid' with linspace(1, -1, L); negatives to 0; find_peaks(height=tau,
width=0.1); first peak k*; b* = clip(n0 + k* + L - 1, 0, N - 1); range = b* / (N - 1) * r_max.

Commands (run with Debian's python3: /usr/bin/python3, numpy 1.24, scipy 1.10):
  fixtures OUTDIR          write tests/core/sonar/data/{paper_stages,paper_ranges,cwt_peaks}.txt
  compare --dump-tool EXE  run the C++ dump tool on Ping360-like pings, check every k* and range
                           agrees exactly, and print the speed ratio measured in this run
  exp-check                how many profiles plain gaussian_filter1d changes on this CPU (numpy's
                           own exp on AVX-512, see docs/range-extraction.md)

Profiles come from an integer-only generator that tests/core/sonar/synthetic_profiles.h mirrors,
so fixtures store (kind, seed, N) and the expected answers, not the samples.
"""
import argparse
import math
import os
import struct
import subprocess
import sys
import time

import numpy as np
from scipy.ndimage import correlate1d, gaussian_filter1d
from scipy.signal import find_peaks, find_peaks_cwt

MASK = (1 << 64) - 1

# ---------------------------------------------------------------- profile generator (mirrored in C++)


class SplitMix64:
    def __init__(self, seed):
        self.state = seed & MASK

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def below(self, n):
        return self.next() % n


KINDS = {"uniform": 0, "blocks": 1, "echo": 2, "step": 3}


def generate(kind, seed, n):
    """Integer-only synthetic profile: the C++ tests regenerate it bit for bit."""
    rng = SplitMix64(seed * 1000003 + KINDS[kind])
    if kind == "uniform":
        return [rng.below(256) for _ in range(n)]
    if kind == "blocks":
        out = []
        while len(out) < n:
            length = 1 + rng.below(12)
            level = rng.below(256)
            out.extend([level] * length)
        return out[:n]
    if kind == "step":
        lo = rng.below(60)
        hi = lo + 40 + rng.below(256 - lo - 40)
        edge = 30 + rng.below(max(1, n - 60))
        return [lo if i < edge else hi for i in range(n)]
    # "echo": ring-down, speckled background, a wall echo with a finite rise and a slow decay,
    # sometimes a weaker multipath echo at twice the range.
    ring = 200 + rng.below(56)
    ring_len = 10 + rng.below(30)
    noise_amp = 5 + rng.below(40)
    wall = 25 + rng.below(max(1, n - 60))
    amp = 40 + rng.below(216)
    rise = 1 + rng.below(6)
    decay = 5 + rng.below(40)
    multipath = rng.below(3) == 0
    out = []
    for i in range(n):
        v = rng.below(noise_amp + 1)
        if i < ring_len:
            v += ring * (ring_len - i) // ring_len
        for (w, a) in ((wall, amp), (2 * wall, amp // 2)) if multipath else ((wall, amp),):
            if w <= i < w + rise:
                e = a * (i - w + 1) // rise
            elif i >= w + rise:
                e = a * decay // (decay + i - w - rise)
            else:
                e = 0
            v += e * (192 + rng.below(64)) // 256
        out.append(min(v, 255))
    return out


# 1.5 mm bins: Ping360 at 1 m range, 2 us sample period, 1500 m/s (paper-code.md table 1.2).
SAMPLE_PERIOD_S = 2e-6
SPEED_OF_SOUND_M_S = 1500.0


def max_range_m(n):
    step = 0.5 * SPEED_OF_SOUND_M_S * SAMPLE_PERIOD_S
    return float(n) * step


# ---------------------------------------------------------------- the released pipeline


def libm_gaussian_weights(sigma, truncate=4.0):
    """scipy's _gaussian_kernel1d with the C library's exp instead of numpy's (see exp-check)."""
    radius = int(truncate * float(sigma) + 0.5)
    x = np.arange(-radius, radius + 1)
    arg = -0.5 / (sigma * sigma) * x ** 2
    phi = np.array([math.exp(v) for v in arg])
    phi = phi / phi.sum()
    return phi[::-1]


def smooth(s, sigma, exp_source):
    if exp_source == "numpy":
        return gaussian_filter1d(s, sigma, mode="nearest")
    return correlate1d(s, libm_gaussian_weights(sigma), mode="nearest")


def released_stages(profile, n0=20, sigma=3.0, window=15, tau=150.0, exp_source="libm"):
    s = np.asarray(profile, dtype=np.uint8)[n0:]
    g = smooth(s, sigma, exp_source)
    w = np.linspace(1, -1, window)
    d = np.convolve(g, w, "valid")
    d[d < 0] = 0
    peaks, _ = find_peaks(d, height=tau, width=0.1)
    return g, d, peaks


def released_range(profile, r_max, n0=20, sigma=3.0, window=15, tau=150.0, exp_source="libm"):
    n = len(profile)
    _, _, peaks = released_stages(profile, n0, sigma, window, tau, exp_source)
    if len(peaks) == 0:
        return None, None
    b = int(np.clip(n0 + peaks[0] + (window - 1), 0, n - 1))
    return int(peaks[0]), b / (n - 1) * r_max


# CWT detector defaults (core/include/pipescan/core/sonar/cwt_detector.h).
CWT_WIDTHS = [2.0, 4.0, 8.0, 16.0]


def cwt_first_peak(profile, n0=20, sigma=3.0, window=15, tau=150.0, widths=CWT_WIDTHS,
                   min_length=2, min_snr=1.0, noise_perc=10.0):
    """scipy.signal.find_peaks_cwt on the rectified edge response, then the first ridge peak with
    d >= tau (the selection the C++ CwtDetector makes)."""
    _, d, _ = released_stages(profile, n0, sigma, window, tau)
    if len(d) < 3:
        return None
    peaks = find_peaks_cwt(d, widths, min_length=min_length, min_snr=min_snr,
                           noise_perc=noise_perc)
    for p in peaks:
        if d[p] >= tau:
            return int(p)
    return None


# ---------------------------------------------------------------- fixtures

STAGE_CASES = [
    # (kind, seed, N): small profiles whose every stage goes into the fixture
    ("step", 1, 96), ("step", 2, 96), ("step", 7, 96), ("echo", 3, 120), ("echo", 11, 120),
    ("blocks", 5, 96), ("uniform", 4, 80), ("blocks", 9, 100),
]


def range_cases():
    sizes = [40, 96, 200, 666, 1200]
    cases = []
    for kind in ("uniform", "blocks", "echo", "step"):
        count = 150 if kind in ("echo", "step") else 60
        for seed in range(count):
            cases.append((kind, seed, sizes[seed % len(sizes)]))
    return cases


def write_fixtures(outdir):
    os.makedirs(outdir, exist_ok=True)
    header = ("# Generated by: /usr/bin/python3 scripts/compare_range_scipy.py fixtures "
              "tests/core/sonar/data\n# numpy %s, scipy %s; defaults n0=20 sigma=3 L=15 tau=150; "
              "Gaussian weights with libm exp.\n" % (np.__version__, __import__("scipy").__version__))
    with open(os.path.join(outdir, "paper_stages.txt"), "w") as f:
        f.write(header)
        f.write("# case KIND SEED N / smoothed g (uint8) / edge d (float64 hex) / peak k* / range (hex)\n")
        for kind, seed, n in STAGE_CASES:
            p = generate(kind, seed, n)
            g, d, peaks = released_stages(p)
            k, r = released_range(p, max_range_m(n))
            f.write("case %s %d %d\n" % (kind, seed, n))
            f.write("g " + " ".join(str(int(v)) for v in g) + "\n")
            f.write("d " + " ".join(float(v).hex() for v in d) + "\n")
            f.write("peak %s\n" % ("none" if k is None else str(k)))
            f.write("range %s\n" % ("none" if r is None else float(r).hex()))
    with open(os.path.join(outdir, "paper_ranges.txt"), "w") as f:
        f.write(header)
        f.write("# KIND SEED N PEAK RANGE(hex) (none = no peak above tau)\n")
        for kind, seed, n in range_cases():
            p = generate(kind, seed, n)
            k, r = released_range(p, max_range_m(n))
            f.write("%s %d %d %s %s\n" % (kind, seed, n, "none" if k is None else k,
                                           "none" if r is None else float(r).hex()))
    with open(os.path.join(outdir, "cwt_peaks.txt"), "w") as f:
        f.write(header)
        f.write("# find_peaks_cwt(d, widths=%s, min_length=2, min_snr=1, noise_perc=10), first peak "
                "with d >= tau\n# KIND SEED N PEAK\n" % CWT_WIDTHS)
        for kind, seed, n in range_cases():
            if kind not in ("echo", "step") or seed >= 60:
                continue
            p = generate(kind, seed, n)
            k = cwt_first_peak(p)
            f.write("%s %d %d %s\n" % (kind, seed, n, "none" if k is None else k))
    print("wrote fixtures to", outdir)


# ---------------------------------------------------------------- compare with the C++ dump tool


def read_dump(path):
    """Binary file of bench/range_dump.cpp: header, then per profile its samples and C++ results."""
    with open(path, "rb") as f:
        data = f.read()
    magic, version, count, n = struct.unpack_from("<8sIII", data, 0)
    assert magic == b"PSRANGE\0" and version == 1, "not a range dump"
    off = 20
    (cpp_s_per_profile,) = struct.unpack_from("<d", data, off)
    off += 8
    profiles = []
    for _ in range(count):
        r_max, peak, rng_ok, rng = struct.unpack_from("<diid", data, off)
        off += 24
        samples = np.frombuffer(data, dtype=np.uint8, count=n, offset=off)
        off += n
        profiles.append((samples, r_max, peak if peak >= 0 else None, rng if rng_ok else None))
    return cpp_s_per_profile, profiles


def compare(args):
    dump = os.path.join(args.workdir, "range_dump_%d.bin" % args.samples)
    cmd = [args.dump_tool, "--out", dump, "--count", str(args.count), "--samples", str(args.samples),
           "--seed", str(args.seed)]
    subprocess.run(cmd, check=True)
    cpp_s, profiles = read_dump(dump)
    mismatches = 0
    t0 = time.perf_counter()
    results = [released_range(p, r_max) for (p, r_max, _, _) in profiles]
    py_s = (time.perf_counter() - t0) / len(profiles)
    for i, ((p, r_max, cpp_peak, cpp_range), (py_peak, py_range)) in enumerate(zip(profiles, results)):
        if cpp_peak != py_peak or cpp_range != py_range:
            mismatches += 1
            if mismatches <= 5:
                print("profile %d: C++ peak %s range %r, scipy peak %s range %r" %
                      (i, cpp_peak, cpp_range, py_peak, py_range))
    found = sum(1 for r in results if r[1] is not None)
    print("N=%d: %d profiles (%d with a range), %d mismatches" %
          (args.samples, len(profiles), found, mismatches))
    print("N=%d: scipy %.1f us/profile, C++ paper detector %.3f us/profile: C++ is %.0fx faster" %
          (args.samples, py_s * 1e6, cpp_s * 1e6, py_s / cpp_s))
    return mismatches


def exp_check(_args):
    sigma = 3.0
    radius = int(4.0 * sigma + 0.5)
    x = np.arange(-radius, radius + 1)
    arg = -0.5 / (sigma * sigma) * x ** 2
    differ = int(np.sum(np.exp(arg) != np.array([math.exp(v) for v in arg])))
    print("numpy exp vs libm exp: %d of %d Gaussian weights differ" % (differ, len(arg)))
    changed_g = changed_r = total = 0
    for kind, seed, n in range_cases():
        p = generate(kind, seed, n)
        g1, _, _ = released_stages(p, exp_source="numpy")
        g2, _, _ = released_stages(p, exp_source="libm")
        changed_g += int(np.sum(g1 != g2))
        total += len(g1)
        if released_range(p, 1.0, exp_source="numpy") != released_range(p, 1.0, exp_source="libm"):
            changed_r += 1
    print("smoothed samples that differ: %d of %d; ranges that differ: %d of %d profiles" %
          (changed_g, total, changed_r, len(range_cases())))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    fx = sub.add_parser("fixtures")
    fx.add_argument("outdir")
    cp = sub.add_parser("compare")
    cp.add_argument("--dump-tool", required=True)
    cp.add_argument("--count", type=int, default=2000)
    cp.add_argument("--samples", type=int, nargs="+", default=[666, 1200])
    cp.add_argument("--seed", type=int, default=42)
    cp.add_argument("--workdir", default="/tmp")
    sub.add_parser("exp-check")
    args = ap.parse_args()
    if args.cmd == "fixtures":
        write_fixtures(args.outdir)
        return 0
    if args.cmd == "exp-check":
        exp_check(args)
        return 0
    bad = 0
    for n in args.samples:
        one = argparse.Namespace(**vars(args))
        one.samples = n
        bad += compare(one)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
