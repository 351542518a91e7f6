#!/usr/bin/env python3
"""rostest (issue 20, the bridge's side): the bridge against sim_vehicle_node's COLA2 vehicle
side, in the output mode ``~mode`` (setpoints | body_force).

Mission (``~emergency_at`` < 0): the default mission completes; cross-track RMSE of the TRUE
position within ``~rmse_bar``; no recovery action on ``safety_supervisor/status``; the bridge
answered the heartbeat (its progress' ``heartbeat_age`` stays below 1.5 s: the vehicle's 60 s
rule never fires); the bridge in charge for at least ``~share_bar`` of the vehicle's control
cycles during the mission:

* setpoints: at each of the vehicle controller's 10 Hz messages, the setpoints in force
  (a replica of COLA2's selector, ``vehicle/cola2/selector.py``, fed every message seen on
  the vehicle's topic: the bridge's at their arrival, the vehicle's at their stamp) are the
  bridge's;
* body_force: at each of the vehicle controller's cycles, the request it merged (its
  ``controller/merged_body_force_req``, as COLA2's controller publishes it) was the bridge's
  (``goal.requester``, config/bridge.yaml's ``output.body_force.requester``). Beside it, as
  this test node saw them: the cycles at which the newest bridge request it had received
  was younger than 0.3 s by its stamp (a node short of CPU receives late, so this reads low).

Emergency (``~emergency_at`` = t): the vehicle raises EMERGENCY_SURFACE at t (its
``~safety_events``). Take-over: the first vehicle cycle from which on the setpoints in force
(the selector replica, sampled just before each vehicle cycle) are the vehicle's "safety"
ones; it must come within ``~takeover_bar`` of t and last to the end of the test; the bridge
reports it (``vehicle_recovery`` on its progress), never drives autonomy again, and its
resume service is refused while the action stands. Prints ``COLA2_RESULT ...`` figures.

``~mission_like`` (a mission YAML, optional): the mission the bridge flies (its latched
``onshore/mission``) has that file's waypoints within 1 cm — the launch gave the bridge a
COLA2 mission in latitude/longitude stating no origin, which it read about the navigator's
``NavSts.origin``.

The mission also fails on any navigation the bridge rejected as stale or future-stamped (its
``/diagnostics`` counters; issue 21: the lockstep covers the whole loop).
"""
from __future__ import annotations

import math
import sys
import unittest

import numpy as np
import rospy
import rostest

from rostest_helpers import BridgeGraph, call_trigger

from g500_onshore.interfaces import rospy_class
from g500_onshore.ros.convert import to_sec
from g500_onshore.trials.indicators import table4
from g500_onshore.vehicle.cola2.selector import SetpointsSelector

VEHICLE_SP = "/girona500/controller/thruster_setpoints"
VEHICLE_BF = "/girona500/controller/body_force_req"
VEHICLE_MERGED = "/girona500/controller/merged_body_force_req"
BRIDGE_FRAMES = ("girona500/onshore/safety", "open_loop")


def selector_trace(messages, since: float = -math.inf):
    """Replay the vehicle's topic through a selector replica: [(vehicle cycle time, frame in
    force just before the cycle's own messages)] for the vehicle's cycles after ``since``."""
    events = []
    for t_rx, m in messages:
        f = m.header.frame_id
        t = to_sec(m.header.stamp) if f not in BRIDGE_FRAMES else t_rx
        events.append((t, f, tuple(m.setpoints)))
    events.sort(key=lambda e: e[0])
    sel, trace = SetpointsSelector(), []
    for t, f, v in events:
        # at each vehicle cycle, before its own messages (controller, emergency surface) enter:
        # what held the thrusters since the previous cycle
        if f not in BRIDGE_FRAMES and t >= since and (not trace or t > trace[-1][0]):
            trace.append((t, sel.frame_in_force(t - 1e-6)))
        sel.accept(t, f, v)
    return trace


def _mode_flown() -> str:
    import os

    return (f"the mode flown (load average {os.getloadavg()[0]:.1f}: body_force falls back to setpoints when the "
            f"navigation's age on arrival, 90th percentile, exceeds output.body_force.max_transit; a busy machine "
            f"adds its scheduling delay to the link's)")


class Cola2Bridge(unittest.TestCase):
    def test_cola2_bridge(self) -> None:
        rospy.init_node("cola2_bridge_test")
        mode = rospy.get_param("~mode")
        emergency_at = float(rospy.get_param("~emergency_at", -1.0))
        wall = float(rospy.get_param("~wall_timeout", 150.0))
        g = BridgeGraph(setpoints_topic=rospy.get_param("~setpoints_topic", VEHICLE_SP))
        g.rec.add(VEHICLE_SP, rospy_class("Setpoints"), "vehicle_sp")
        g.rec.add(VEHICLE_BF, rospy_class("BodyForceReq"), "bf")
        g.rec.add(VEHICLE_MERGED, rospy_class("BodyForceReq"), "merged")
        g.rec.add("/girona500/safety_supervisor/status", rospy_class("SafetySupervisorStatus"), "safety")
        like = rospy.get_param("~mission_like", "")
        if like:
            self._same_mission(like)
        if emergency_at >= 0.0:
            self._emergency(g, mode, emergency_at, wall)
        else:
            self._mission(g, mode, wall)

    def _same_mission(self, path: str) -> None:
        import json

        from std_msgs.msg import String

        from g500_onshore.gnc.coverage import mission_waypoints
        from g500_onshore.params import load_mission, parse_mission

        msg = rospy.wait_for_message("/girona500/onshore/mission", String, timeout=60.0)
        flown = mission_waypoints(parse_mission(json.loads(msg.data)))
        want = mission_waypoints(load_mission(path))
        self.assertEqual(len(flown), len(want), "the waypoints of the COLA2 mission")
        off = max(math.dist(a, b) for a, b in zip(flown, want))
        print(f"COLA2_RESULT latlon_mission_waypoint_offset={off:.6f}", flush=True)
        self.assertLess(off, 0.01, "the COLA2 mission read about the navigator's origin")

    # ------------------------------------------------------------------ the mission
    def _mission(self, g: BridgeGraph, mode: str, wall: float) -> None:
        from diagnostic_msgs.msg import DiagnosticArray

        max_time = float(rospy.get_param("~max_mission_time", 400.0))
        g.rec.add("/diagnostics", DiagnosticArray, "diag")

        def done():
            p = g.last_progress()
            return p is not None and p.get("phase") == "done"

        g.rec.wait_for(done, max_time + 60.0, wall, what="the mission to complete")
        progress = g.progress()
        auto = [p for _, p in progress if p.get("source") == "autonomy"]
        self.assertTrue(auto, "autonomy drove")
        t0 = auto[0]["t"]
        t1 = next(p["t"] for _, p in progress if p.get("phase") == "done")
        modes = {p.get("output_mode") for p in auto}
        self.assertEqual(modes, {mode}, _mode_flown())
        # cross-track error of the true position to the leg in force (as mission_test.py)
        e = g.leg_errors()[1]
        ind = table4(np.array(e))
        # who was in charge at the vehicle's control cycles during the mission
        if mode == "setpoints":
            trace = [(t, f) for t, f in selector_trace(g.rec.messages("vehicle_sp"), t0) if t <= t1]
            share = sum(f in BRIDGE_FRAMES for _, f in trace) / max(1, len(trace))
            n_cycles = len(trace)
        else:
            from g500_onshore.params import load_bridge

            me = load_bridge().output.body_force.requester
            merged = [(to_sec(m.header.stamp), m.goal.requester) for _, m in g.rec.messages("merged")]
            merged = [(t, who) for t, who in merged if t0 <= t <= t1]
            share = sum(who == me for _, who in merged) / max(1, len(merged))
            n_cycles = len(merged)
            ticks = [to_sec(m.header.stamp) for _, m in g.rec.messages("vehicle_sp")
                     if m.header.frame_id == "girona500/base_link"]
            ticks = [t for t in ticks if t0 <= t <= t1]
            reqs = sorted((t_rx, to_sec(m.header.stamp)) for t_rx, m in g.rec.messages("bf"))
            rx = np.array([r for r, _ in reqs])
            stamps = np.maximum.accumulate(np.array([s for _, s in reqs])) if reqs else np.array([])
            fresh = 0
            for t in ticks:
                i = int(np.searchsorted(rx, t, side="right")) - 1
                fresh += i >= 0 and t - stamps[i] <= 0.3
            seen_share = fresh / max(1, len(ticks))
            self.assertTrue(reqs, "the bridge sent BodyForceReq")
            m = g.rec.messages("bf")[-1][1]
            self.assertEqual((m.goal.priority, m.disable_axis.roll, m.disable_axis.pitch), (10, True, True))
        # issue 21: in lockstep no fix is stale or future-stamped in simulated time
        rejected = {kv.key: kv.value for _, m in g.rec.messages("diag") for st in m.status
                    if st.name == "g500_onshore: bridge node" for kv in st.values
                    if kv.key.startswith("navigation_rejected_") and ("stale" in kv.key or "future" in kv.key)}
        rejected = {k: v for k, v in rejected.items() if str(v) not in ("0", "0.0")}
        levels = [m.recovery_action.error_level for _, m in g.rec.messages("safety")]
        hb = [p.get("heartbeat_age") for _, p in progress if t0 <= p["t"] <= t1]
        hb_max = max((h for h in hb if isinstance(h, (int, float))), default=math.inf)
        print(f"COLA2_RESULT mode={mode} mission_time={t1 - t0:.1f} rmse={ind['rmse']:.4f} "
              f"max_abs={ind['max_abs']:.3f} samples={ind['samples']} bridge_share={share:.4f} "
              f"cycles={n_cycles} max_recovery={max(levels) if levels else None} heartbeat_age_max={hb_max:.2f} "
              f"stale_future={rejected or 0}"
              + (f" fresh_as_received_here={seen_share:.4f}" if mode == "body_force" else ""),
              flush=True)
        rospy.loginfo(f"cola2_bridge_test: {mode}: rmse {ind['rmse']:.4f} m, in charge {share:.1%} of "
                      f"{n_cycles} vehicle cycles, mission {t1 - t0:.1f} s")
        self.assertFalse(rejected, "navigation rejected as stale/future-stamped")
        self.assertTrue(levels, "safety_supervisor/status published")
        self.assertEqual(max(levels), 0, "no recovery action raised")
        self.assertLess(hb_max, 1.5, "the bridge answered the heartbeat all along")
        self.assertGreater(ind["samples"], 100)
        self.assertLessEqual(ind["rmse"], float(rospy.get_param("~rmse_bar")), f"RMSE {ind['rmse']:.4f} m")
        self.assertGreaterEqual(share, float(rospy.get_param("~share_bar", 0.95)), f"bridge share {share:.3f}")

    # ------------------------------------------------------------------ the emergency surface
    def _emergency(self, g: BridgeGraph, mode: str, t_ev: float, wall: float) -> None:
        bar = float(rospy.get_param("~takeover_bar"))
        g.rec.wait_for(lambda: g.autonomy_active() or bool(g.rec.messages("bf")), t_ev, wall,
                       what="autonomy driving before the emergency")
        g.rec.wait_for(lambda: rospy.get_time() >= t_ev + 10.0, t_ev + 20.0, wall, what="10 s of emergency")
        ok, msg = call_trigger("/onshore/resume")
        g.rec.wait_for(lambda: rospy.get_time() >= t_ev + 13.0, t_ev + 20.0, wall, what="3 s more")
        t_end = rospy.get_time()
        before = [p for _, p in g.progress() if p["t"] < t_ev and p.get("source") == "autonomy"]
        self.assertTrue(before, "autonomy drove before the emergency")
        self.assertEqual({p.get("output_mode") for p in before}, {mode}, _mode_flown())
        trace = selector_trace(g.rec.messages("vehicle_sp"), t_ev)
        not_safety = [t for t, f in trace if f != "safety"]
        after = [t for t, _ in trace if not not_safety or t > not_safety[-1]]
        self.assertTrue(after, "the vehicle's safety setpoints took the thrusters")
        takeover = after[0] - t_ev
        progress = [p for _, p in g.progress() if p["t"] > t_ev + bar]
        drove = [p for p in progress if p.get("source") == "autonomy" or p.get("sent") not in ("nothing", None)]
        reported = [p for p in progress if "EMERGENCY_SURFACE" in (p.get("vehicle_recovery") or "")]
        print(f"COLA2_RESULT mode={mode} emergency_takeover={takeover:.2f} held_until={trace[-1][0]:.1f} "
              f"resume_refused={not ok} ({msg})", flush=True)
        rospy.loginfo(f"cola2_bridge_test: {mode}: emergency surface took the thrusters {takeover:.2f} s after "
                      f"it was raised; resume: {msg}")
        self.assertLessEqual(takeover, bar, f"take-over {takeover:.2f} s")
        self.assertGreater(trace[-1][0], t_end - 1.0, "held for as long as it lasts")
        self.assertFalse(drove, f"the bridge drove after the emergency: {drove[:1]}")
        self.assertTrue(reported and len(reported) > 0.9 * len(progress), "the bridge reports it")
        self.assertFalse(ok, f"resume refused while the action stands ({msg})")
        self.assertIn("abort", msg)


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "cola2_bridge_check", Cola2Bridge, sys.argv)
