#!/usr/bin/env python3
"""rostest (a), foundation: a NavSts and a Setpoints message travel between two nodes of this
package. The sim vehicle publishes NavSts; this node sends Setpoints and sees the NavSts
reflect the motion; both connections carry the COLA2 type names and md5sums."""
from __future__ import annotations

import sys
import unittest

import rospy
import rostest

from rostest_helpers import Recorder

from g500_onshore.interfaces import msg_definition, rospy_class
from g500_onshore.ros.convert import navsts_to_sample, values_to_setpoints

NAV = "/girona500/navigator/navigation"
SP = "/girona500/controller/thruster_setpoints"


class Foundation(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("foundation_test")
        cls.rec = Recorder()
        cls.rec.add(NAV, rospy_class("NavSts"), "nav")
        cls.pub = rospy.Publisher(SP, rospy_class("Setpoints"), queue_size=10, tcp_nodelay=True)

    def test_navsts_reflects_setpoints(self) -> None:
        rec = self.rec
        rec.wait_for(lambda: len(rec.messages("nav")) >= 5, 20.0, what="NavSts from the sim vehicle")
        hdr = rec.headers["nav"]
        self.assertEqual(hdr["type"], "cola2_msgs/NavSts")
        self.assertEqual(hdr["md5sum"], msg_definition("NavSts")[1])
        rec.wait_for(lambda: self.pub.get_num_connections() > 0, 10.0, what="the sim vehicle to subscribe Setpoints")
        t0, m0 = rec.last("nav")
        s0 = navsts_to_sample(m0)
        self.assertLess(abs(s0.u), 0.05, "vehicle should start at rest")
        # full-ahead on both surge thrusters (negative setpoints push forward, SPEC 4) at 10 Hz
        end = t0 + 10.0
        t = rospy.get_time()
        while t < end:
            self.pub.publish(values_to_setpoints([-0.6, -0.6, 0.0, 0.0, 0.0], t, "open_loop"))
            t = rec.wait_until(t + 0.1)
        s1 = navsts_to_sample(rec.last("nav")[1])
        self.assertGreater(s1.u, 0.3, f"surge speed after 10 s ahead: {s1.u}")
        self.assertGreater(s1.north - s0.north, 2.0, "the vehicle moved north (yaw 0)")
        # setpoints stop: older than 0.3 s means zero thrust, so the vehicle slows down
        rec.wait_sim(8.0)
        s2 = navsts_to_sample(rec.last("nav")[1])
        self.assertLess(s2.u, 0.5 * s1.u, f"stale setpoints must mean zero thrust (u {s1.u} -> {s2.u})")
        # the idle vehicle is ~81 N buoyant: it rises (depth decreases, floors at the surface)
        self.assertLessEqual(s2.w, 0.05)


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "foundation", Foundation, sys.argv)
