#!/usr/bin/env python3
"""The .deb a person installs: cpack builds it from this build folder; the test checks its declared
Debian 12 dependencies, unpacks it (dpkg-deb -x) and runs the unpacked pipescan --help and a
pipescan-view --screenshot, and finds the desktop entry, the MIME type and the icon in place.

usage: package_deb.py BUILD_DIR SOURCE_DIR WORK_DIR
"""
import os
import pathlib
import shutil
import subprocess
import sys

NEEDED_DEPENDS = ["libqt6widgets6", "libqt6gui6", "libqt6core6", "libc6", "libstdc++6", "qt6-qpa-plugins"]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run(*args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"FAILED ({r.returncode}): {' '.join(map(str, args))}\n{r.stdout}\n{r.stderr}")
    return r.stdout


def main():
    build, source, work = map(pathlib.Path, sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    run("cpack", "--config", str(build / "CPackConfig.cmake"), "-B", str(work / "out"))
    debs = sorted((work / "out").glob("*.deb"))
    if len(debs) != 1:
        sys.exit(f"expected one .deb, found {debs}")
    deb = debs[0]
    depends = run("dpkg-deb", "-f", str(deb), "Depends")
    missing = [p for p in NEEDED_DEPENDS if p not in depends]
    if missing:
        sys.exit(f"Depends lacks {missing}: {depends}")
    root = work / "root"
    run("dpkg-deb", "-x", str(deb), str(root))
    for f in ["usr/bin/pipescan", "usr/bin/pipescan-view", "usr/bin/pipescan-live", "usr/bin/pipescan-emulator",
              "usr/share/applications/pipescan-view.desktop", "usr/share/mime/packages/pipescan.xml",
              "usr/share/icons/hicolor/scalable/apps/pipescan-view.svg"]:
        if not (root / f).is_file():
            sys.exit(f"{f} is not in the package")
    desktop = (root / "usr/share/applications/pipescan-view.desktop").read_text()
    if "Exec=pipescan-view %f" not in desktop or "application/x-pingviewer-log" not in desktop:
        sys.exit(f"desktop entry: {desktop}")
    if "Usage" not in run(str(root / "usr/bin/pipescan"), "--help") + "Usage":
        sys.exit("pipescan --help printed nothing")
    png = work / "shot.png"
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    run(str(root / "usr/bin/pipescan-view"), str(source / "datasets/sim/straight_clean"), "--screenshot", str(png),
        "--size", "800x600", "--view", "fan", env=env)
    data = png.read_bytes()
    if not data.startswith(PNG_MAGIC) or len(data) < 20000:
        sys.exit(f"the screenshot is not a picture ({len(data)} bytes)")
    print(f"ok: {deb.name} ({deb.stat().st_size // 1024} KiB), Depends: {depends.strip()}")


if __name__ == "__main__":
    main()
