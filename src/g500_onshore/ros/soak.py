"""``make soak``: a long survey through ROS in lockstep, as fast as the machine allows (issue 21).

Writes a large coverage mission (default: 19 lanes of 240 m, 10 m apart, over 180 m sideways:
about 4 500 m of path, some 2.2 hours of simulated time), flies it with
``launch_xml/demo.launch`` (simulated Girona500, WiFi link emulator, bridge, ``rosbag
record``) on a private master with ``time_factor`` as high as asked (lockstep slows it to what
the graph keeps up with), and samples meanwhile: the bridge's resident memory (``VmRSS`` of
its process), its ``cycle_ms_p99`` and navigation rejections on ``/diagnostics``, the track's
points and the markers, and beside them the cycle p99 of a peer process
(:mod:`g500_onshore.bench.soak_reference`: the machine's own drift, divided out of the bar). Prints the figures of :mod:`g500_onshore.bench.soak` against their
bars and writes them to ``<out>/soak.json``; exit status 0 when every bar holds.

    g500 soak [--out DIR] [--lanes-length 240] [--width -180] [--scenario harsh] [--time-factor 200]

(``cli/soak.py`` parses the options; :func:`run_soak` runs it.)
"""
from __future__ import annotations

import io
import json
import math
import os
import re
import subprocess
import sys
import threading
import time
import xmlrpc.client
from datetime import datetime
from pathlib import Path
from typing import Any

import yaml

from ..bench.soak import SoakSamples, soak_figures
from ..params import load_topics
from .processes import PACKAGE_ROOT, free_port, ros_env, stop_group

__all__ = ["run_soak"]

LAUNCH = PACKAGE_ROOT / "launch_xml" / "demo.launch"   # the package's, whatever G500_CONFIG_DIR says
#: wall seconds for roslaunch's master to come up
MASTER_TIMEOUT = 30.0


def _rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return math.nan


def _size(msg: Any) -> int:
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.tell()


def _bridge_pid() -> int | None:
    import rosgraph

    try:
        uri = rosgraph.Master("/g500_soak").lookupNode("/onshore")
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/g500_soak")
        return int(pid) if code == 1 else None
    except Exception:  # noqa: BLE001 - not up yet
        return None


class _Collector:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.s = SoakSamples()
        self.t = 0.0
        self.phase = ""
        self.rejected: dict[str, float] = {}

    def on_progress(self, msg: Any) -> None:
        p = json.loads(msg.data)
        with self.lock:
            self.t = float(p.get("t") or 0.0)
            start = p.get("mission_start")
            if isinstance(start, (int, float)) and not math.isfinite(self.s.t_start):
                self.s.t_start = float(start)
            self.phase = p.get("phase", "")
            if self.phase == "done" and not self.s.completed:
                self.s.completed, self.s.t_end = True, self.t

    def on_diag(self, msg: Any) -> None:
        for st in msg.status:
            if st.name != "g500_onshore: bridge node":
                continue
            values = {kv.key: kv.value for kv in st.values}
            t = msg.header.stamp.to_sec()
            with self.lock:
                try:
                    self.s.p99.append((t, float(values.get("cycle_ms_p99", "nan"))))
                    self.s.cpu_p99.append((t, float(values.get("cycle_cpu_ms_p99", "nan"))))
                except ValueError:
                    pass
                for k, v in values.items():
                    if k.startswith("navigation_rejected_") and ("stale" in k or "future" in k):
                        self.rejected[k] = float(v)

    def on_track(self, msg: Any) -> None:
        with self.lock:
            self.s.track_points.append((msg.header.stamp.to_sec(), len(msg.poses)))
            self.s.track_bytes = _size(msg)

    def on_markers(self, msg: Any) -> None:
        with self.lock:
            self.s.markers, self.s.marker_bytes = len(msg.markers), _size(msg)

    def read_reference(self, stream: Any) -> None:
        """The peer's p99 lines (:mod:`g500_onshore.bench.soak_reference`), each filed under the
        mission's simulated time when it arrives (until the stream ends)."""
        for line in stream:
            try:
                v = float(line)
            except ValueError:
                continue
            with self.lock:
                if self.t > 0.0 and math.isfinite(v):
                    self.s.reference_p99.append((self.t, v))


def soak_mission(lanes_length: float, width: float) -> dict[str, Any]:
    """The soak's survey as a mission mapping: lanes of ``lanes_length`` [m] northwards over the
    signed ``width`` [m], R_AUV 5 m, 4 m deep."""
    return {"coverage": {"corner1": [0.0, 0.0], "corner2": [float(lanes_length), 0.0], "width": float(width),
                         "radius": 5.0, "depth": 4.0},
            "acceptance_radius": 1.0, "yaw_tolerance_deg": 1.0}


def _failed(why: str, run_dir: Path) -> int:
    """Say why the soak could not start, with the end of roslaunch's log; exit status 2."""
    log = run_dir / "roslaunch.log"
    try:
        tail = [re.sub(r"\x1b\[[0-9;]*m", "", line)     # roslaunch's colours
                for line in log.read_text(errors="replace").strip().splitlines()[-8:]]
    except OSError:
        tail = []
    print(f"g500 soak: error: {why} (see {log})" + "".join(f"\n  {line}" for line in tail), file=sys.stderr)
    return 2


def run_soak(out: str | None = None, lanes_length: float = 240.0, width: float = -180.0, scenario: str = "harsh",
             time_factor: float = 200.0, wall_timeout: float = 3 * 3600.0) -> int:
    """Fly the soak; print and write its figures; 0 when every bar holds."""
    from types import SimpleNamespace

    a = SimpleNamespace(out=out, lanes_length=lanes_length, width=width, scenario=scenario,
                        time_factor=time_factor, wall_timeout=wall_timeout)
    run_dir = Path(a.out) if a.out else Path("runs") / datetime.now().strftime("soak-%Y%m%d-%H%M%S")
    run_dir.mkdir(parents=True, exist_ok=True)
    mission_file = (run_dir / "soak_mission.yaml").resolve()
    mission = soak_mission(a.lanes_length, a.width)
    mission_file.write_text(yaml.safe_dump(mission))
    bag = (run_dir / "soak.bag").resolve()
    port = free_port()
    env = ros_env((run_dir / "ros_home").resolve(), f"http://127.0.0.1:{port}", "127.0.0.1")
    cmd = ["roslaunch", "-p", str(port), str(LAUNCH), f"bag:={bag}", f"scenario:={a.scenario}",
           f"time_factor:={a.time_factor}", f"mission:={mission_file}", "max_mission_time:=0"]
    log = open(run_dir / "roslaunch.log", "w")
    print(f"make soak: {a.scenario}, lanes {a.lanes_length:g} m over {abs(a.width):g} m, up to "
          f"{a.time_factor:g}x in lockstep; run folder {run_dir}", flush=True)
    proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME"):
        os.environ[k] = env[k]
    os.environ.pop("ROS_HOSTNAME", None)
    c = _Collector()
    # the peer beside the bridge: its cycle p99 divides the machine's drift out of the bar
    ref = subprocess.Popen([sys.executable, "-m", "g500_onshore.bench.soak_reference"], stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, text=True, start_new_session=True)
    threading.Thread(target=c.read_reference, args=(ref.stdout,), name="soak_reference", daemon=True).start()
    w0 = time.monotonic()
    try:
        import rosgraph
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Path as PathMsg
        from std_msgs.msg import String
        from visualization_msgs.msg import MarkerArray

        while not rosgraph.is_master_online() and proc.poll() is None and time.monotonic() - w0 < MASTER_TIMEOUT:
            time.sleep(0.2)
        if proc.poll() is not None:      # roslaunch refused the launch: init_node would wait forever
            return _failed(f"roslaunch exited with status {proc.returncode} before the mission started", run_dir)
        if not rosgraph.is_master_online():
            return _failed(f"the ROS master did not come up within {MASTER_TIMEOUT:.0f} s", run_dir)
        rospy.init_node("g500_soak", disable_signals=True)
        topics = load_topics()
        rospy.Subscriber(topics.mission_progress, String, c.on_progress, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, c.on_diag, queue_size=100)
        rospy.Subscriber(topics.track, PathMsg, c.on_track, queue_size=5)
        rospy.Subscriber(topics.markers, MarkerArray, c.on_markers, queue_size=5)
        pid, last_print = None, -math.inf
        while proc.poll() is None and time.monotonic() - w0 < a.wall_timeout:
            time.sleep(1.0)
            pid = pid or _bridge_pid()
            if pid is None:
                continue
            rss = _rss_mb(pid)
            with c.lock:
                t = c.t
                if math.isfinite(rss) and t > 0.0:
                    c.s.rss.append((t, rss))
            now_w = time.monotonic()
            if now_w - last_print >= 30.0:
                last_print = now_w
                print(f"  wall {now_w - w0:6.0f} s  simulated {t:7.0f} s (x{t / max(1e-9, now_w - w0):.0f})  "
                      f"bridge RSS {rss:.1f} MB  {c.phase}", flush=True)
    finally:
        stop_group(ref, grace=5.0)
        if proc.poll() is None:
            stop_group(proc, grace=30.0)
        log.close()
    wall = time.monotonic() - w0
    s = c.s
    if not math.isfinite(s.t_end):
        s.t_end = c.t
    s.bag_bytes = bag.stat().st_size if bag.exists() else 0
    s.rejected_stale_future = int(sum(c.rejected.values()))
    figs = soak_figures(s)
    print(f"\nmake soak: {(s.t_end - s.t_start) / 3600.0:.2f} simulated hours in {wall / 60.0:.1f} min wall "
          f"(x{(s.t_end - s.t_start) / wall:.0f}); mission {'completed' if s.completed else 'NOT completed'}")
    for f in figs:
        mark = "" if f.holds is None else ("  ok" if f.holds else "  NOT MET")
        bar = f" (bar {f.bar})" if f.bar else ""
        print(f"  {f.name}: {f.value:.4g} {f.unit}{bar}{mark}" + (f"  [{f.note}]" if f.note else ""))
    (run_dir / "soak.json").write_text(json.dumps({"figures": [f.as_dict() for f in figs], "wall_s": wall,
                                                   "rss": s.rss, "p99": s.p99, "cpu_p99": s.cpu_p99,
                                                   "reference_p99": s.reference_p99}, default=str) + "\n")
    return 0 if all(f.holds is not False for f in figs) else 1

