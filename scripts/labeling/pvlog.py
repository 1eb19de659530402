"""Reads the Ping360 profiles of a Ping Viewer .bin log (docs/formats.md) for the labeling sheets.

An independent reader in Python: the profiles it yields are numbered as `pipescan ranges` numbers them
(usable device_data from 0), which label_sheets.py checks against that CSV before it draws anything.
"""
import struct

TICK_S = 25e-9      # io::ping::kSamplePeriodTick_s
GRAD_PER_TURN = 400  # io::ping::kGradPerTurn


def _qstring(buf, pos):
    (n,) = struct.unpack_from(">I", buf, pos)
    pos += 4
    if n == 0xFFFFFFFF:
        return "", pos
    return buf[pos:pos + n].decode("utf-16-be", "replace"), pos + n


def _digits(text):
    out = []
    for ch in text:
        if ch.isdigit():
            out.append(str(int(ch)) if not ch.isascii() else ch)
        else:
            out.append(ch)
    return "".join(out)


def _seconds(stamp):
    h, m, s = _digits(stamp).split(":")
    return int(h) * 3600 + int(m) * 60 + float(s)


def records(buf):
    """(time_s, bytes) of every record; the header is skipped when present."""
    pos = 0
    title, p = _qstring(buf, 0)
    if title == "PingViewer sensor log file":
        pos = p + 4
        for _ in range(5):
            _, pos = _qstring(buf, pos)
        pos += 8
    while pos + 8 <= len(buf):
        stamp, pos = _qstring(buf, pos)
        (n,) = struct.unpack_from(">I", buf, pos)
        pos += 4
        if pos + n > len(buf):
            return
        yield _seconds(stamp), buf[pos:pos + n]
        pos += n


def frames(buf):
    """(time_s, message id, payload) of every intact frame, stamped by the record of its last byte."""
    stream = bytearray()
    ends = []  # (end offset, time)
    for t, data in records(buf):
        stream += data
        ends.append((len(stream), t))
    k = 0
    i = 0
    n = len(stream)
    while i + 10 <= n:
        if stream[i] != 0x42 or stream[i + 1] != 0x52:
            i += 1
            continue
        length, mid = struct.unpack_from("<HH", stream, i + 2)
        end = i + 10 + length
        if end > n:
            i += 1
            continue
        (check,) = struct.unpack_from("<H", stream, end - 2)
        if (sum(stream[i:end - 2]) & 0xFFFF) != check:
            i += 1
            continue
        while ends[k][0] < end:
            k += 1
        yield ends[k][1], mid, bytes(stream[i + 8:end - 2])
        i = end


def profiles(path, speed_of_sound=1500.0):
    """Usable Ping360 profiles in order: dicts with time_s, angle_grad, gain, samples (bytes), step_m."""
    with open(path, "rb") as f:
        buf = f.read()
    for t, mid, p in frames(buf):
        if mid == 2300:
            mode, gain, angle, tx, period, freq, nsamp, dlen = struct.unpack_from("<BBHHHHHH", p, 0)
            data = p[14:14 + dlen]
        elif mid == 2301:
            mode, gain, angle, tx, period, freq, start, stop, steps, delay, nsamp, dlen = \
                struct.unpack_from("<BBHHHHHHBBHH", p, 0)
            data = p[20:20 + dlen]
        else:
            continue
        # What ping360_profile_problem() refuses is no profile here either (the numbering must agree).
        if dlen == 0 or dlen != nsamp or len(data) != dlen or angle >= GRAD_PER_TURN:
            continue
        yield {"time_s": t, "angle_grad": angle, "gain": gain, "transmit_us": tx, "frequency_khz": freq,
               "samples": data, "step_m": speed_of_sound * period * TICK_S / 2.0}
