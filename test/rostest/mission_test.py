#!/usr/bin/env python3
"""rostest (f): a whole mission through ROS (sim vehicle [+ link emulator] + bridge), judged as
the headless simulator judges it: Table 4 indicators of the cross-track error (Eq. 16) of the
TRUE position (ground truth) relative to the active leg, at the navigation instants while
autonomy tracks a leg; depth RMS from the first time the mission depth is reached.

Lockstep (issue 14): the simulated clock never runs ahead of the bridge, so a busy machine
must not make the bridge stop for reasons the scenario did not cause: no safety stop after
the mission started, and no navigation rejected as stale or future-stamped (the bridge's
``/diagnostics`` counters)."""
from __future__ import annotations

import sys
import unittest

import numpy as np
import rospy
import rostest

from rostest_helpers import BridgeGraph

from g500_onshore.ros.convert import to_sec
from g500_onshore.trials.indicators import depth_indicators, table4


class Mission(unittest.TestCase):
    def test_mission(self) -> None:
        rospy.init_node("mission_test")
        rmse_bar = float(rospy.get_param("~rmse_bar"))
        max_time = float(rospy.get_param("~max_mission_time"))
        depth_bar = float(rospy.get_param("~depth_rmse_bar", -1.0))
        wall = float(rospy.get_param("~wall_timeout", 150.0))
        g = BridgeGraph(setpoints_topic=rospy.get_param("~setpoints_topic",
                                                        "/girona500/controller/thruster_setpoints"))
        from diagnostic_msgs.msg import DiagnosticArray

        g.rec.add("/diagnostics", DiagnosticArray, "diag")

        def done():
            p = g.last_progress()
            return p is not None and p.get("phase") == "done"

        g.rec.wait_for(done, max_time + 30.0, wall, what="the mission to complete")
        progress = g.progress()
        auto = [p for _, p in progress if p.get("source") == "autonomy"]
        self.assertTrue(auto, "autonomy drove")
        t_start = auto[0]["t"]
        t_done = next(p["t"] for _, p in progress if p.get("phase") == "done")
        mission_time = t_done - t_start
        # the leg in force at each ground-truth instant (rostest_helpers.BridgeGraph.leg_errors)
        dt_, e, de = g.leg_errors()
        ind = table4(np.array(e))
        dep = depth_indicators(np.array(dt_), np.array(de))
        sat = sum(bool(p.get("saturated")) for p in auto) / len(auto)
        rospy.loginfo(f"mission_test: completed in {mission_time:.1f} s, rmse {ind['rmse']:.4f} m, mae "
                      f"{ind['mae']:.4f} m, sd {ind['sd']:.4f} m, max {ind['max_abs']:.3f} m over {ind['samples']} "
                      f"samples; depth rmse {dep['depth_rmse']}; saturated {sat:.1%}")
        p99 = [kv.value for _, m in g.rec.messages("diag") for st in m.status
               if st.name == "g500_onshore: bridge node" for kv in st.values if kv.key == "cycle_ms_p99"]
        rospy.loginfo(f"mission_test: bridge cycle p99 {p99[-1] if p99 else '?'} ms (wall, in the node)")
        print(f"MISSION_RESULT mission_time={mission_time:.1f} rmse={ind['rmse']:.4f} mae={ind['mae']:.4f} "
              f"sd={ind['sd']:.4f} max_abs={ind['max_abs']:.4f} samples={ind['samples']} "
              f"depth_rmse={dep['depth_rmse']}", flush=True)
        stops = [p for _, p in progress if t_start <= p["t"] < t_done and p.get("source") in ("safety", "stop")]
        self.assertFalse(stops, f"{len(stops)} safety cycles during the mission, first: "
                                f"{stops[0].get('reason') if stops else ''}")
        rejected = {kv.key: kv.value for _, m in g.rec.messages("diag") for st in m.status
                    if st.name == "g500_onshore: bridge node" for kv in st.values
                    if kv.key.startswith("navigation_rejected_") and ("stale" in kv.key or "future" in kv.key)}
        self.assertFalse({k: v for k, v in rejected.items() if str(v) not in ("0", "0.0")},
                         "navigation rejected as stale/future-stamped")
        self.assertGreater(ind["samples"], 100)
        self.assertLessEqual(mission_time, max_time, f"mission time {mission_time:.1f} s")
        self.assertLessEqual(ind["rmse"], rmse_bar, f"cross-track RMSE {ind['rmse']:.4f} m")
        self._check_spoofers(g, list(rospy.get_param("~spoofers", [])))
        if depth_bar > 0:
            self.assertTrue(dep["depth_reached"], "mission depth reached")
            self.assertLessEqual(dep["depth_rmse"], depth_bar, f"depth RMS {dep['depth_rmse']:.3f} m")

    def _check_spoofers(self, g: "BridgeGraph", spoofers: list) -> None:
        """Issue 21: every fix of each stranger was ignored (the bridge's count of its messages
        against what this node saw of them), and the stranger is named on /diagnostics."""
        if not spoofers:
            return
        seen: dict = {}
        for _, m in g.rec.messages("nav"):
            who = (getattr(m, "_connection_header", None) or {}).get("callerid", "")
            seen[who] = seen.get(who, 0) + 1
        access = [{kv.key: kv.value for kv in st.values} for _, m in g.rec.messages("diag") for st in m.status
                  if st.name == "g500_onshore: navigation access"]
        self.assertTrue(access, "a navigation access status on /diagnostics")
        last = access[-1]
        print(f"SPOOF_RESULT seen {seen} bridge {last}", flush=True)
        for s in spoofers:
            self.assertGreater(seen.get(s, 0), 100, f"{s} published (this node saw {seen})")
            ignored = int(float(last.get(f"ignored {s}", 0)))
            # the bridge hears none before it starts, and its last status is a second old
            self.assertGreaterEqual(ignored, 0.9 * seen[s], f"{s}: {ignored} ignored of {seen[s]} seen")
        self.assertEqual(last.get("allowed"), "/girona500/navigator")
        # the filter took nothing but the navigator's fixes: it publishes at 20 Hz of simulated
        # time (this node, short of CPU, may miss some of them: the bound is the clock's), and
        # each stranger adds as many again
        t_last = max(to_sec(m.header.stamp) for _, m in g.rec.messages("diag"))
        admitted = int(float(last.get("admitted", 0)))
        print(f"SPOOF_RESULT admitted {admitted} by t={t_last:.1f} s (the navigator: {20.0 * t_last + 21:.0f} at most)",
              flush=True)
        self.assertLessEqual(admitted, 20.0 * t_last + 21)


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "mission_check", Mission, sys.argv)
