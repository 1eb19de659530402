#!/usr/bin/env python3
"""Drives pipescan-emulator's Ping1D and Ping360 with Blue Robotics' own client (brping 0.2.3), as a
user's script would: initialize(), every getter and every setter of both classes, over UDP.

brping mixes the S500's definitions into the Ping1D's (ids 1200, 1203, 1204, 1206, 1207, 1211, 1213
share numbers), so a few of its Ping1D calls fail against any Ping1D, the real one included: for those
the emulator's reply is read with the Ping1D's own layout from a raw socket instead, and the set is
checked by reading it back. Usage: brping_conformance.py EMULATOR (brping on PYTHONPATH).
"""
import re
import signal
import socket
import struct
import subprocess
import sys
import time

from brping import Ping1D, Ping360

# Ping1D reply layouts (ping-protocol's ping1d.json): the reference the brping collisions hide.
PING1D_LAYOUT = {1200: "<BBHH", 1203: "<I", 1204: "<II", 1206: "<H", 1207: "<I", 1213: "<H"}


def frame(msg_id, payload=b""):
    head = b"BR" + struct.pack("<HHBB", len(payload), msg_id, 0, 0) + payload
    return head + struct.pack("<H", sum(head) & 0xFFFF)


def raw_request(port, msg_id, timeout_s=1.0):
    """A legacy request (an empty message of the wanted id) and the reply's fields, decoded here."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(timeout_s)
        s.sendto(frame(msg_id), ("127.0.0.1", port))
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            data = s.recv(65536)
            if len(data) >= 10 and data[:2] == b"BR":
                n, got = struct.unpack("<HH", data[2:6])
                assert sum(data[:8 + n]) & 0xFFFF == struct.unpack("<H", data[8 + n:10 + n])[0], "bad checksum"
                if got == msg_id:
                    return struct.unpack(PING1D_LAYOUT[msg_id], data[8:8 + n])
    raise AssertionError(f"no reply to a legacy request for {msg_id}")


def check(condition, what):
    if not condition:
        raise AssertionError(what)
    print(f"ok  {what}")


def ping1d(port):
    p = Ping1D()
    p.connect_udp("127.0.0.1", port)
    check(p.initialize(), "Ping1D.initialize()")
    info = p.get_device_information()
    check(info and info["device_type"] == 1, f"get_device_information {info}")
    check(p.get_protocol_version() is not None, "get_protocol_version")
    general = p.get_general_info()
    check(general and general["firmware_version_major"] == 3, f"get_general_info {general}")
    check(p.get_firmware_version() is not None, "get_firmware_version")
    for getter in ("get_device_id", "get_voltage_5", "get_mode_auto", "get_ping_interval", "get_gain_setting",
                   "get_transmit_duration", "get_pcb_temperature", "get_ping_enable", "get_distance",
                   "get_profile"):
        check(getattr(p, getter)() is not None, getter)
    distance = p.get_distance()
    check(0 < distance["distance"] < 5000 and distance["confidence"] > 0, f"get_distance reads the pipe {distance}")
    check(p.get_distance_simple() is not None and p.get_range() is not None, "get_distance_simple, get_range")
    profile = p.get_profile()
    check(len(profile["profile_data"]) > 0, "get_profile carries its samples")
    # Setters whose read-back brping can verify.
    check(p.set_device_id(2) and p.get_device_id()["device_id"] == 2, "set_device_id(2)")
    check(p.set_device_id(1), "set_device_id(1)")
    check(p.set_mode_auto(0) and p.get_mode_auto()["mode_auto"] == 0, "set_mode_auto(0)")
    check(p.set_mode_auto(1), "set_mode_auto(1)")
    check(p.set_ping_enable(0) and p.get_ping_enable()["ping_enabled"] == 0, "set_ping_enable(0)")
    check(p.set_ping_enable(1), "set_ping_enable(1)")
    # Setters brping cannot verify (S500 names): applied, as a read-back with the Ping1D layout shows.
    p.set_ping_interval(150, verify=False)
    check(p.get_general_info()["ping_interval"] == 150, "set_ping_interval(150) applied")
    p.set_gain_setting(3, verify=False)
    check(p.get_general_info()["gain_setting"] == 3, "set_gain_setting(3) applied")
    p.set_range(100, 4000, verify=False)
    check(raw_request(port, 1204) == (100, 4000), "set_range(100, 4000) applied")
    p.set_speed_of_sound(1450000, verify=False)
    check(raw_request(port, 1203) == (1450000,), "set_speed_of_sound(1450000) applied")
    check(raw_request(port, 1200)[0] == 1, "firmware_version as the Ping1D lays it out")
    check(0 < raw_request(port, 1213)[0] < 10000, "processor_temperature in cdegC")
    check(not p.set_oss_profile_configuration(100, 0, 0), "set_oss_profile_configuration: NACKed (Ping2 only)")


def ping360(port):
    p = Ping360()
    p.connect_udp("127.0.0.1", port)
    check(p.initialize(), "Ping360.initialize() on a fresh device")
    info = p.get_device_information()
    check(info["device_type"] == 2 and info["device_revision"] == 67, f"get_device_information {info}")
    check(p.get_device_data() is not None, "get_device_data before any ping")
    for setter, value in (("set_gain_setting", 1), ("set_transmit_duration", 20), ("set_sample_period", 88),
                          ("set_transmit_frequency", 750), ("set_number_of_samples", 600), ("set_mode", 1),
                          ("set_angle", 100)):
        check(getattr(p, setter)(value) is not None, f"{setter}({value})")
    data = p.transmitAngle(200)
    check(data and data.angle == 200 and len(data.data) == 600 and data.gain_setting == 1,
          f"transmitAngle(200): {len(data.data) if data else None} samples")
    check(p.transmit() is not None, "transmit()")
    p.control_auto_transmit(1, 1, 20, 88, 750, 200, 0, 399, 10, 0)
    got = p.wait_message([2301], 4.0)
    check(got is not None and got.num_steps == 10, "control_auto_transmit streams auto_device_data")
    auto = p.get_auto_device_data()
    check(auto is not None and auto["number_of_samples"] == len(auto["data"]) == 200,
          "get_auto_device_data while auto-transmitting: its own samples")
    p.control_motor_off()
    check(p.wait_message([1], 1.0) is not None, "control_motor_off is acked")
    check(p.wait_message([2301], 0.5) is None, "and the sweep has stopped")
    last = p.get_device_data()  # the last asked ping's header with its own samples, not the sweep's
    check(last is not None and last["number_of_samples"] == len(last["data"]) == 600, "get_device_data after a sweep")
    p.control_reset(0, 0)
    check(p.wait_message([1], 1.0) is not None, "control_reset is acked")


def main():
    emulator = sys.argv[1]
    proc = subprocess.Popen([emulator, "--mavlink-port", "0", "--ping360-port", "0", "--ping1d-port", "0",
                             "--no-record", "--quiet"], stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stderr.readline()
        p360 = int(re.search(r"Ping360 on udp 127\.0\.0\.1:(\d+)", first).group(1))
        p1d = int(re.search(r"Ping1D on udp 127\.0\.0\.1:(\d+)", first).group(1))
        ping1d(p1d)
        ping360(p360)
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=20)
    print("brping drives the emulator's Ping1D and Ping360")


if __name__ == "__main__":
    main()
