#!/usr/bin/env python3
"""rostest (issue 20): a bridge mission against sim_vehicle_node's COLA2 vehicle side.

This node answers the vehicle's teleoperation heartbeat ("N ok" -> "N+1 ack") as the station
on shore would. Checked: the mission completes with no recovery action on
``safety_supervisor/status``; COLA2's controller co-publishes on the vehicle's setpoints topic
at 10 Hz framed ``girona500/base_link``; ``captain/captain_status`` comes at about 2 Hz;
the Trigger services answer; the captain records the caller of
``enable_external_mission`` and, when an ABORT ends that mission, calls ``<caller>/disable``."""
from __future__ import annotations

import sys
import threading
import unittest

import rospy
import rostest

from rostest_helpers import BridgeGraph, call_trigger

from g500_onshore.interfaces import rospy_class

SP = "/girona500/controller/thruster_setpoints"


class Cola2Vehicle(unittest.TestCase):
    def test_mission_against_cola2_vehicle(self) -> None:
        from std_msgs.msg import String
        from std_srvs.srv import Trigger, TriggerResponse

        rospy.init_node("cola2_vehicle_test")
        g = BridgeGraph()
        g.rec.add(SP, rospy_class("Setpoints"), "vehicle_sp",
                  skip_callers=tuple(n for n in ("/onshore",)))
        g.rec.add("/girona500/safety_supervisor/status", rospy_class("SafetySupervisorStatus"), "safety")
        g.rec.add("/girona500/captain/captain_status", rospy_class("CaptainStatus"), "captain")
        answer = rospy.Publisher("/girona500/input_to_teleoperation/ack", String, queue_size=10)
        beats: list[str] = []

        def on_beat(msg: String) -> None:
            beats.append(msg.data)
            n = int(msg.data.split()[0])
            answer.publish(String(data=f"{n + 1} ack"))

        rospy.Subscriber("/girona500/teleoperation/ack", String, on_beat, queue_size=10)
        disabled = threading.Event()

        def on_disable(_req) -> TriggerResponse:
            disabled.set()
            return TriggerResponse(success=True, message="paused")

        rospy.Service("~disable", Trigger, on_disable)

        def done():
            p = g.last_progress()
            return p is not None and p.get("phase") == "done"

        g.rec.wait_for(done, 300.0, 140.0, what="the mission to complete")
        levels = [m.recovery_action.error_level for _, m in g.rec.messages("safety")]
        self.assertTrue(levels, "safety_supervisor/status published")
        self.assertEqual(max(levels), 0, "no recovery action during the mission")
        self.assertGreater(len(beats), 100, "the heartbeat beats each second")
        # COLA2's controller co-published framed girona500/base_link at 10 Hz of simulated time
        own = [m for _, m in g.rec.messages("vehicle_sp") if m.header.frame_id == "girona500/base_link"]
        span = own[-1].header.stamp.to_sec() - own[0].header.stamp.to_sec()
        self.assertAlmostEqual((len(own) - 1) / span, 10.0, delta=1.0)
        bridge = {f for _, _, f, _ in g.setpoints()}
        self.assertIn("girona500/onshore/safety", bridge)            # the bridge's frame outranks it
        cap = g.rec.messages("captain")
        span = cap[-1][1].header.stamp.to_sec() - cap[0][1].header.stamp.to_sec()
        self.assertAlmostEqual((len(cap) - 1) / span, 2.0, delta=0.3)
        self.assertEqual(cap[-1][1].state, 0)                         # IDLE
        # services: thrusters off and on again; the external mission records its caller
        self.assertTrue(call_trigger("/girona500/controller/disable_thrusters")[0])
        self.assertTrue(call_trigger("/girona500/controller/enable_thrusters")[0])
        ok, msg = call_trigger("/girona500/captain/enable_external_mission")
        self.assertTrue(ok, msg)
        g.rec.wait_for(lambda: g.rec.last("captain")[1].state == 5, 5.0, what="captain EXTERNALMISSION")
        self.assertIn(rospy.get_name(), g.rec.last("captain")[1].message)   # the caller recorded
        # the scheduled ABORT ends it: the captain calls <this node>/disable
        g.rec.wait_for(disabled.is_set, 200.0, 60.0, what="the captain's call of our disable")
        g.rec.wait_for(lambda: g.rec.last("safety")[1].recovery_action.error_level == 2, 5.0,
                       what="ABORT on safety_supervisor/status")
        self.assertEqual(g.rec.last("captain")[1].state, 0)


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "cola2_vehicle_check", Cola2Vehicle, sys.argv)
