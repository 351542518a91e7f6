#!/usr/bin/env python3
"""rostest (d): joystick override. The test node is the operator's joystick driver
(sensor_msgs/Joy at 10 Hz of simulated time); its first message ever carries take-control
down, and the thrusters follow the stick within one cycle."""
from __future__ import annotations

import sys
import threading
import unittest

import rospy
import rostest
from sensor_msgs.msg import Joy

from rostest_helpers import BridgeGraph, call_trigger, is_zero

from g500_onshore.gnc.joystick import joystick_wrench
from g500_onshore.params import load_bridge
from g500_onshore.params import load_vehicle
from g500_onshore.vehicle.thrusters import ThrusterModel

CYCLE = 0.1
SLACK = 0.05  # clock step + delivery in simulated time


class JoyDriver(threading.Thread):
    """Publishes the current stick/button state every 0.1 s of simulated time while on."""

    def __init__(self, g: BridgeGraph) -> None:
        super().__init__(daemon=True)
        self.g = g
        self.pub = rospy.Publisher("/girona500/joy", Joy, queue_size=10, tcp_nodelay=True)
        self.lock = threading.Lock()
        self.axes = [0.0] * 8
        self.buttons = [0] * 12
        self.on = True
        self.alive = True
        self.sent: list[tuple[float, tuple, tuple]] = []

    def set(self, axes: dict | None = None, buttons: dict | None = None) -> float:
        """Change the state and publish at once (as joy_node does on a change); returns the time."""
        with self.lock:
            for i, v in (axes or {}).items():
                self.axes[i] = v
            for i, v in (buttons or {}).items():
                self.buttons[i] = v
            return self._send()

    def _send(self) -> float:
        msg = Joy(axes=list(self.axes), buttons=list(self.buttons))
        msg.header.stamp = rospy.Time.now()
        self.pub.publish(msg)
        t = rospy.get_time()
        self.sent.append((t, tuple(self.axes), tuple(self.buttons)))
        return t

    def run(self) -> None:
        t = rospy.get_time()
        while self.alive and not rospy.is_shutdown():
            with self.lock:
                if self.on:
                    self._send()       # autorepeat at 10 Hz
            try:
                t = self.g.rec.wait_until(t + 0.1)
            except AssertionError:
                return


class Joystick(unittest.TestCase):
    def test_joystick_override(self) -> None:
        rospy.init_node("joystick_test")
        g = BridgeGraph()
        settings = load_bridge().arbiter
        thr = ThrusterModel(load_vehicle().thrusters, saturation="priority")

        def expected(axes):
            return tuple(thr.allocate(joystick_wrench(axes, settings.joystick)).setpoints.tolist())

        g.wait_autonomy(after=10.0, sim_timeout=40.0)
        joy = JoyDriver(g)
        g.rec.wait_for(lambda: joy.pub.get_num_connections() > 0, 10.0, what="the bridge to subscribe Joy")
        g.rec.wait_sim(0.5)                      # the connection is up on both sides
        # ---- take control with the surge stick forward: the first joystick message ever
        # carries the press (the driver publishes on change; issue 14, item 1)
        t_take = joy.set(axes={1: 1.0}, buttons={0: 1})
        self.assertEqual(len(joy.sent), 1, "the press is the first joystick message")
        joy.start()                              # then autorepeat at 10 Hz
        want = expected(joy.axes)
        self.assertTrue(want[0] < -0.1 and want[1] < -0.1, f"forward = negative surge setpoints: {want}")

        def follows(since, target):
            return [s for s, v, f, _ in g.setpoints(since)
                    if f == "open_loop" and all(abs(a - b) < 0.02 for a, b in zip(v, target))]

        hit = g.rec.wait_for(lambda: follows(t_take, want), 2.0, what="setpoints following the stick")
        self.assertLessEqual(hit[0] - t_take, CYCLE + SLACK, f"joystick took {hit[0] - t_take:.3f} s")
        rospy.loginfo(f"joystick_test: take-over {hit[0] - t_take:.3f} s after the press")
        g.rec.wait_sim(0.5)
        joy.set(buttons={0: 0})
        # ---- move the stick: sway only
        t_move = joy.set(axes={1: 0.0, 0: -0.8})
        want2 = expected(joy.axes)
        self.assertGreater(abs(want2[4]), 0.1, want2)
        hit = g.rec.wait_for(lambda: follows(t_move, want2), 2.0, what="setpoints following the moved stick")
        self.assertLessEqual(hit[0] - t_move, CYCLE + SLACK, f"stick change took {hit[0] - t_move:.3f} s")
        rospy.loginfo(f"joystick_test: stick change followed after {hit[0] - t_move:.3f} s")
        g.rec.wait_sim(1.0)
        # ---- the joystick stops talking while it holds control
        with joy.lock:
            joy.on = False
            t_last = joy.sent[-1][0]
        timeout = float(rospy.get_param("~joy_timeout"))
        g.rec.wait_until(t_last + timeout + 2.0)
        bound = t_last + timeout + CYCLE + SLACK
        late = [(round(s, 2), v) for s, v, _, _ in g.setpoints(bound) if s >= bound]
        self.assertTrue(late)
        first_zero = min(s for s, v, _, _ in g.setpoints(t_last) if is_zero(v) and s > t_last)
        rospy.loginfo(f"joystick_test: last joystick message {t_last:.2f} s, first zero setpoint {first_zero:.2f} s")
        self.assertEqual([x for x in late if not is_zero(x[1])], [],
                         f"zero thrust from {bound:.2f} s (last joystick message {t_last:.2f} s + timeout)")
        # ---- autonomy does not come back by itself
        t_wait = rospy.get_time()
        g.rec.wait_sim(5.0)
        self.assertTrue(all(is_zero(v) for _, v, _, _ in g.setpoints(t_wait)), "autonomy stays off")
        self.assertFalse([p for _, p in g.progress(t_wait) if p.get("source") == "autonomy"])
        ok, message = call_trigger("/onshore/resume")
        self.assertTrue(ok, message)
        t_resume = rospy.get_time()
        g.rec.wait_for(lambda: [s for s, v, f, _ in g.setpoints(t_resume) if f != "open_loop" and not is_zero(v)],
                       3.0, what="autonomy after the resume service")
        joy.alive = False


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "joystick_check", Joystick, sys.argv)
