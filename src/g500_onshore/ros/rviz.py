"""Running RViz with the shipped configuration: a virtual X server for headless machines
(tests, the README's screenshot) and the list of topics a config names.

No rospy here.
"""
from __future__ import annotations

import os
import subprocess
import time
from pathlib import Path
from typing import Any

import yaml

from .processes import PACKAGE_ROOT

__all__ = ["RVIZ_CONFIG", "config_topics", "start_xvfb"]

RVIZ_CONFIG = PACKAGE_ROOT / "config" / "onshore.rviz"


def config_topics(path: str | Path = RVIZ_CONFIG) -> list[str]:
    """Every topic an RViz config subscribes (``Topic`` / ``Marker Topic`` keys, any depth)."""
    data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    found: list[str] = []

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                if k in ("Topic", "Marker Topic") and isinstance(v, str):
                    found.append(v)
                else:
                    walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(data)
    return found


def start_xvfb(tmp: Path, size: str = "1280x800x24", timeout: float = 10.0) -> tuple[subprocess.Popen, str]:
    """Start Debian's Xvfb on a free display; returns (process, ":N"). Raises RuntimeError if it
    does not come up (``-displayfd`` tells the display it took)."""
    r, w = os.pipe()
    p = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", size, "-nolisten", "tcp"],
                         pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=open(Path(tmp) / "xvfb.log", "w"),
                         start_new_session=True)
    os.close(w)
    deadline = time.monotonic() + timeout
    buf = b""
    os.set_blocking(r, False)
    while time.monotonic() < deadline and p.poll() is None:
        try:
            chunk = os.read(r, 64)
        except BlockingIOError:
            chunk = b""
        buf += chunk
        if buf.endswith(b"\n"):
            break
        time.sleep(0.05)
    os.close(r)
    if not buf.strip().isdigit():
        p.kill()
        raise RuntimeError(f"Xvfb did not start (see {Path(tmp) / 'xvfb.log'})")
    return p, ":" + buf.decode().strip()
