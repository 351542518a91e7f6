#!/usr/bin/env python3
"""rostest: navigation stamps 3 s ahead of the bridge's clock (issue 14, item 3).

This node stands for a vehicle whose clock is ahead: it relays the simulated navigation to
the shore topic with every stamp moved ``~offset`` seconds ahead. The bridge with
``~clock_offset: auto`` measures the offset, says so in plain words (mission_progress and
/diagnostics), corrects the stamps and flies; the strict bridge (default ``clock_offset: 0``)
rejects the fixes as future stamps, naming the measured offset, and never lets autonomy drive.
"""
from __future__ import annotations

import json
import re
import sys
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import String

from rostest_helpers import BridgeGraph, RosoutWatch

from g500_onshore.interfaces import rospy_class

AHEAD = re.compile(r"navigation stamps are ([0-9.]+) s ahead of this computer's clock: synchronise the clocks \(chrony\)")


class ClockOffset(unittest.TestCase):
    def test_clock_offset(self) -> None:
        rospy.init_node("clock_offset_test")
        offset = float(rospy.get_param("~offset"))
        pub = rospy.Publisher("/shore/girona500/navigator/navigation", rospy_class("NavSts"), queue_size=20,
                              tcp_nodelay=True)

        def relay(msg) -> None:
            msg.header.stamp = msg.header.stamp + rospy.Duration.from_sec(offset)
            pub.publish(msg)

        rospy.Subscriber("/girona500/navigator/navigation", rospy_class("NavSts"), relay, queue_size=20,
                         tcp_nodelay=True)
        g = BridgeGraph()
        g.rec.add("/strict/mission_progress", String, "strict", lambda m: json.loads(m.data))
        g.rec.add("/diagnostics", DiagnosticArray, "diag")
        rosout = RosoutWatch()

        # ---- auto: the bridge flies, and says why its stamps are corrected
        g.wait_autonomy(after=5.0, sim_timeout=60.0)
        said = g.last_progress().get("clock", "")
        m = AHEAD.search(said)
        self.assertTrue(m, f"mission_progress clock field: {said!r}")
        self.assertAlmostEqual(float(m.group(1)), offset, delta=0.2)
        self.assertIn("corrected", said)
        rospy.loginfo(f"clock_offset_test: auto bridge: {said}")

        def diag(hw: str) -> list:
            return [s for _, a in g.rec.messages("diag") for s in a.status
                    if s.hardware_id == hw and s.name == "g500_onshore: clock offset" and AHEAD.search(s.message)]

        self.assertTrue(g.rec.wait_for(lambda: diag("girona500"), 5.0, what="/diagnostics naming the offset"))
        self.assertEqual(diag("girona500")[-1].level, 1)      # WARN

        # ---- strict (clock_offset 0): every fix a future stamp, with the offset named
        self.assertTrue(g.rec.wait_for(lambda: rosout.find("onshore_strict", "future stamp (navigation stamps are"),
                                       10.0, what="the strict bridge's rejection reason"))
        line = rosout.find("onshore_strict", "future stamp (navigation stamps are")[-1]
        self.assertTrue(AHEAD.search(line), line)
        self.assertIn("clock_offset: auto", line)
        strict = g.rec.messages("strict")
        self.assertTrue(strict)
        self.assertEqual([p["source"] for _, p in strict if p["source"] == "autonomy"], [],
                         "the strict bridge never lets autonomy drive on future-stamped navigation")
        self.assertTrue(AHEAD.search(strict[-1][1].get("clock", "")), strict[-1][1])
        self.assertTrue(g.rec.wait_for(lambda: diag("girona500-strict"), 5.0, what="the strict bridge's /diagnostics"))
        rospy.loginfo(f"clock_offset_test: strict bridge: {line}")


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "clock_offset_check", ClockOffset, sys.argv)
