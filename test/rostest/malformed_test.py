#!/usr/bin/env python3
"""rostest (e): malformed inputs are ignored with a warning and the nodes keep running."""
from __future__ import annotations

import math
import sys
import unittest

import rospy
import rostest
from sensor_msgs.msg import Joy

from rostest_helpers import BridgeGraph, RosoutWatch, is_zero

from g500_onshore.interfaces import rospy_class
from g500_onshore.ros.convert import to_stamp, values_to_setpoints

NAV = "/girona500/navigator/navigation"
SP = "/girona500/controller/thruster_setpoints"


class Malformed(unittest.TestCase):
    def test_malformed_inputs(self) -> None:
        rospy.init_node("malformed_test")
        log = RosoutWatch()
        g = BridgeGraph()
        joy = rospy.Publisher("/girona500/joy", Joy, queue_size=10)
        nav = rospy.Publisher(NAV, rospy_class("NavSts"), queue_size=10)
        sp = rospy.Publisher(SP, rospy_class("Setpoints"), queue_size=10)
        g.wait_autonomy(after=10.0, sim_timeout=40.0)
        g.rec.wait_for(lambda: joy.get_num_connections() and nav.get_num_connections() >= 2
                       and sp.get_num_connections() >= 2, 10.0, what="subscribers of the test publishers")
        t0 = rospy.get_time()
        for i in range(5):
            now = rospy.get_time()
            # Joy with too few axes (the mapping needs 5) pressing take-control, and a NaN axis
            joy.publish(Joy(axes=[0.5, 1.0], buttons=[1, 0]))
            j = Joy(axes=[0.0, math.nan, 0.0, 0.0, 0.0, 0.0], buttons=[0] * 4)
            j.header.stamp = to_stamp(now)
            joy.publish(j)
            # NavSts with a NaN position, and one marked invalid (lat = lon = 0), at the current time
            _, last = g.rec.last("nav")
            bad = rospy_class("NavSts")()
            bad.deserialize(_serialize(last))
            bad.header.stamp = to_stamp(now)
            bad.position.north = math.nan
            nav.publish(bad)
            inv = rospy_class("NavSts")()
            inv.deserialize(_serialize(last))
            inv.header.stamp = to_stamp(now + 0.001)
            inv.global_position.latitude = inv.global_position.longitude = 0.0
            inv.position.north += 30.0
            nav.publish(inv)
            # Setpoints of the wrong length and with NaN, straight to the vehicle
            sp.publish(values_to_setpoints([0.5, 0.5, 0.5], now, "open_loop"))
            sp.publish(values_to_setpoints([math.nan, 0.0, 0.0, 0.0, 0.0], now, "open_loop"))
            g.rec.wait_until(now + 0.3)
        g.rec.wait_sim(3.0)

        def warned(node, *words):
            return [m for m in log.find(node, "") if all(w in m for w in words)]

        joy_w = ("joystick message ignored",)
        nav_w = ("navigation message ignored", "non-finite")
        sp_w = ("ignored setpoints",)
        g.rec.wait_for(lambda: warned("onshore", *joy_w) and warned("onshore", *nav_w)
                       and warned("navigator", *sp_w), 5.0, what="warnings on /rosout")
        self.assertTrue(warned("onshore", *joy_w), log.find("onshore", ""))
        self.assertTrue(warned("onshore", *nav_w), log.find("onshore", ""))
        self.assertTrue(warned("navigator", *sp_w), log.find("navigator", ""))
        # the nodes keep running: the stream goes on, autonomy still drives, NavSts still flows
        t1 = rospy.get_time()
        g.rec.wait_sim(3.0)
        later = g.setpoints(t1)
        self.assertGreaterEqual(len(later), 27, "setpoints keep streaming at 10 Hz")
        self.assertTrue(all(f != "open_loop" for _, _, f, _ in later), "a malformed joystick never takes control")
        self.assertTrue(any(not is_zero(v) for _, v, _, _ in later), "autonomy keeps driving")
        self.assertGreaterEqual(len(g.rec.messages("truth", t1)), 50, "the sim vehicle keeps publishing")
        rospy.loginfo("malformed_test: warnings: %s", log.find("", "ignored")[:6])
        self.assertLess(t0, t1)


def _serialize(msg) -> bytes:
    import io

    b = io.BytesIO()
    msg.serialize(b)
    return b.getvalue()


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "malformed_check", Malformed, sys.argv)
