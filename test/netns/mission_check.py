#!/usr/bin/env python3
"""The judge of the network-namespace test: ``--role shore`` (default) on the shore host,
``--role vehicle`` on the vehicle host.

The graph runs on the simulated vehicle's ``/clock`` in lockstep; the link delays are
measured on the wall clock (one kernel clock on both hosts): both roles record the wall time
at which each navigation message (by its stamp) arrives on their host.

Vehicle role: records the wall arrival time of every navigation message on the vehicle
(``nav_wall``: stamp in ns -> wall time) and (wall receive time - wall send time is not
available for setpoints, so) the setpoints count, until it is stopped (SIGINT), then writes
``{"nav_wall": {...}, "setpoints": n}`` to ``--out``.

Shore role:

Waits for the onshore bridge to report the mission done — while simulated time advances
(a progress record within ``--stall-timeout`` wall seconds), up to ``--max-sim-time`` of
simulated time from the first record, and at most ``--wall-timeout`` wall seconds — then
writes one JSON object to ``--out``:

* ``completed``, ``mission_time`` (first autonomy cycle -> "done", bridge time),
  ``final_waypoint``/``n_waypoints``;
* the Table 4 indicators (``g500_onshore.trials.indicators.table4``) of the cross-track
  error (Eq. 16) of the TRUE position (the simulator's ground truth, crossing the link)
  relative to the leg the bridge was on, at the ground-truth instants while autonomy drove —
  the way test/rostest/mission_test.py judges a mission;
* ``nav_wall``: stamp in ns -> wall arrival time on the shore of each navigation message
  (the test pairs it with the vehicle's: the one-way link delay vehicle -> shore);
* ``stop``: why the wait ended (done, stalled, simulated-time limit, wall limit);
* ``onshore_uri``/``sim_vehicle_uri`` (from the master) and ``navigation_links``: the
  bridge's own ``getBusInfo`` entries for the navigation topic (transport and peer address),
  the evidence that navigation reached the bridge over TCPROS across the veth pair.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import threading
import time
import xmlrpc.client

import numpy as np
import rosgraph
import rospy
from std_msgs.msg import String

from g500_onshore.interfaces import rospy_class
from g500_onshore.ros.convert import to_sec
from g500_onshore.trials.indicators import table4

NAV = "/girona500/navigator/navigation"
TRUTH = "/girona500/sim/ground_truth"
PROGRESS = "/girona500/onshore/mission_progress"
SETPOINTS = "/girona500/controller/thruster_setpoints"


def _pct(x: list[float], q: float) -> float:
    return float(np.percentile(x, q)) if x else math.nan


def _key(stamp) -> str:
    return str(int(stamp.secs) * 1_000_000_000 + int(stamp.nsecs))


def vehicle_role(out: str) -> int:
    rospy.init_node("netns_setpoints_probe")
    lock = threading.Lock()
    nav_wall: dict[str, float] = {}
    count = [0]

    def on_sp(msg) -> None:
        with lock:
            count[0] += 1

    def on_nav(msg) -> None:
        t = time.time()
        with lock:
            nav_wall.setdefault(_key(msg.header.stamp), t)

    def write() -> None:
        with lock:
            data = {"setpoints": count[0], "nav_wall": dict(nav_wall)}
        with open(out, "w", encoding="utf-8") as f:
            json.dump(data, f)

    rospy.Subscriber(SETPOINTS, rospy_class("Setpoints"), on_sp, queue_size=200, tcp_nodelay=True)
    rospy.Subscriber(NAV, rospy_class("NavSts"), on_nav, queue_size=200, tcp_nodelay=True)
    rospy.on_shutdown(write)
    rospy.spin()
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--role", choices=("shore", "vehicle"), default="shore")
    ap.add_argument("--wall-timeout", type=float, default=150.0)
    ap.add_argument("--stall-timeout", type=float, default=20.0)
    ap.add_argument("--max-sim-time", type=float, default=120.0)
    a = ap.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    if a.role == "vehicle":
        return vehicle_role(a.out)
    rospy.init_node("netns_mission_check", disable_signals=True)
    lock = threading.Lock()
    progress: list[dict] = []
    truth: list[tuple[float, float, float]] = []
    nav_wall: dict[str, float] = {}
    last_rx = [time.monotonic()]

    def on_progress(msg: String) -> None:
        with lock:
            progress.append(json.loads(msg.data))
            last_rx[0] = time.monotonic()

    def on_truth(msg) -> None:
        with lock:
            truth.append((to_sec(msg.header.stamp), msg.position.north, msg.position.east))

    def on_nav(msg) -> None:
        t = time.time()
        with lock:
            nav_wall.setdefault(_key(msg.header.stamp), t)

    rospy.Subscriber(PROGRESS, String, on_progress, queue_size=200, tcp_nodelay=True)
    rospy.Subscriber(TRUTH, rospy_class("NavSts"), on_truth, queue_size=200, tcp_nodelay=True)
    rospy.Subscriber(NAV, rospy_class("NavSts"), on_nav, queue_size=200, tcp_nodelay=True)

    start = time.monotonic()
    end = start + a.wall_timeout
    done = False
    links: list = []
    stop = "wall limit"
    while time.monotonic() < end and not rospy.is_shutdown():
        with lock:
            done = bool(progress) and progress[-1].get("phase") == "done"
            sim = progress[-1]["t"] - progress[0]["t"] if progress else 0.0
            quiet = time.monotonic() - last_rx[0]
        if not _settled(links):
            links = _navigation_links()
        if done:
            stop = "done"
            break
        if sim > a.max_sim_time:
            stop = f"simulated-time limit ({a.max_sim_time:g} s)"
            break
        if quiet > a.stall_timeout:
            stop = f"stalled (no progress for {a.stall_timeout:g} s wall)"
            break
        time.sleep(0.1)
    if not _settled(links):
        links = _navigation_links()
    res = _judge(progress, truth, done)
    with lock:
        res["nav_wall"] = dict(nav_wall)
    res["navigation_links"] = links
    res["stop"] = stop
    res["wall_waited"] = time.monotonic() - start
    try:
        m = rosgraph.Master(rospy.get_name())
        res["onshore_uri"] = m.lookupNode("/onshore")
        res["sim_vehicle_uri"] = m.lookupNode("/girona500/navigator")
    except Exception as exc:  # noqa: BLE001 - reported, the test judges
        res["uri_error"] = repr(exc)
    with open(a.out, "w", encoding="utf-8") as f:
        json.dump(res, f, default=str)
    rospy.signal_shutdown("done")
    return 0


def _settled(links: list) -> bool:
    """Whether a navigation connection has its socket: an entry made at subscription time
    reads ``TCPROS connection on port None to [None:None on socket None]`` until the TCPROS
    handshake with the publisher is done (sampled then, it names no peer)."""
    return any(len(c) > 6 and c[3] == "TCPROS" and "None:None" not in str(c[6]) for c in links)


def _navigation_links() -> list:
    """The bridge's bus info entries of the navigation topic: [id, peer, direction, transport,
    topic, connected, info]."""
    try:
        uri = rosgraph.Master(rospy.get_name()).lookupNode("/onshore")
        code, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo(rospy.get_name())
        return [list(c) for c in info if len(c) > 4 and c[4] == NAV] if code == 1 else []
    except Exception:  # noqa: BLE001 - not registered yet: asked again
        return []


def _judge(progress: list[dict], truth: list[tuple[float, float, float]], done: bool) -> dict:
    auto = [p for p in progress if p.get("source") == "autonomy"]
    res: dict = {"completed": done, "progress_records": len(progress), "autonomy_records": len(auto),
                 "truth_samples": len(truth)}
    if progress:
        k = progress[-1].get("active_waypoint")           # 0-based index in mission_progress
        res["final_waypoint"] = None if k is None else int(k) + 1   # numbered 1..n (README)
        res["n_waypoints"] = progress[-1].get("n_waypoints")
        res["final_phase"] = progress[-1].get("phase")
    if auto and done:
        t_done = next(p["t"] for p in progress if p.get("phase") == "done")
        res["mission_time"] = t_done - auto[0]["t"]
    times = np.array([p["t"] for p in progress])
    e = []
    for t, n, east in truth:
        i = int(np.searchsorted(times, t, side="right")) - 1
        if i < 0 or t - times[i] > 0.2:
            continue
        p = progress[i]
        if p.get("source") != "autonomy" or p.get("phase") == "done" or not p.get("start"):
            continue
        (n0, e0, _), (n1, e1, _) = p["start"], p["target"]
        chi = math.atan2(e1 - e0, n1 - n0)
        e.append(-(n - n0) * math.sin(chi) + (east - e0) * math.cos(chi))
    res.update(table4(np.array(e)))
    return res


def link_delay_ms(vehicle: dict[str, float], shore: dict[str, float]) -> dict[str, float]:
    """One-way delay vehicle -> shore [ms] of the navigation messages both hosts saw (wall)."""
    ms = [1e3 * (shore[k] - vehicle[k]) for k in shore.keys() & vehicle.keys()]
    return {"median": _pct(ms, 50), "p99": _pct(ms, 99), "max": max(ms) if ms else math.nan, "n": len(ms)}


if __name__ == "__main__":
    sys.exit(main())
