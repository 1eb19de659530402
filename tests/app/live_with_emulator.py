#!/usr/bin/env python3
"""pipescan-emulator in one process, pipescan-live --arm in another, in real time on free ports.

The live module drives the vehicle for --max-time seconds and stops it; then its recorded session must
open in `pipescan info` and `pipescan report`, its controller.csv must show the run, and the emulator's
truth must show the vehicle armed, moved along the pipe and disarmed at the end. Then the operator's
other stops: SIGINT, and a stop file; each ends in a disarmed vehicle and exit status 0. Last, the
terminal: pipescan-live on a pseudo-terminal draws its status screen (links with rates, vehicle, centre,
watchdogs, keys) and takes p, r and s without Enter.
Usage: live_with_emulator.py EMULATOR LIVE PIPESCAN WORK_DIR
"""
import csv
import json
import os
import pty
import select
import re
import shutil
import signal
import subprocess
import sys
import time


def main():
    emulator, live, pipescan, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    emu_run, live_run = os.path.join(work, "emulator"), os.path.join(work, "live")
    emu = subprocess.Popen([emulator, "--mavlink-port", "0", "--ping360-port", "0", "--ping1d-port", "0",
                            "--record", emu_run, "--quiet"], stderr=subprocess.PIPE, text=True)
    ports = dict(re.findall(r"(MAVLink|Ping360|Ping1D) on udp (127\.0\.0\.1:\d+)", emu.stderr.readline()))
    try:
        out = subprocess.run([live, "--arm", "--max-time", "10", "--record", live_run,
                              "--mavlink", "udpout:" + ports["MAVLink"], "--ping360", "udpout:" + ports["Ping360"],
                              "--ping1d", "udpout:" + ports["Ping1D"]], capture_output=True, text=True, timeout=40)
    finally:
        emu.send_signal(signal.SIGINT)
        emu.wait(timeout=20)
    assert out.returncode == 0, f"pipescan-live exited {out.returncode}: {out.stderr[-2000:]}"
    assert "stopped (run time limit)" in out.stderr, out.stderr[-2000:]
    with open(os.path.join(live_run, "controller.csv")) as f:
        rows = list(csv.DictReader(f))
    running = [r for r in rows if r["state"] == "running"]
    assert len(running) > 100, f"{len(running)} running cycles"
    assert any(int(r["stick_x"]) > 0 for r in running), "never drove forward"
    with open(os.path.join(emu_run, "truth_pose.csv")) as f:
        truth = list(csv.DictReader(f))
    armed = [r for r in truth if r["armed"] == "1"]
    moved = float(armed[-1]["station_m"]) - float(armed[0]["station_m"])
    assert moved > 1.0, f"moved {moved:.2f} m while armed"
    assert truth[-1]["armed"] == "0", "still armed after the live module stopped"
    for command in (["info", live_run], ["report", live_run, "--out", os.path.join(work, "report")]):
        r = subprocess.run([pipescan] + command, capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, f"pipescan {command[0]}: {r.stderr[-2000:]}"
    assert os.path.getsize(os.path.join(work, "report", "live", "report.pdf")) > 10000
    # Stations from the run's own dead reckoning (holds at zero), marked an estimate, not a constant speed.
    with open(os.path.join(work, "report", "live", "summary.json")) as f:
        summary = json.load(f)
    assert "dead reckoning" in summary["settings"]["station_source"], summary["settings"]["station_source"]
    reckoned = float(rows[-1]["distance_m"])
    assert summary["length_m"] <= reckoned + 0.5, f"{summary['length_m']} m reported, {reckoned} m reckoned"
    assert abs(reckoned - moved) <= 0.15 * moved, f"dead reckoning {reckoned:.2f} m, moved {moved:.2f} m"
    print(f"live drove {moved:.2f} m in {len(running)} command cycles (dead reckoning {reckoned:.2f} m); "
          "the session reports")
    operator_stops(emulator, live, work)
    terminal_keys(emulator, live, work)


def operator_stops(emulator, live, work):
    for how in ("sigint", "stop_file"):
        emu_run, live_run = os.path.join(work, how + "_emulator"), os.path.join(work, how + "_live")
        stop_file = os.path.join(work, how + ".stop")
        emu = subprocess.Popen([emulator, "--mavlink-port", "0", "--ping360-port", "0", "--ping1d-port", "0",
                                "--record", emu_run, "--quiet"], stderr=subprocess.PIPE, text=True)
        ports = dict(re.findall(r"(MAVLink|Ping360|Ping1D) on udp (127\.0\.0\.1:\d+)", emu.stderr.readline()))
        try:
            proc = subprocess.Popen([live, "--arm", "--record", live_run, "--stop-file", stop_file,
                                     "--mavlink", "udpout:" + ports["MAVLink"], "--ping360", "udpout:" + ports["Ping360"],
                                     "--ping1d", "udpout:" + ports["Ping1D"]], stderr=subprocess.PIPE, text=True)
            time.sleep(4.0)
            if how == "sigint":
                proc.send_signal(signal.SIGINT)
            else:
                open(stop_file, "w").close()
            err = proc.communicate(timeout=10)[1]
            time.sleep(0.3)  # the emulator's last truth rows
        finally:
            emu.send_signal(signal.SIGINT)
            emu.wait(timeout=20)
        assert proc.returncode == 0, f"{how}: exit {proc.returncode}: {err[-1500:]}"
        assert "stopped (operator)" in err, f"{how}: {err[-1500:]}"
        with open(os.path.join(emu_run, "truth_pose.csv")) as f:
            truth = list(csv.DictReader(f))
        assert any(r["armed"] == "1" for r in truth), f"{how}: never armed"
        assert truth[-1]["armed"] == "0", f"{how}: still armed after the stop"


def read_for(fd, seconds, out):
    end = time.time() + seconds
    while time.time() < end:
        if select.select([fd], [], [], 0.05)[0]:
            try:
                out.append(os.read(fd, 65536))
            except OSError:  # the live module has gone: the pty is closed
                return


def terminal_keys(emulator, live, work):
    emu = subprocess.Popen([emulator, "--mavlink-port", "0", "--ping360-port", "0", "--ping1d-port", "0",
                            "--no-record", "--quiet"], stderr=subprocess.PIPE, text=True)
    ports = dict(re.findall(r"(MAVLink|Ping360|Ping1D) on udp (127\.0\.0\.1:\d+)", emu.stderr.readline()))
    master, slave = pty.openpty()
    try:
        proc = subprocess.Popen([live, "--arm", "--no-record", "--mavlink", "udpout:" + ports["MAVLink"],
                                 "--ping360", "udpout:" + ports["Ping360"], "--ping1d", "udpout:" + ports["Ping1D"]],
                                stdin=slave, stdout=slave, stderr=slave)
        os.close(slave)
        chunks = {}
        for key, wait in ((None, 4.0), (b"p", 1.0), (b"r", 1.0), (b"s", 2.0)):
            if key:
                os.write(master, key)
            got = []
            read_for(master, wait, got)
            chunks[key] = re.sub(r"\x1b\[[0-9]*[A-Za-z]", "", b"".join(got).decode(errors="replace"))
        proc.wait(timeout=10)
    finally:
        os.close(master)
        emu.send_signal(signal.SIGINT)
        emu.wait(timeout=20)
    assert proc.returncode == 0, f"terminal run: exit {proc.returncode}: {chunks}"
    screen = chunks[None]
    for wanted in ("running", "Ping360", "profiles/s", "readings/s", "telemetry/s", "ARMED", "centre",
                   "watchdog ok", "keys     s stop   p pause   r resume"):
        assert wanted in screen, f"the status screen lacks {wanted!r}: {screen[-1500:]}"
    rate = float(re.findall(r"([0-9.]+) profiles/s", screen)[-1])
    assert 8.0 < rate < 13.0, f"Ping360 at {rate} profiles/s"
    assert "paused" in chunks[b"p"], chunks[b"p"][-800:]
    assert "running" in chunks[b"r"], chunks[b"r"][-800:]
    assert "stopped (operator)" in chunks[b"s"], chunks[b"s"][-800:]
    print(f"terminal: status screen at {rate:.1f} profiles/s; p paused, r resumed, s stopped")


if __name__ == "__main__":
    main()
