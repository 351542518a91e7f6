#!/usr/bin/env python3
"""rostest: the link emulator's delay, loss and outage on the navigation relay, and the
setpoint relay shore -> vehicle, with the COLA2 type and md5sum kept."""
from __future__ import annotations

import statistics
import sys
import unittest

import rospy
import rostest

from rostest_helpers import Recorder

from g500_onshore.interfaces import msg_definition, rospy_class
from g500_onshore.ros.convert import navsts_to_sample, to_sec, values_to_setpoints

NAV = "/girona500/navigator/navigation"
SHORE_NAV = "/shore/girona500/navigator/navigation"
SHORE_SP = "/shore/girona500/controller/thruster_setpoints"


class LinkEmulator(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("link_emulator_test")
        cls.rec = Recorder()
        NavSts = rospy_class("NavSts")
        cls.rec.add(NAV, NavSts, "vehicle")
        cls.rec.add(SHORE_NAV, NavSts, "shore")
        cls.pub = rospy.Publisher(SHORE_SP, rospy_class("Setpoints"), queue_size=10)

    def test_1_navigation_relay(self) -> None:
        rec = self.rec
        rec.wait_for(lambda: rec.messages("shore"), 20.0, what="relayed NavSts")
        hdr = rec.headers["shore"]
        self.assertEqual(hdr["type"], "cola2_msgs/NavSts")
        self.assertEqual(hdr["md5sum"], msg_definition("NavSts")[1])
        rec.wait_until(22.0)
        shore = [(t, to_sec(m.header.stamp)) for t, m in rec.messages("shore")]
        vehicle = [to_sec(m.header.stamp) for _, m in rec.messages("vehicle")]
        delays = [t - s for t, s in shore]
        self.assertAlmostEqual(statistics.median(delays), 0.2, delta=0.04, msg=f"delay median of {delays[:20]}")
        stamps = {round(s, 3) for _, s in shore}
        in_outage = [s for s in stamps if 10.0 <= s < 15.0]
        self.assertEqual(in_outage, [], "nothing sent during the outage may arrive")
        # loss 20 % over the messages sent outside the outage, with the publisher already connected
        first = min(stamps)
        sent = [s for s in vehicle if first <= s <= 21.0 and not 10.0 <= s < 15.0]
        got = [s for s in stamps if s <= 21.0]
        ratio = len(got) / len(sent)
        self.assertGreater(ratio, 0.65, f"{len(got)} of {len(sent)} delivered")
        self.assertLess(ratio, 0.92, f"{len(got)} of {len(sent)} delivered: no loss?")

    def test_2_setpoints_relay(self) -> None:
        rec = self.rec
        t0, m0 = rec.wait_for(lambda: rec.last("vehicle"), 10.0, what="NavSts")
        x0 = navsts_to_sample(m0).north
        t = rospy.get_time()
        end = t + 8.0
        while t < end:
            self.pub.publish(values_to_setpoints([-0.6, -0.6, 0.0, 0.0, 0.0], t, "open_loop"))
            t = rec.wait_until(t + 0.1)
        s = navsts_to_sample(rec.last("vehicle")[1])
        self.assertGreater(s.north - x0, 1.0, "setpoints relayed to the vehicle move it (some are lost)")


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "link_emulator", LinkEmulator, sys.argv)
