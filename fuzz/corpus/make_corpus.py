#!/usr/bin/env python3
"""Writes the small seed corpora in fuzz/corpus/<target>/ (hand-made Ping streams and Ping Viewer
logs, written from ping-formats.md §1-6; no real recording is copied). Run from the repo root:
    python3 fuzz/corpus/make_corpus.py
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def frame(msg_id, payload, src=2):
    head = b"BR" + struct.pack("<HHBB", len(payload), msg_id, src, 0) + payload
    return head + struct.pack("<H", sum(head) & 0xFFFF)


def device_data(angle, n):
    data = bytes((i * 37 + angle) & 0xFF for i in range(n))
    return frame(2300, struct.pack("<BBHHHHHH", 1, 0, angle, 11, 88, 750, n, n) + data)


def auto_device_data(angle, n):
    data = bytes((i * 11) & 0xFF for i in range(n))
    return frame(2301, struct.pack("<BBHHHHHHBBHH", 1, 1, angle, 11, 88, 750, 150, 250, 1, 0, n, n) + data)


INFO = frame(4, bytes([2, 67, 3, 1, 1, 0]))
PING1D = (frame(1211, struct.pack("<IB", 1234, 90)) +
          frame(1300, struct.pack("<IHHIIIIH", 1500, 80, 100, 7, 0, 5000, 2, 4) + bytes([1, 2, 3, 4])) +
          frame(1203, struct.pack("<I", 1500000)))
COMMON = frame(1, struct.pack("<H", 2903)) + frame(2, struct.pack("<H", 6) + b"nope") + frame(3, b"hi") + \
    frame(5, bytes([1, 2, 0, 0])) + frame(6, struct.pack("<H", 5))
STREAM = INFO + device_data(200, 40) + device_data(201, 40) + auto_device_data(202, 24)


def qstring(text):
    raw = text.encode("utf-16-be")
    return struct.pack(">I", len(raw)) + raw


def header(tag="v2.1.0"):
    out = qstring("PingViewer sensor log file") + struct.pack(">I", 1)
    for s in ("6ec938b", "2020-02-25T19:01:23-05:00", tag, "Windows 7 SP 1 (6.1)", "7sp1"):
        out += qstring(s)
    return out + struct.pack(">ii", 1, 2)


def elapsed(ms, digits="0123456789"):
    text = "%02d:%02d:%02d.%03d" % (ms // 3600000, ms // 60000 % 60, ms // 1000 % 60, ms % 1000)
    return "".join(digits[int(c)] if c.isdigit() else c for c in text)


def log(chunks, with_header=True, digits="0123456789"):
    out = header() if with_header else b""
    for i, chunk in enumerate(chunks):
        out += qstring(elapsed(i * 47, digits)) + struct.pack(">I", len(chunk)) + chunk
    return out


def split(stream, sizes):
    chunks, pos, i = [], 0, 0
    while pos < len(stream):
        n = sizes[i % len(sizes)]
        chunks.append(stream[pos:pos + n])
        pos += n
        i += 1
    return chunks


def write(target, name, data):
    os.makedirs(os.path.join(HERE, target), exist_ok=True)
    with open(os.path.join(HERE, target, name), "wb") as f:
        f.write(data)


def main():
    prefix = bytes([0xFF, 3, 5, 64, 1, 200, 7, 9, 2])  # the stream fuzzer's option and chunk bytes
    write("stream_parser", "frames", prefix + STREAM)
    write("stream_parser", "ping1d_common", prefix + PING1D + COMMON + frame(2903, b""))
    damaged = bytearray(STREAM)
    damaged[len(INFO) + 20] ^= 0x55
    write("stream_parser", "checksum_failure", prefix + bytes(damaged))
    write("stream_parser", "garbage_false_start", prefix + b"\x00B\x11BR\xff\xff" + INFO + frame(3, b"BR\x05\x00xyz") +
          b"junkBR" + INFO)
    write("stream_parser", "truncated_tail", prefix + STREAM[:-30])

    write("log_reader", "one_frame_per_record", log([INFO, device_data(100, 30), device_data(101, 30)]))
    write("log_reader", "spanning_records", log(split(STREAM + PING1D, [7, 100, 1, 33])))
    write("log_reader", "persian_times", log([INFO, COMMON], digits="۰۱۲۳۴۵۶۷۸۹"))
    write("log_reader", "arabic_headerless", log([INFO, device_data(5, 10)], with_header=False,
                                                  digits="٠١٢٣٤٥٦٧٨٩"))
    write("log_reader", "truncated_record", log([INFO, device_data(7, 50)])[:-20])
    bad = bytearray(log([INFO, INFO, INFO]))
    bad[len(header()) + 32 + len(INFO)] = 0x7F  # a garbage time length in the second record
    write("log_reader", "bad_time_length", bytes(bad))

    # text_readers: the first byte picks the reader (0 config, 1 session.toml, 2 station table, 3 labels).
    write("text_readers", "config", b"\x00[ranges]\ndetector = \"first_return\"\n[track]\nmin_points = 4\n"
          b"[inspect.defects]\nseverity_limits_pct = [5.0, 10.0, 20.0, 30.0]\n")
    write("text_readers", "session", b"\x01[session]\nformat_version = 1\nnominal_diameter_m = 0.46\n"
          b"[session.files]\nping360 = \"ping360.bin\"\n[session.clock]\nstart_unix_s = 1.5\n")
    write("text_readers", "stations", b"\x02\xef\xbb\xbft_s,distance_m,note\n# comment\n0,0,a\n1.5,0.2,\"b,c\"\n3,0.4,\n")
    write("text_readers", "labels", b"\x03log,ping_index,time_s,angle_grad,range_m,labeler\n"
          b"a.bin,0,0.1,10,0.23,me\na.bin,1,0.2,20,,me\n")


if __name__ == "__main__":
    main()
