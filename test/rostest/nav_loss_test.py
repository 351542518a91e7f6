#!/usr/bin/env python3
"""rostest (c): navigation stops mid-mission -> all setpoints zero within nav_timeout + one
cycle and a reason is published; autonomy does not come back by itself; resume restores it."""
from __future__ import annotations

import sys
import unittest

import rospy
import rostest

from rostest_helpers import BridgeGraph, call_trigger, is_zero

from g500_onshore.ros.convert import to_sec

SHORE_NAV = "/shore/girona500/navigator/navigation"
SHORE_SP = "/shore/girona500/controller/thruster_setpoints"
CYCLE = 0.1
SLACK = 0.05  # clock step + delivery in simulated time


class NavLoss(unittest.TestCase):
    def test_navigation_loss(self) -> None:
        rospy.init_node("nav_loss_test")
        start = float(rospy.get_param("~outage_start"))
        duration = float(rospy.get_param("~outage_duration"))
        nav_timeout = float(rospy.get_param("~nav_timeout"))
        g = BridgeGraph(setpoints_topic=SHORE_SP, navigation_topic=SHORE_NAV)
        g.wait_autonomy(after=start - 10.0, sim_timeout=40.0)
        self.assertLess(rospy.get_time(), start, "autonomy must be running before the outage")
        g.rec.wait_until(start + nav_timeout + 3.0)
        nav = [(t, to_sec(m.header.stamp)) for t, m in g.rec.messages("nav")]
        # the relay drops by its own receive time, which may trail the stamp by a clock step:
        # a message stamped at the outage's very start may still pass
        before = [s for t, s in nav if s < start + SLACK]
        self.assertTrue(before, "navigation before the outage")
        last_stamp = max(before)
        self.assertFalse([s for _, s in nav if start + SLACK <= s < start + duration], "the outage cut navigation")
        bound = last_stamp + nav_timeout + CYCLE + SLACK
        sp = g.setpoints(start - 5.0)
        # autonomy drove until the navigation stopped
        self.assertTrue(any(not is_zero(v) for s, v, _, _ in sp if s < last_stamp))
        late = [(s, v) for s, v, _, _ in sp if s >= bound]
        self.assertTrue(late, "setpoints keep streaming after navigation is lost")
        nonzero = [(round(s, 2), v) for s, v in late if not is_zero(v)]
        self.assertEqual(nonzero, [], f"setpoints after {bound:.2f} s (last navigation {last_stamp:.2f} s "
                                      f"+ nav_timeout + one cycle) must be zero")
        first_zero = min(s for s, v, _, _ in sp if s > last_stamp and is_zero(v))
        reasons = [p.get("reason") for t, p in g.progress(last_stamp) if p["t"] >= first_zero]
        self.assertTrue(reasons and all(reasons), f"every withheld cycle says why: {reasons[:3]}")
        rospy.loginfo(f"nav_loss_test: last navigation {last_stamp:.2f} s, first zero setpoint {first_zero:.2f} s, "
                      f"reason {reasons[0]!r}")
        # navigation returns: autonomy stays off (latched) until resume
        back = start + duration
        g.rec.wait_until(back + 6.0)
        returned = [to_sec(m.header.stamp) for _, m in g.rec.messages("nav", back)]
        self.assertTrue([s for s in returned if s >= back], "navigation came back")
        # (zeros for output.zero_hold, then nothing: the vehicle's own controller holds, issue 20)
        after = g.setpoints(back)
        self.assertTrue(all(is_zero(v) for _, v, _, _ in after),
                        "autonomy must not resume by itself after a navigation loss")
        later = [p for _, p in g.progress(back) if p["t"] >= back]
        self.assertTrue(later and all(p.get("source") != "autonomy" for p in later),
                        "autonomy must not resume by itself after a navigation loss")
        ok, message = call_trigger("/onshore/resume")
        self.assertTrue(ok, message)
        t_resume = rospy.get_time()
        g.rec.wait_for(lambda: any(not is_zero(v) for _, v, _, _ in g.setpoints(t_resume)), 3.0,
                       what="autonomy after the resume service")


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "nav_loss_check", NavLoss, sys.argv)
