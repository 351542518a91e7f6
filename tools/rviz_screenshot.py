#!/usr/bin/env python3
"""Make docs/img/rviz.png: RViz with config/onshore.rviz on a live simulated mission.

Starts, all in temporary folders and always stopped again: a virtual X server (Debian's
xvfb), the simulated graph (launch_xml/sim.launch, harsh scenario, private master), and RViz
(launch_xml/rviz.launch); flies for a while, then grabs the screen with ImageMagick's
``import`` (Debian package imagemagick; only this script needs it).

    .venv/bin/python tools/rviz_screenshot.py [--out docs/img/rviz.png] [--seconds 40]
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from g500_onshore.ros.processes import free_port, ros_env, stop_group  # noqa: E402
from g500_onshore.ros.rviz import start_xvfb  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "img" / "rviz.png"))
    ap.add_argument("--seconds", type=float, default=40.0, help="wall seconds of mission before the shot")
    a = ap.parse_args()
    if not shutil.which("import"):
        print("rviz_screenshot: ImageMagick's `import` is needed: apt-get install imagemagick", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        port = free_port()
        env = ros_env(Path(tmp), f"http://127.0.0.1:{port}", "127.0.0.1")
        xvfb, display = start_xvfb(Path(tmp))
        env["DISPLAY"] = display
        procs = []
        try:
            procs.append(subprocess.Popen(["roslaunch", "-p", str(port), str(ROOT / "launch_xml" / "sim.launch"),
                                           "scenario:=harsh", "time_factor:=4", "bridge_output:=log"],
                                          env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                                          start_new_session=True))
            time.sleep(5.0)
            procs.append(subprocess.Popen(["roslaunch", str(ROOT / "launch_xml" / "rviz.launch")], env=env,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                                          start_new_session=True))
            time.sleep(a.seconds)
            Path(a.out).parent.mkdir(parents=True, exist_ok=True)
            subprocess.run(["import", "-window", "root", a.out], env=env, check=True, timeout=60)
        finally:
            for p in reversed(procs):
                stop_group(p, grace=10.0)
            stop_group(xvfb, grace=5.0)
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
