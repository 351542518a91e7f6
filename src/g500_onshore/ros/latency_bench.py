"""ROS end-to-end latency of the onshore bridge, for ``make bench`` (SPEC section 8, issue 8).

:func:`measure` starts, in subprocesses that it always stops again (by PID / own process
group, also on error):

1. ``roscore`` on a free port of 127.0.0.1 (its own ``ROS_HOME`` in a temporary folder);
2. the real onshore bridge, ``roslaunch launch_xml/onshore.launch autostart:=true
   output_mode:=setpoints thruster_check_required:=false navigation_publishers:=[/latency_bench_client]``
   (default harbour mission, wall clock: no ``/use_sim_time``, no state file; the article's
   output, no pre-dive check with no vehicle in the water, the client as the navigator);
3. an *echo* node (``python -m g500_onshore.ros.latency_bench echo``): a second subscriber of
   the navigation topic (tcp_nodelay) that republishes, for every NavSts, its stamp and the
   wall time its callback started;
4. the *client* (``... latency_bench client``): a rospy publisher of real ``cola2_msgs/NavSts``
   (the classes of :func:`g500_onshore.interfaces.rospy_class`, tcp_nodelay; a vehicle moving
   at 0.3 m/s with centimetre noise, so the bridge accepts every fix) at a random phase around
   20 Hz, as an unsynchronised COLA2 navigator, and a subscriber of the bridge's
   ``cola2_msgs/Setpoints`` (tcp_nodelay). It writes what it measured as JSON.

The client runs in its own process, not in ``make bench``'s: ``rospy.init_node`` can run only
once per process and takes over its signal handlers.

Every time is the wall clock (``time.time``, which is also ``rospy.get_time`` without
``/use_sim_time``) of one host, so times taken in different processes compare directly.
For each NavSts published at ``tp`` (its ``header.stamp``):

* ``ta``: its arrival in the echo node's callback (stand-in for the bridge's own callback,
  which the bridge does not expose; same transport: same publisher, TCPROS loopback,
  tcp_nodelay, separate Python process);
* the cycle that used it: the first Setpoints whose ``header.stamp`` (the bridge stamps
  setpoints with the ROS time its cycle ran at) is later than ``ta``; received at ``tr``.

Figures: (a) end-to-end ``tr - tp`` (median, p99): transport + waiting for the next tick
of the 10 Hz grid (uniform 0-100 ms, the dominant term: a cycle-driven bridge, not an
event-driven one) + cycle + publish + transport back; (b) the bridge's processing
``tr - stamp`` (cycle step + conversions + publish + TCPROS back to a subscriber) and the
control thread's wake-up lateness ``stamp - tick`` (ticks are multiples of 0.1 s); (c) the
transport ``ta - tp``; plus the cycle time the running node reports on ``/diagnostics``.
Their bars and figures are in :mod:`g500_onshore.bench.latency` (``make bench``).
"""
from __future__ import annotations

import argparse
import bisect
import json
import math
import random
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from .processes import PACKAGE_ROOT, free_port, ros_env, stop_group

__all__ = ["measure", "analyse", "main"]

ROOT = PACKAGE_ROOT
ONSHORE_LAUNCH = ROOT / "launch_xml" / "onshore.launch"
#: the client's node name: the navigator whose NavSts the bridge fuses (``navigation_publishers``)
CLIENT_NODE = "latency_bench_client"
ECHO_TOPIC = "/latency_bench/navigation_echo"
NAV_TOPIC = "/girona500/navigator/navigation"
SP_TOPIC = "/girona500/controller/thruster_setpoints"

DEFAULT_DURATION = 20.0       # [s] of measurement (about 400 NavSts)
DEFAULT_WARMUP = 2.0          # [s] published before measuring (connections, EKF start)


# --------------------------------------------------------------------------- processes
class _Procs:
    """Subprocesses started here, each in its own session; stopped in reverse order."""

    def __init__(self, folder: Path, env: dict[str, str]) -> None:
        self.folder, self.env = folder, env
        self.procs: list[tuple[str, subprocess.Popen, Any]] = []

    def start(self, name: str, cmd: list[str]) -> subprocess.Popen:
        log = open(self.folder / f"{name}.log", "w", encoding="utf-8")  # noqa: SIM115 - closed in stop()
        p = subprocess.Popen(cmd, cwd=str(ROOT), env=self.env, stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True)
        self.procs.append((name, p, log))
        return p

    def tail(self, name: str, lines: int = 15) -> str:
        f = self.folder / f"{name}.log"
        try:
            return "\n".join(f.read_text(errors="replace").splitlines()[-lines:])
        except OSError:
            return ""

    def stop_all(self) -> None:
        for _, p, log in reversed(self.procs):
            stop_group(p)
            log.close()
        self.procs.clear()


def _wait_master(uri: str, proc: subprocess.Popen, timeout: float) -> None:
    import xmlrpc.client

    end = time.monotonic() + timeout
    host, port = uri.split("//")[1].rstrip("/").split(":")
    while time.monotonic() < end:
        if proc.poll() is not None:
            raise RuntimeError(f"roscore exited with {proc.returncode}")
        try:
            with socket.create_connection((host, int(port)), timeout=0.5):
                pass
            code, _, _ = xmlrpc.client.ServerProxy(uri).getPid("/latency_bench")
            if code == 1:
                return
        except OSError:
            pass
        time.sleep(0.1)
    raise RuntimeError(f"roscore at {uri} not up within {timeout:g} s")


# --------------------------------------------------------------------------- statistics
def _pct(values: list[float], q: float) -> float:
    """Percentile q (0-100) by linear interpolation; NaN for no values."""
    if not values:
        return math.nan
    v = sorted(values)
    k = (len(v) - 1) * q / 100.0
    i = int(math.floor(k))
    j = min(i + 1, len(v) - 1)
    return v[i] + (v[j] - v[i]) * (k - i)


def analyse(navs: list[tuple[float, float]], echoes: dict[float, float],
            setpoints: list[tuple[float, float]], period: float) -> dict[str, Any]:
    """The figures from raw times [s].

    ``navs``: (publish time tp, key) per NavSts (key = its header.stamp in seconds);
    ``echoes``: key -> arrival time in the echo callback; ``setpoints``: (header.stamp,
    receive time) per Setpoints message. All on one wall clock.
    """
    sps = sorted(setpoints)
    stamps = [s for s, _ in sps]
    transport = [echoes[k] - tp for tp, k in navs if k in echoes]
    c_med = _pct(transport, 50.0) if transport else 0.0
    e2e, wait, proc_ms = [], [], []
    for tp, k in navs:
        ta = echoes.get(k, tp + c_med)
        i = bisect.bisect_right(stamps, ta)
        if i >= len(sps):
            continue
        s, tr = sps[i]
        if s - ta > 2.0 * period:     # a gap in the setpoint stream: not "the next cycle"
            continue
        e2e.append(tr - tp)
        wait.append(s - ta)
    for s, tr in sps:
        proc_ms.append(tr - s)
    late = [s - math.floor(s / period + 1e-9) * period for s in stamps]
    ms = lambda xs: [1e3 * x for x in xs]  # noqa: E731
    out: dict[str, Any] = {"navs": len(navs), "echoed": len(transport), "matched": len(e2e),
                           "setpoints": len(sps), "period": period}
    for name, xs in (("e2e", e2e), ("wait", wait), ("processing", proc_ms), ("lateness", late),
                     ("transport", transport)):
        x = ms(xs)
        out[name] = {"median": _pct(x, 50.0), "p99": _pct(x, 99.0), "max": max(x) if x else math.nan,
                     "n": len(x)}
    return out


# --------------------------------------------------------------------------- the run
def measure(duration: float = DEFAULT_DURATION, warmup: float = DEFAULT_WARMUP,
            start_timeout: float = 15.0) -> dict[str, Any]:
    """Run the graph, return the client's figures (see :func:`analyse`) plus ``wall_time``."""
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="g500_latency_") as tmp:
        folder = Path(tmp)
        (folder / "log").mkdir()
        port = free_port()
        env = ros_env(folder, f"http://127.0.0.1:{port}", "127.0.0.1")
        procs = _Procs(folder, env)
        result_file = folder / "result.json"
        try:
            core = procs.start("roscore", ["roscore", "-p", str(port)])
            _wait_master(env["ROS_MASTER_URI"], core, start_timeout)
            # the article's mode (NavSts -> the setpoints it causes), no pre-dive check: there
            # is no vehicle in the water here (onshore.launch defaults to a real vehicle's)
            procs.start("bridge", ["roslaunch", "--wait", str(ONSHORE_LAUNCH), "autostart:=true",
                                   "state_file:=", "restore_state:=false", "output_mode:=setpoints",
                                   "thruster_check_required:=false", f"navigation_publishers:=[/{CLIENT_NODE}]"])
            procs.start("echo", [sys.executable, "-m", "g500_onshore.ros.latency_bench", "echo"])
            client = procs.start("client", [sys.executable, "-m", "g500_onshore.ros.latency_bench", "client",
                                            "--duration", str(duration), "--warmup", str(warmup),
                                            "--start-timeout", str(start_timeout), "--out", str(result_file)])
            limit = start_timeout + warmup + duration + 10.0
            try:
                client.wait(timeout=limit)
            except subprocess.TimeoutExpired:
                raise RuntimeError(f"latency client did not finish within {limit:g} s; client log:\n"
                                   f"{procs.tail('client')}\nbridge log:\n{procs.tail('bridge')}") from None
            if client.returncode != 0 or not result_file.is_file():
                raise RuntimeError(f"latency client failed (exit {client.returncode}):\n{procs.tail('client')}\n"
                                   f"bridge log:\n{procs.tail('bridge')}")
            res = json.loads(result_file.read_text())
            if not res.get("matched"):
                raise RuntimeError(f"no setpoints matched a navigation message ({res.get('setpoints', 0)} setpoints "
                                   f"received): the bridge did not drive; bridge log:\n{procs.tail('bridge')}")
        finally:
            procs.stop_all()
    res["wall_time"] = time.monotonic() - t0
    return res


# --------------------------------------------------------------------------- the nodes
def _echo() -> int:
    import rospy
    from std_msgs.msg import Float64MultiArray

    from ..interfaces import rospy_class

    rospy.init_node("latency_bench_echo")
    pub = rospy.Publisher(ECHO_TOPIC, Float64MultiArray, queue_size=50, tcp_nodelay=True)

    def cb(msg: Any) -> None:
        t = time.time()
        pub.publish(Float64MultiArray(data=[float(msg.header.stamp.secs), float(msg.header.stamp.nsecs), t]))

    rospy.Subscriber(NAV_TOPIC, rospy_class("NavSts"), cb, queue_size=50, tcp_nodelay=True)
    rospy.spin()
    return 0


def _client(duration: float, warmup: float, start_timeout: float, out: str, seed: int = 1) -> int:
    import threading

    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import Float64MultiArray

    from ..interfaces import rospy_class
    from ..records import NavSample
    from .convert import sample_to_navsts, to_sec

    rospy.init_node(CLIENT_NODE, disable_signals=True)
    lock = threading.Lock()
    setpoints: list[tuple[float, float]] = []
    echoes: dict[float, float] = {}
    cycle_p99: list[float] = []
    rejected: dict[str, float] = {}

    def on_sp(msg: Any) -> None:
        t = time.time()
        with lock:
            setpoints.append((to_sec(msg.header.stamp), t))

    def on_echo(msg: Any) -> None:
        secs, nsecs, t = msg.data
        with lock:
            echoes[round(secs + 1e-9 * nsecs, 9)] = t

    def on_diag(msg: Any) -> None:
        for st in msg.status:
            if st.name == "g500_onshore: bridge node":
                for kv in st.values:
                    if kv.key == "cycle_ms_p99":
                        try:
                            cycle_p99.append(float(kv.value))
                        except ValueError:
                            pass
                    elif kv.key.startswith("navigation_rejected_"):
                        rejected[kv.key] = kv.value

    pub = rospy.Publisher(NAV_TOPIC, rospy_class("NavSts"), queue_size=20, tcp_nodelay=True)
    rospy.Subscriber(SP_TOPIC, rospy_class("Setpoints"), on_sp, queue_size=100, tcp_nodelay=True)
    rospy.Subscriber(ECHO_TOPIC, Float64MultiArray, on_echo, queue_size=100, tcp_nodelay=True)
    rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=10)
    rate_hz = float(rospy.get_param("/onshore/controller/rate_hz", 10.0))

    end = time.monotonic() + start_timeout
    while pub.get_num_connections() < 2 or not setpoints:      # the bridge and the echo node
        if time.monotonic() > end:
            sys.stderr.write(f"latency client: graph not connected within {start_timeout:g} s "
                             f"({pub.get_num_connections()} NavSts subscribers, {len(setpoints)} setpoints)\n")
            return 1
        time.sleep(0.05)

    rng = random.Random(seed)
    navs: list[tuple[float, float]] = []
    t_start = time.time()
    t_measure = t_start + warmup
    t_end = t_measure + duration
    speed = 0.3
    while True:
        tp = time.time()
        if tp >= t_end:
            break
        dt = tp - t_start
        smp = NavSample(stamp=tp, north=speed * dt + rng.gauss(0.0, 0.01), east=rng.gauss(0.0, 0.01),
                        depth=4.0 + rng.gauss(0.0, 0.005), yaw=rng.gauss(0.0, 0.002), u=speed,
                        latitude=41.777, longitude=3.033, origin_latitude=41.777, origin_longitude=3.033,
                        altitude=10.0, position_variance=(0.01, 0.01, 0.0025),
                        orientation_variance=(1e-4, 1e-4, 1e-4))
        msg = sample_to_navsts(smp)
        key = round(to_sec(msg.header.stamp), 9)
        tp = time.time()
        pub.publish(msg)
        if tp >= t_measure:
            navs.append((tp, key))
        time.sleep(rng.uniform(0.03, 0.07))       # ~20 Hz at a random phase to the bridge's ticks
    time.sleep(0.5)                                # the last echoes and setpoints
    with lock:
        res = analyse(navs, dict(echoes), [x for x in setpoints if x[0] >= t_measure - 0.2], 1.0 / rate_hz)
    res["node_cycle_ms_p99"] = cycle_p99[-1] if cycle_p99 else None
    res["navigation_rejected"] = rejected
    Path(out).write_text(json.dumps(res, default=str))
    rospy.signal_shutdown("done")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m g500_onshore.ros.latency_bench",
                                description="ROS end-to-end latency of the onshore bridge")
    sub = p.add_subparsers(dest="what", required=True)
    sub.add_parser("echo", help="(internal) echo the NavSts arrival times")
    c = sub.add_parser("client", help="(internal) publish NavSts, time the Setpoints")
    c.add_argument("--duration", type=float, default=DEFAULT_DURATION)
    c.add_argument("--warmup", type=float, default=DEFAULT_WARMUP)
    c.add_argument("--start-timeout", type=float, default=15.0)
    c.add_argument("--out", required=True)
    a = p.parse_args(argv)
    if a.what == "echo":
        return _echo()
    return _client(a.duration, a.warmup, a.start_timeout, a.out)


if __name__ == "__main__":
    sys.exit(main())
