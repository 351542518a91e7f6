"""Shared helpers of the rostest test nodes (imported from the nodes' own directory).

Every wait is bounded twice: by simulated time (the graph runs on the sim vehicle's
``/clock``) and by a wall-clock safety timeout, so a stalled graph fails instead of hanging.
No test logic sleeps on the wall clock: waits block on a condition that the subscribers
notify (the wall-clock timeout only guards against a dead graph).
"""
from __future__ import annotations

import bisect
import json
import math
import threading
import time
from typing import Any, Callable

import rospy

WALL_SAFETY = 60.0  # [s] default wall-clock guard of one wait


class Recorder:
    """Subscribes to topics and keeps ``(sim receive time, message)`` per topic."""

    def __init__(self) -> None:
        self.cond = threading.Condition()
        self.data: dict[str, list[tuple[float, Any]]] = {}
        self.times: dict[str, list[float]] = {}
        self.headers: dict[str, dict] = {}
        self.subs: list[Any] = []
        # /clock ticks wake the waiters, so a wait bounded by simulated time ends on time
        from rosgraph_msgs.msg import Clock
        self.subs.append(rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=5))

    def _on_clock(self, _msg: Any) -> None:
        with self.cond:
            self.cond.notify_all()

    def add(self, topic: str, cls: type, key: str | None = None,
            transform: Callable[[Any], Any] | None = None, skip_callers: tuple[str, ...] = ()) -> str:
        """Record ``topic``; ``transform`` (e.g. JSON parsing) is applied once, on receipt;
        messages published by a node of ``skip_callers`` are not recorded."""
        key = key or topic
        self.data.setdefault(key, [])
        self.times.setdefault(key, [])

        def cb(msg: Any, key: str = key) -> None:
            t = rospy.get_time()
            hdr = getattr(msg, "_connection_header", None)
            if skip_callers and hdr and hdr.get("callerid") in skip_callers:
                return
            item = transform(msg) if transform is not None else msg
            with self.cond:
                self.data[key].append((t, item))
                self.times[key].append(t)
                if hdr and key not in self.headers:
                    self.headers[key] = dict(hdr)
                self.cond.notify_all()

        self.subs.append(rospy.Subscriber(topic, cls, cb, queue_size=200, tcp_nodelay=True))
        return key

    def messages(self, key: str, since: float = -math.inf) -> list[tuple[float, Any]]:
        """``(receive time, message)`` received at or after ``since`` (binary search: cheap)."""
        with self.cond:
            d = self.data.get(key, [])
            times = self.times.get(key, [])
            i = 0 if since == -math.inf else bisect.bisect_left(times, since)
            return d[i:]

    def last(self, key: str) -> tuple[float, Any] | None:
        with self.cond:
            d = self.data.get(key, [])
            return d[-1] if d else None

    def wait_for(self, predicate: Callable[[], Any], sim_timeout: float, wall_timeout: float = WALL_SAFETY,
                 what: str = "condition") -> Any:
        """Wait until ``predicate()`` is truthy; returns its value. Fails (AssertionError) after
        ``sim_timeout`` simulated seconds (from the first non-zero time) or ``wall_timeout``."""
        wall_end = time.monotonic() + wall_timeout
        start = None
        while True:
            value = predicate()
            if value:
                return value
            now = rospy.get_time()
            if now > 0.0 and start is None:
                start = now
            if start is not None and now - start > sim_timeout:
                raise AssertionError(f"timed out after {sim_timeout:g} simulated s waiting for {what}")
            if time.monotonic() > wall_end:
                raise AssertionError(f"timed out after {wall_timeout:g} wall s (simulated time {now:.2f}) "
                                     f"waiting for {what}")
            if rospy.is_shutdown():
                raise AssertionError(f"ROS shut down while waiting for {what}")
            with self.cond:
                self.cond.wait(0.05)

    def wait_sim(self, duration: float, wall_timeout: float = WALL_SAFETY) -> float:
        """Let ``duration`` simulated seconds pass (blocking on /clock); returns the new time."""
        t0 = self.wait_for(lambda: rospy.get_time() or None, 10.0, wall_timeout, "the clock to start")
        end = t0 + duration
        self.wait_for(lambda: rospy.get_time() >= end, duration + 1.0, wall_timeout,
                      f"{duration:g} simulated s to pass")
        return rospy.get_time()

    def wait_until(self, t: float, wall_timeout: float = WALL_SAFETY) -> float:
        """Wait until the simulated time is at least t."""
        now = rospy.get_time()
        self.wait_for(lambda: rospy.get_time() >= t, max(0.0, t - now) + 1.0, wall_timeout, f"time {t:.2f}")
        return rospy.get_time()


def progress(msg: Any) -> dict:
    return json.loads(msg.data)


def wait_for_service(name: str, wall_timeout: float = 30.0) -> None:
    rospy.wait_for_service(name, timeout=wall_timeout)


class RosoutWatch:
    """Collects /rosout messages (level, node name, text)."""

    def __init__(self) -> None:
        from rosgraph_msgs.msg import Log

        self.lock = threading.Lock()
        self.items: list[tuple[int, str, str]] = []
        self.sub = rospy.Subscriber("/rosout", Log, self._cb, queue_size=500)

    def _cb(self, msg: Any) -> None:
        with self.lock:
            self.items.append((msg.level, msg.name, msg.msg))

    def find(self, node: str, text: str, min_level: int = 4) -> list[str]:
        """Messages of ``node`` at ``min_level`` (4 = WARN) or above containing ``text``."""
        with self.lock:
            return [m for lvl, n, m in self.items if lvl >= min_level and n.endswith(node) and text in m]


class BridgeGraph:
    """Subscriptions every bridge test needs: setpoints, progress, navigation, ground truth."""

    def __init__(self, setpoints_topic: str = "/girona500/controller/thruster_setpoints",
                 navigation_topic: str = "/girona500/navigator/navigation") -> None:
        from std_msgs.msg import String

        from g500_onshore.interfaces import rospy_class

        self.rec = Recorder()
        # the bridge's setpoints only: the COLA2 vehicle side's own controller co-publishes on the
        # vehicle's topic (SPEC 12; ros/sim_vehicle_node.py)
        self.rec.add(setpoints_topic, rospy_class("Setpoints"), "sp", skip_callers=("/girona500/navigator", "/sim_vehicle"))
        self.rec.add("/girona500/onshore/mission_progress", String, "progress", lambda m: json.loads(m.data))
        self.rec.add(navigation_topic, rospy_class("NavSts"), "nav")
        self.rec.add("/girona500/sim/ground_truth", rospy_class("NavSts"), "truth")

    # setpoints as (stamp, values, frame_id, receive time)
    def setpoints(self, since: float = -math.inf) -> list[tuple[float, tuple[float, ...], str, float]]:
        from g500_onshore.ros.convert import to_sec

        return [(to_sec(m.header.stamp), tuple(m.setpoints), m.header.frame_id, t)
                for t, m in self.rec.messages("sp", since)]

    def progress(self, since: float = -math.inf) -> list[tuple[float, dict]]:
        """``(receive time, progress record)`` (parsed once, on receipt)."""
        return self.rec.messages("progress", since)

    def last_progress(self) -> dict | None:
        last = self.rec.last("progress")
        return None if last is None else last[1]

    def autonomy_active(self, since: float = -math.inf) -> bool:
        """A recent setpoint message from autonomy with some thrust."""
        sp, pr = self.rec.last("sp"), self.rec.last("progress")
        if sp is None or pr is None or sp[0] < since or pr[0] < since:
            return False
        m = sp[1]
        return m.header.frame_id != "open_loop" and any(abs(v) > 1e-3 for v in m.setpoints) and \
            pr[1].get("source") == "autonomy"

    def leg_errors(self) -> tuple[list[float], list[float], list[float]]:
        """(times, cross-track errors (Eq. 16), depth errors) of the TRUE position against the
        leg in force at each ground-truth instant: the latest progress record before it, when
        autonomy tracks a leg (records older than 0.2 s do not count)."""
        from g500_onshore.gnc.guidance import cross_track_error
        from g500_onshore.ros.convert import to_sec

        recs = [p for _, p in self.progress()]
        times = [p["t"] for p in recs]

        ts, e, de = [], [], []
        for _, m in self.rec.messages("truth"):
            t = to_sec(m.header.stamp)
            i = bisect.bisect_right(times, t) - 1
            if i < 0 or t - times[i] > 0.2:
                continue
            p = recs[i]
            if p.get("source") != "autonomy" or p.get("phase") == "done" or not p.get("start"):
                continue
            start, target = p["start"], p["target"]
            ts.append(t)
            e.append(cross_track_error(m.position.north, m.position.east, start[:2], target[:2]))
            de.append(m.position.depth - target[2])
        return ts, e, de

    def wait_autonomy(self, after: float = 0.0, sim_timeout: float = 60.0) -> float:
        self.rec.wait_until(after)
        now = rospy.get_time()
        self.rec.wait_for(lambda: self.autonomy_active(rospy.get_time() - 0.5), sim_timeout,
                          what="autonomy driving the vehicle")
        return now


def is_zero(values: tuple[float, ...]) -> bool:
    return all(abs(v) < 1e-9 for v in values)


def call_trigger(name: str, wall_timeout: float = 30.0) -> tuple[bool, str]:
    from std_srvs.srv import Trigger

    rospy.wait_for_service(name, timeout=wall_timeout)
    resp = rospy.ServiceProxy(name, Trigger)()
    return resp.success, resp.message
