#!/usr/bin/env python3
"""Independent count of the Ping protocol frames in Ping Viewer .bin logs.

Written separately from the C++ reader (whole-file, regex-free, Python) to establish the expected
values that tests/io/pingviewer/real_recordings_test.cpp keeps: per file the number of intact
frames per message id, the Ping360 angle steps and sample counts. Usage:
    python3 scripts/independent_log_count.py ../shared/datasets/public/*/*.bin
"""
import collections
import struct
import sys


def records(data):
    pos = 0
    magic = "PingViewer sensor log file".encode("utf-16-be")
    if data[:4] == struct.pack(">I", len(magic)) and data[4:4 + len(magic)] == magic:
        pos = 4 + len(magic) + 4  # magic, version
        for _ in range(5):
            n = struct.unpack(">I", data[pos:pos + 4])[0]
            pos += 4 + (0 if n == 0xFFFFFFFF else n)
        pos += 8  # family, type
    while pos + 4 <= len(data):
        n = struct.unpack(">I", data[pos:pos + 4])[0]
        if pos + 4 + n + 4 > len(data):
            return
        pos += 4 + n
        m = struct.unpack(">I", data[pos:pos + 4])[0]
        pos += 4
        yield data[pos:pos + m]  # a truncated last record yields what is there
        pos += m


def frames(stream):
    i = 0
    while i + 10 <= len(stream):
        if stream[i] != 0x42 or stream[i + 1] != 0x52:
            i += 1
            continue
        length, msg_id = struct.unpack("<HH", stream[i + 2:i + 6])
        end = i + 8 + length
        if length > 10230 or end + 2 > len(stream):
            i += 1
            continue
        if sum(stream[i:end]) & 0xFFFF == struct.unpack("<H", stream[end:end + 2])[0]:
            yield msg_id, stream[i + 8:end]
            i = end + 2
        else:
            i += 1


def main():
    for path in sys.argv[1:]:
        data = open(path, "rb").read()
        stream = b"".join(records(data))
        counts = collections.Counter()
        steps = collections.Counter()
        samples = collections.Counter()
        last = None
        for msg_id, payload in frames(stream):
            counts[msg_id] += 1
            if msg_id == 2300:
                angle = struct.unpack("<H", payload[2:4])[0] % 400
                samples[struct.unpack("<H", payload[10:12])[0]] += 1
                if last is not None:
                    step = (angle - last) % 400
                    steps[step - 400 if step >= 200 else step] += 1
                last = angle
        print(path)
        print("  counts", dict(sorted(counts.items())))
        print("  steps", dict(sorted(steps.items())))
        print("  samples", dict(sorted(samples.items())))


if __name__ == "__main__":
    main()
