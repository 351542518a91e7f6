#!/usr/bin/env python3
"""rostest (b): setpoints stream at 10 Hz +- 10 %, measured on their stamps and their arrival
times in simulated time, 5 values in [-1, 1]; the latched path and /diagnostics; then, in the
same graph, the mission services (pause, resume, abort, start) and a safety supervisor abort."""
from __future__ import annotations

import statistics
import sys
import unittest

import rospy
import rostest

from rostest_helpers import BridgeGraph, call_trigger, is_zero

from g500_onshore.interfaces import rospy_class
from g500_onshore.ros.convert import to_stamp

CYCLE = 0.1
SLACK = 0.05


class Rate(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Path

        rospy.init_node("rate_test")
        cls.g = BridgeGraph()
        cls.g.rec.add("/girona500/onshore/path", Path, "path")
        cls.g.rec.add("/diagnostics", DiagnosticArray, "diag")

    def test_1_setpoint_stream(self) -> None:
        g = self.g
        g.rec.wait_for(lambda: len(g.setpoints()) >= 2, 30.0, what="setpoints")
        t0 = rospy.get_time()
        g.rec.wait_until(t0 + 30.0)
        sp = g.setpoints(t0)
        stamps = [s for s, _, _, _ in sp]
        arrivals = [t for _, _, _, t in sp]
        for name, ts in (("stamp", stamps), ("arrival", arrivals)):
            rate = (len(ts) - 1) / (ts[-1] - ts[0])
            self.assertAlmostEqual(rate, 10.0, delta=1.0, msg=f"{name} rate {rate:.3f} Hz")
        iv = [b - a for a, b in zip(stamps, stamps[1:])]
        self.assertAlmostEqual(statistics.mean(iv), 0.1, delta=0.01)
        # never two cycles at one instant, never more than one tick lost; a late wake-up of the
        # process shows as one long and one short interval (at time_factor 10, 5 ms of wall
        # time are 0.05 s of simulated time), so the bulk, not every interval, is held to 20 %
        self.assertGreater(min(iv), 0.0, "two setpoint messages with one stamp")
        self.assertLess(max(iv), 0.25, f"intervals {min(iv):.3f}..{max(iv):.3f} s")
        near = sum(abs(x - 0.1) <= 0.02 for x in iv) / len(iv)
        self.assertGreater(near, 0.9, f"only {near:.0%} of the intervals within 0.1 +- 0.02 s")
        rospy.loginfo(f"rate_test: {len(sp)} setpoints, mean interval {statistics.mean(iv):.4f} s, "
                      f"{near:.1%} within 0.1 +- 0.02 s, range {min(iv):.3f}..{max(iv):.3f} s")
        for _, values, frame, _ in sp:
            self.assertEqual(len(values), 5)
            self.assertTrue(all(-1.0 <= v <= 1.0 for v in values), values)
            self.assertTrue(frame)
        # progress is published every cycle too
        pr = g.progress(t0)
        self.assertGreater(len(pr), 0.9 * len(sp))
        # the latched path of the mission and the diagnostics
        path = g.rec.last("path")
        self.assertIsNotNone(path, "latched nav_msgs/Path")
        self.assertEqual(len(path[1].poses), pr[-1][1]["n_waypoints"])
        names = {st.name for _, m in g.rec.messages("diag") for st in m.status}
        self.assertIn("g500_onshore: navigation filter", names)
        self.assertIn("g500_onshore: bridge node", names)

    def _wait_source(self, since: float, pred, what: str) -> float:
        g = self.g
        hit = g.rec.wait_for(lambda: [p["t"] for _, p in g.progress(since) if pred(p)], 3.0, what=what)
        return hit[0]

    def test_2_services(self) -> None:
        g = self.g
        g.wait_autonomy(sim_timeout=20.0)
        for service, autonomy_after in (("pause", False), ("resume", True), ("abort", False), ("start", True)):
            ok, message = call_trigger(f"/onshore/{service}")
            self.assertTrue(ok, f"{service}: {message}")
            t = rospy.get_time()
            if autonomy_after:
                t_hit = self._wait_source(t, lambda p: p.get("source") == "autonomy", f"autonomy after {service}")
            else:
                t_hit = self._wait_source(t, lambda p: p.get("source") != "autonomy" and p.get("reason"),
                                          f"autonomy off after {service}")
                g.rec.wait_sim(1.0)
                # with no autonomy the bridge sends nothing that drives (issue 20: idle is
                # silence, the vehicle's own selector or watchdog then holds its thrusters)
                later = [v for s, v, _, _ in g.setpoints(t_hit) if s > t_hit]
                self.assertTrue(all(is_zero(v) for v in later), f"zero thrust after {service}")
                sent = {p.get("sent") for _, p in g.progress(t_hit) if p["t"] > t_hit + 2 * CYCLE}
                self.assertTrue(sent and sent <= {"nothing", "setpoints"}, f"sent after {service}: {sent}")
            self.assertLessEqual(t_hit - t, 2 * CYCLE + SLACK, f"{service} took effect after {t_hit - t:.2f} s")
        ok, message = call_trigger("/onshore/start")
        self.assertFalse(ok, "start while running is refused")

    def test_3_supervisor_abort(self) -> None:
        g = self.g
        g.wait_autonomy(sim_timeout=20.0)
        Status = rospy_class("SafetySupervisorStatus")
        pub = rospy.Publisher("/girona500/safety_supervisor/status", Status, queue_size=5, latch=True)
        g.rec.wait_for(lambda: pub.get_num_connections() > 0, 5.0, what="the bridge to subscribe the supervisor")
        msg = Status()
        msg.header.stamp = to_stamp(rospy.get_time())
        msg.recovery_action.error_level = msg.recovery_action.ABORT
        msg.recovery_action.error_string = "test: battery low"
        t = rospy.get_time()
        pub.publish(msg)
        # as COLA2's supervisor, the status goes on at 1 Hz (once seen, a status that stops
        # is the vehicle's safety lost: the bridge would stay silent, issue 20)
        def republish(_event) -> None:
            msg.header.stamp = to_stamp(rospy.get_time())
            pub.publish(msg)
        timer = rospy.Timer(rospy.Duration(1.0), republish)
        self.addCleanup(timer.shutdown)
        t_hit = self._wait_source(t, lambda p: p.get("source") != "autonomy" and p.get("reason"),
                                  "autonomy off after a supervisor abort")
        self.assertLessEqual(t_hit - t, 2 * CYCLE + SLACK)
        # records by their own (bridge) time: the receive time is this node's clock, which may
        # lag the bridge's by a clock step
        reason = [p["reason"] for _, p in g.progress(t) if p["t"] >= t_hit][0]
        rospy.loginfo(f"rate_test: supervisor abort -> {reason!r}")
        # the supervisor clears: autonomy stays off until resume
        msg.header.stamp = to_stamp(rospy.get_time())
        msg.recovery_action.error_level = msg.recovery_action.NONE
        pub.publish(msg)
        g.rec.wait_sim(2.0)
        self.assertFalse([p for _, p in g.progress(t) if p["t"] >= t_hit and p.get("source") == "autonomy"])
        ok, message = call_trigger("/onshore/resume")
        self.assertTrue(ok, message)
        self._wait_source(rospy.get_time(), lambda p: p.get("source") == "autonomy", "autonomy after resume")


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "setpoints_intervals", Rate, sys.argv)
