#!/usr/bin/env python3
"""rostest: a second joystick node that presses take-control is ignored, and reported
(issue 14, item 4). This node is the operator's joystick driver (neutral sticks at 10 Hz
from the start: the first publisher the bridge sees)."""
from __future__ import annotations

import sys
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

from joystick_test import JoyDriver
from rostest_helpers import BridgeGraph, RosoutWatch, call_trigger

ACCESS = "g500_onshore: joystick messages access"


class JoystickIntruder(unittest.TestCase):
    def test_second_joystick_ignored_and_reported(self) -> None:
        rospy.init_node("joystick_intruder_test")
        start = float(rospy.get_param("~intruder_start"))
        g = BridgeGraph()
        g.rec.add("/diagnostics", DiagnosticArray, "diag")
        rosout = RosoutWatch()
        joy = JoyDriver(g)
        g.rec.wait_for(lambda: joy.pub.get_num_connections() > 0, 20.0, what="the bridge to subscribe Joy")
        joy.start()                                  # neutral sticks, buttons up, 10 Hz
        g.rec.wait_sim(1.0)
        self.assertLess(rospy.get_time(), start - 5.0, "the operator's joystick must be the first publisher")
        g.wait_autonomy(after=start - 5.0, sim_timeout=40.0)

        # ---- the second joystick presses take-control with the stick forward: ignored
        g.rec.wait_until(start + 5.0)
        since = start + 0.5
        sources = {p.get("source") for _, p in g.progress(since)}
        self.assertEqual(sources, {"autonomy"}, f"who drove after the second joystick pressed: {sources}")
        self.assertTrue(all(f != "open_loop" for _, _, f, _ in g.setpoints(since)))
        warned = rosout.find("onshore", "joystick messages from /joy_intruder ignored")
        self.assertTrue(warned, "a warning naming the ignored publisher")
        self.assertIn(rospy.get_name(), warned[0])             # ... and the one obeyed (this node)

        def reported() -> list:
            return [s for _, a in g.rec.messages("diag", since) for s in a.status
                    if s.name == ACCESS and "/joy_intruder" in s.message]

        self.assertTrue(g.rec.wait_for(reported, 5.0, what="/diagnostics reporting the ignored publisher"))
        status = reported()[-1]
        self.assertEqual(status.level, 1)
        self.assertEqual({v.key: v.value for v in status.values}.get("allowed"), rospy.get_name())
        rospy.loginfo(f"joystick_intruder_test: {warned[0]} | diagnostics: {status.message}")

        # ---- a mission service call from a node not in ~service_callers: refused, reported
        ok, message = call_trigger("/onshore/pause")
        self.assertFalse(ok, message)
        self.assertIn("refused", message)
        self.assertTrue(g.rec.wait_for(
            lambda: [s for _, a in g.rec.messages("diag") for s in a.status
                     if s.name == "g500_onshore: mission service calls access" and rospy.get_name() in s.message],
            5.0, what="/diagnostics reporting the refused service caller"))
        self.assertTrue(g.autonomy_active(rospy.get_time() - 0.5), "the refused pause changed nothing")

        # ---- the operator is still obeyed
        t_take = joy.set(axes={1: 1.0}, buttons={0: 1})
        g.rec.wait_for(lambda: [s for s, v, f, _ in g.setpoints(t_take) if f == "open_loop" and any(v)], 2.0,
                       what="the operator's take-control")
        joy.alive = False


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "joystick_intruder_check", JoystickIntruder, sys.argv)
