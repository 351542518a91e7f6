#!/usr/bin/env python3
"""The judge of the network-namespace test: ``--role shore`` (default) on the shore host,
``--role vehicle`` on the vehicle host.

Vehicle role: records (receive time - header.stamp) of the bridge's setpoints as they arrive
on the vehicle (the shore -> vehicle delay) until it is stopped (SIGINT), then writes
``{"setpoints_age_ms": {...}, "setpoints": n}`` to ``--out``.

Shore role:

Waits (wall clock, bounded) for the onshore bridge to report the mission done, then writes
one JSON object to ``--out``:

* ``completed``, ``mission_time`` (first autonomy cycle -> "done", bridge time),
  ``final_waypoint``/``n_waypoints``;
* the Table 4 indicators (``g500_onshore.trials.indicators.table4``) of the cross-track
  error (Eq. 16) of the TRUE position (the simulator's ground truth, crossing the link)
  relative to the leg the bridge was on, at the ground-truth instants while autonomy drove —
  the way test/rostest/mission_test.py judges a mission;
* ``nav_age_ms``: median / p99 / max of (receive time on shore - header.stamp) of the
  navigation, i.e. the one-way link delay the bridge saw (one kernel clock on both hosts),
  plus up to one 10 ms model step of the simulator (about 6 ms median on a plain veth pair);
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


def vehicle_role(out: str) -> int:
    rospy.init_node("netns_setpoints_probe")
    lock = threading.Lock()
    ages: list[float] = []

    def on_sp(msg) -> None:
        t = time.time()
        with lock:
            ages.append(t - to_sec(msg.header.stamp))

    def write() -> None:
        with lock:
            ms = [1e3 * x for x in ages]
        with open(out, "w", encoding="utf-8") as f:
            json.dump({"setpoints": len(ms), "setpoints_age_ms": {
                "median": _pct(ms, 50), "p99": _pct(ms, 99), "max": max(ms) if ms else math.nan}}, f)

    rospy.Subscriber(SETPOINTS, rospy_class("Setpoints"), on_sp, queue_size=200, tcp_nodelay=True)
    rospy.on_shutdown(write)
    rospy.spin()
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--role", choices=("shore", "vehicle"), default="shore")
    ap.add_argument("--wall-timeout", type=float, default=90.0)
    a = ap.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    if a.role == "vehicle":
        return vehicle_role(a.out)
    rospy.init_node("netns_mission_check", disable_signals=True)
    lock = threading.Lock()
    progress: list[dict] = []
    truth: list[tuple[float, float, float]] = []
    nav_age: list[float] = []

    def on_progress(msg: String) -> None:
        with lock:
            progress.append(json.loads(msg.data))

    def on_truth(msg) -> None:
        with lock:
            truth.append((to_sec(msg.header.stamp), msg.position.north, msg.position.east))

    def on_nav(msg) -> None:
        t = time.time()
        with lock:
            nav_age.append(t - to_sec(msg.header.stamp))

    rospy.Subscriber(PROGRESS, String, on_progress, queue_size=200, tcp_nodelay=True)
    rospy.Subscriber(TRUTH, rospy_class("NavSts"), on_truth, queue_size=200, tcp_nodelay=True)
    rospy.Subscriber(NAV, rospy_class("NavSts"), on_nav, queue_size=200, tcp_nodelay=True)

    end = time.monotonic() + a.wall_timeout
    done = False
    links: list = []
    while time.monotonic() < end and not rospy.is_shutdown():
        with lock:
            done = bool(progress) and progress[-1].get("phase") == "done"
        if not links:
            links = _navigation_links()
        if done:
            break
        time.sleep(0.1)
    if not links:
        links = _navigation_links()
    res = _judge(progress, truth, nav_age, done)
    res["navigation_links"] = links
    res["wall_waited"] = a.wall_timeout - max(0.0, end - time.monotonic())
    try:
        m = rosgraph.Master(rospy.get_name())
        res["onshore_uri"] = m.lookupNode("/onshore")
        res["sim_vehicle_uri"] = m.lookupNode("/sim_vehicle")
    except Exception as exc:  # noqa: BLE001 - reported, the test judges
        res["uri_error"] = repr(exc)
    with open(a.out, "w", encoding="utf-8") as f:
        json.dump(res, f, default=str)
    rospy.signal_shutdown("done")
    return 0


def _navigation_links() -> list:
    """The bridge's bus info entries of the navigation topic: [id, peer, direction, transport,
    topic, connected, info]."""
    try:
        uri = rosgraph.Master(rospy.get_name()).lookupNode("/onshore")
        code, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo(rospy.get_name())
        return [list(c) for c in info if len(c) > 4 and c[4] == NAV] if code == 1 else []
    except Exception:  # noqa: BLE001 - not registered yet: asked again
        return []


def _judge(progress: list[dict], truth: list[tuple[float, float, float]], nav_age: list[float],
           done: bool) -> dict:
    auto = [p for p in progress if p.get("source") == "autonomy"]
    res: dict = {"completed": done, "progress_records": len(progress), "autonomy_records": len(auto),
                 "truth_samples": len(truth)}
    if progress:
        res["final_waypoint"] = progress[-1].get("active_waypoint")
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
    ms = [1e3 * x for x in nav_age]
    res["nav_age_ms"] = {"median": _pct(ms, 50), "p99": _pct(ms, 99), "max": max(ms) if ms else math.nan,
                         "n": len(ms)}
    return res


if __name__ == "__main__":
    sys.exit(main())
