#!/usr/bin/env python3
"""rostest (issue 21): SIGKILL the bridge in the middle of a leg; see crash.test for the bars.

``~mode`` is the bridge's output mode (setpoints | body_force). "The thrusters stop following
the dead bridge": setpoints: the first instant after the kill from which the thrusters the
vehicle applies (``/girona500/sim/thrusters_applied``) are zero (COLA2's selector zeros them
1 s after the last accepted message); body_force: the first of the vehicle controller's 10 Hz
cycles (its messages framed ``girona500/base_link``) at which no request of the bridge that
reached the vehicle is younger than 0.3 s by its stamp (COLA2's controller then holds by its
own rule: the zero-velocity hold). ``~kill`` false flies the same graph uninterrupted (the
reference run of ``~rmse_reference``)."""
from __future__ import annotations

import math
import os
import signal
import sys
import time
import unittest
import xmlrpc.client

import numpy as np
import rospy
import rostest
from std_msgs.msg import Float64MultiArray

from rostest_helpers import BridgeGraph, RosoutWatch, call_trigger

from g500_onshore.interfaces import rospy_class

from g500_onshore.ros.convert import to_sec
from g500_onshore.trials.analysis.events import SILENT, interruptions
from g500_onshore.trials.indicators import table4

BRIDGE = "/onshore"
VEHICLE_SP = "/girona500/controller/thruster_setpoints"
VEHICLE_BF = "/girona500/controller/body_force_req"
VEHICLE_FRAME = "girona500/base_link"


def bridge_pid() -> int:
    import rosgraph

    uri = rosgraph.Master("/crash_check").lookupNode(BRIDGE)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/crash_check")
    assert code == 1, "the bridge answers getPid"
    return int(pid)


def cross_track_rmse(g: BridgeGraph) -> tuple[float, int]:
    """Cross-track RMSE of the true position against the leg in force (``BridgeGraph.leg_errors``)."""
    ind = table4(np.array(g.leg_errors()[1]))
    return float(ind["rmse"]), int(ind["samples"])


class Crash(unittest.TestCase):
    def test_crash_mid_leg(self) -> None:
        rospy.init_node("crash_check")
        wall = float(rospy.get_param("~wall_timeout", 150.0))
        ref = float(rospy.get_param("~rmse_reference"))
        mode = str(rospy.get_param("~mode", "setpoints"))
        kill = bool(rospy.get_param("~kill", True))
        log = RosoutWatch()
        g = BridgeGraph()
        g.rec.add(VEHICLE_SP, rospy_class("Setpoints"), "vehicle_sp")
        g.rec.add(VEHICLE_BF, rospy_class("BodyForceReq"), "bf")
        applied: list[tuple[float, tuple[float, ...]]] = []
        rospy.Subscriber("/girona500/sim/thrusters_applied", Float64MultiArray,
                         lambda m: applied.append((m.data[0], tuple(m.data[1:]))), queue_size=100)

        def mid_leg() -> bool:
            p = g.last_progress() or {}
            if p.get("source") != "autonomy" or p.get("active_waypoint", 0) < 2 or not p.get("start"):
                return False
            leg = math.dist(p["start"][:2], p["target"][:2])
            return leg > 0 and 0.4 <= float(p.get("along_track") or 0.0) / leg <= 0.6

        g.rec.wait_for(mid_leg, 400.0, wall / 2, "the middle of the second leg")
        k_before = g.last_progress()["active_waypoint"]
        self.assertEqual(g.last_progress().get("output_mode"), mode, "the mode flown")
        if not kill:
            self._uninterrupted(g, mode, wall)
            return
        pid = bridge_pid()
        os.kill(pid, signal.SIGKILL)
        t_kill, w_kill = rospy.get_time(), time.monotonic()
        # ---- the vehicle stops following the dead bridge by its own rules
        g.rec.wait_sim(2.0)
        if mode == "body_force":
            stopped = self._request_expired(g, t_kill)
            self.assertIsNotNone(stopped, "the vehicle's controller still followed a request 2 s after the kill")
        else:
            after = [(t, v) for t, v in applied if t >= t_kill]
            stopped = next((t for t, v in after if all(abs(x) < 1e-9 for x in v)), None)
            self.assertIsNotNone(stopped, f"thrusters still applied 2 s after the kill: {after[-1:]}")
        self.assertLessEqual(stopped - t_kill, 1.5, f"thrusters followed the dead bridge for {stopped - t_kill:.2f} s")
        # ---- roslaunch restarts it: paused, on the waypoint it was on, ready to resume
        t_back = g.rec.wait_for(lambda: next((t for t, p in g.progress(t_kill + 0.2)), None), 60.0, 30.0,
                                "the restarted bridge's progress")
        w_ready = time.monotonic() - w_kill
        self.assertNotEqual(bridge_pid(), pid, "a new bridge process")
        back = g.progress(t_kill + 0.2)
        first = back[0][1]
        self.assertNotEqual(first.get("source"), "autonomy", f"a restarted bridge comes back paused: {first}")
        self.assertEqual(first.get("mission_state"), "paused", first)
        self.assertEqual(first.get("active_waypoint"), k_before, first)
        # waypoints as a person counts them (records.waypoint_number: 1..n, the 0-based target + 1)
        self.assertTrue(log.find("onshore", f"was on waypoint {k_before + 1}"), "the restart names the waypoint")
        self.assertLessEqual(w_ready, 5.0, f"restarted bridge ready {w_ready:.1f} s (wall) after the kill")
        # ---- the operator resumes; the mission completes
        ok, message = call_trigger(f"{BRIDGE}/resume")
        self.assertTrue(ok, message)
        t_resume = rospy.get_time()
        g.rec.wait_for(lambda: (g.last_progress() or {}).get("phase") == "done", 400.0, wall / 2,
                       "the mission to complete after the resume")
        resumed = [p for _, p in g.progress(t_resume) if p.get("source") == "autonomy"]
        self.assertTrue(resumed and min(p["active_waypoint"] for p in resumed) >= k_before,
                        "resumed from where it was")
        rmse, samples = cross_track_rmse(g)
        # ---- the report's "what happened" shows the gap as an interval
        prog = g.progress()
        t = np.array([p["t"] for _, p in prog])
        src = np.array([p.get("source", "") for _, p in prog], dtype=object)
        why = np.array([p.get("reason", "") for _, p in prog], dtype=object)
        ivs = interruptions(t, src, why, 0.0, t[0])
        gap = [iv for iv in ivs if iv["kind"] == SILENT]
        print(f"CRASH_RESULT mode={mode} killed at t={t_kill:.1f} s (waypoint {k_before}); thrusters zero after "
              f"{stopped - t_kill:.2f} s; restarted bridge ready {w_ready:.1f} s wall after the kill "
              f"(progress at t={t_back:.1f} s); rmse {rmse:.4f} m over {samples} samples (reference {ref:.4f}); "
              f"gap intervals {gap}", flush=True)
        self.assertTrue(any(iv["start"] <= t_kill + 0.2 and iv["end"] >= t_kill + 0.3 for iv in gap), ivs)
        self.assertLessEqual(rmse, 1.5 * ref, f"whole-mission RMSE {rmse:.4f} m")

    @staticmethod
    def _request_expired(g: BridgeGraph, t_kill: float) -> float | None:
        """body_force: the first vehicle controller cycle after the kill at which the newest
        bridge request that reached it is older than 0.3 s by its stamp (None: none yet)."""
        ticks = sorted(to_sec(m.header.stamp) for _, m in g.rec.messages("vehicle_sp")
                       if m.header.frame_id == VEHICLE_FRAME and to_sec(m.header.stamp) >= t_kill)
        reqs = sorted((t_rx, to_sec(m.header.stamp)) for t_rx, m in g.rec.messages("bf"))
        for t in ticks:
            stamps = [s for rx, s in reqs if rx <= t]
            if not stamps or t - max(stamps) > 0.3:
                return t
        return None

    def _uninterrupted(self, g: BridgeGraph, mode: str, wall: float) -> None:
        """The reference run: the same graph, no kill; prints its whole-mission RMSE."""
        g.rec.wait_for(lambda: (g.last_progress() or {}).get("phase") == "done", 400.0, wall / 2,
                       "the mission to complete")
        rmse, samples = cross_track_rmse(g)
        print(f"CRASH_RESULT mode={mode} uninterrupted: rmse {rmse:.4f} m over {samples} samples", flush=True)
        self.assertGreater(samples, 100)


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "crash_check", Crash, sys.argv)
