"""Start-up of ``g500 simulate`` (issue 15): the whole process minus its own loop time,
against ``python -c "import numpy"`` in the same environment, measured in the same run; and
the onshore bridge's start-up: from starting the node executable (against a private
``roscore``) to its first setpoints received by a subscriber (bar: ready <= 2 s).

``figures()`` starts ``g500 simulate --scenario paper --json`` and the numpy import
:data:`RUNS` times each, interleaved (so that machine load hits both alike), and reports the
medians: start-up = process wall time - the ``wall_time`` the command reports for its own
loop. Bar: start-up <= 3x the numpy import.
"""
from __future__ import annotations

import json
import random
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Sequence

from .figure import Bar, Figure, percentile

__all__ = ["RUNS", "BAR_RATIO", "BRIDGE_READY_BAR", "simulate_command", "startup_times", "bridge_ready_times",
           "figures"]

RUNS = 5
BAR_RATIO = 3.0
BRIDGE_READY_BAR = 2.0   # [s] issue 15


def simulate_command() -> list[str]:
    """``g500 simulate --scenario paper --json`` of this environment (its console script when
    installed next to the interpreter, else ``python -m g500_onshore.cli``)."""
    exe = Path(sys.executable)
    script = exe.parent / "g500"
    if not script.is_file():
        found = shutil.which("g500")
        script = Path(found) if found and Path(found).parent == exe.parent else None
    head = [str(script)] if script is not None else [sys.executable, "-m", "g500_onshore.cli"]
    return head + ["simulate", "--scenario", "paper", "--json"]


def _wall(cmd: Sequence[str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    done = subprocess.run(list(cmd), capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {done.returncode}: {done.stderr.strip()[-300:]}")
    return wall, done.stdout


def startup_times(runs: int = RUNS) -> tuple[list[float], list[float]]:
    """(start-up of ``g500 simulate`` [s], ``python -c "import numpy"`` [s]), one per run."""
    sim, peer = [], []
    cmd = simulate_command()
    for _ in range(runs):
        wall, out = _wall(cmd)
        loop = float(json.loads(out)["wall_time"])
        sim.append(wall - loop)
        peer.append(_wall([sys.executable, "-c", "import numpy"])[0])
    return sim, peer


#: this process's node name: the bridge's subscriber of setpoints and its navigator
READY_NODE = "g500_bench_ready"


class _Navigator:
    """A COLA2 navigator at rest (4 m deep, a valid fix, centimetre noise) publishing NavSts
    at 20 Hz of wall time from a thread of this process, until :meth:`stop`."""

    def __init__(self, topic: str) -> None:
        import threading

        import rospy

        from ..interfaces import rospy_class

        self._pub = rospy.Publisher(topic, rospy_class("NavSts"), queue_size=10, tcp_nodelay=True)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="bench-navigator", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        from ..records import NavSample
        from ..ros.convert import sample_to_navsts

        rng = random.Random(8)       # centimetre noise: a stream of identical fixes is "frozen"
        while not self._stop.wait(0.05):
            t = time.time()
            self._pub.publish(sample_to_navsts(NavSample(
                stamp=t, north=rng.gauss(0.0, 0.01), east=rng.gauss(0.0, 0.01), depth=4.0 + rng.gauss(0.0, 0.005),
                yaw=rng.gauss(0.0, 0.002), latitude=41.777, longitude=3.033,
                origin_latitude=41.777, origin_longitude=3.033, altitude=10.0,
                position_variance=(0.01, 0.01, 0.0025), orientation_variance=(1e-4, 1e-4, 1e-4))))

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)
        self._pub.unregister()


def bridge_ready_times(runs: int = 3, timeout: float = 30.0) -> list[float]:
    """Wall seconds from starting ``scripts/onshore_node`` to the first of its setpoints that
    a subscriber in this process receives, ``runs`` times against one private ``roscore``.
    A bridge with no autonomy publishes nothing (issue 20: nothing that outranks the
    vehicle), so this process is the vehicle's navigator too (a NavSts at rest at 20 Hz) and
    the bridge starts its mission at once in ``setpoints`` mode, with no pre-dive check (no
    vehicle in the water): the first setpoints with thrust (the zeros of its "no navigation"
    failsafe before the first fix do not count) are its first autonomous cycle."""
    import os
    import tempfile

    from ..ros.processes import PACKAGE_ROOT, free_port, ros_env, stop_group

    tmp = Path(tempfile.mkdtemp(prefix="g500-bench-ready-"))
    port = free_port()
    env = ros_env(tmp, f"http://127.0.0.1:{port}", "127.0.0.1")
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)
    out: list[float] = []
    try:
        import rosgraph
        import rospy

        from ..interfaces import rospy_class
        from ..params import load_topics

        for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME"):
            os.environ[k] = env[k]
        deadline = time.monotonic() + timeout
        while not rosgraph.is_master_online():
            if time.monotonic() > deadline:
                raise RuntimeError("roscore did not come up")
            time.sleep(0.1)
        got: list[float] = []
        rospy.init_node(READY_NODE, disable_signals=True)
        topics = load_topics()
        sub = rospy.Subscriber(topics.thruster_setpoints, rospy_class("Setpoints"),
                               lambda m: any(m.setpoints) and got.append(time.monotonic()), queue_size=10)
        navigator = _Navigator(topics.navigation)
        for _ in range(runs):
            got.clear()
            t0 = time.monotonic()
            node = subprocess.Popen([sys.executable, str(PACKAGE_ROOT / "scripts" / "onshore_node"), "_state_file:=",
                                     "_restore_state:=false", "_autostart:=true", "_output_mode:=setpoints",
                                     "_bridge/thruster_check/required:=false",
                                     f"_navigation_publishers:=[/{READY_NODE}]"],
                                    env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                                    start_new_session=True)
            while not got and time.monotonic() - t0 < timeout:
                time.sleep(0.005)
            out.append(got[0] - t0 if got else float("inf"))
            stop_group(node, grace=5.0)
        sub.unregister()
        navigator.stop()
        rospy.signal_shutdown("bench done")
    finally:
        stop_group(core, grace=5.0)
        shutil.rmtree(tmp, ignore_errors=True)
    return out


def figures() -> list[Figure]:
    ready = bridge_ready_times()
    sim, peer = startup_times()
    s, p = percentile(sim, 50), percentile(peer, 50)
    note = f"median of {len(sim)} runs each, interleaved"
    return [
        Figure("g500 simulate start-up (process - loop wall time)", s, "s", note=note),
        Figure('python -c "import numpy" (same environment)', p, "s", note=note),
        Figure("g500 simulate start-up / numpy import", s / p, "x", Bar("<=", BAR_RATIO), note=note),
        Figure("onshore bridge: node start -> first setpoints received", percentile(ready, 50), "s",
               Bar("<=", BRIDGE_READY_BAR), note=f"median of {len(ready)} starts against a private roscore; "
                                                 f"worst {max(ready):.2f} s"),
    ]
