#!/usr/bin/env python3
"""rostest: the bridge's RViz topics on a live simulated mission (issue 13, SPEC section 11).

Checks every topic of the operator's view: its type, its frames, the odometry against the
ground truth within the filter's own uncertainty, a marker per waypoint (sphere and number),
the active target highlighted, the track growing, and /tf carrying world_ned -> the bridge's
own base_link (never the vehicle's girona500/base_link).
"""
from __future__ import annotations

import math
import sys
import unittest

import rospy
import rostest

from rostest_helpers import BridgeGraph

from g500_onshore.ros.convert import to_sec

WORLD, BASE = "world_ned", "girona500/onshore/base_link"


class Viz(unittest.TestCase):
    def test_viz_topics(self) -> None:
        rospy.init_node("viz_test")
        from nav_msgs.msg import Odometry, Path
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import MarkerArray

        from g500_onshore.interfaces import rospy_class

        g = BridgeGraph()
        rec = g.rec
        rec.add("/girona500/onshore/odometry", Odometry, "odom")
        rec.add("/tf", TFMessage, "tf")
        rec.add("/girona500/onshore/markers", MarkerArray, "markers")
        rec.add("/girona500/onshore/track", Path, "track")
        rec.add("/girona500/sim/ground_truth", rospy_class("NavSts"), "truth_viz")
        t0 = g.wait_autonomy(sim_timeout=60.0)
        rec.wait_for(lambda: len(rec.messages("track")) >= 3, 60.0, 90.0, what="three track messages")
        rec.wait_until(t0 + 30.0, wall_timeout=90.0)

        # --- types (the publishers' connection headers) and frames
        for key, typ in (("odom", "nav_msgs/Odometry"), ("tf", "tf2_msgs/TFMessage"),
                         ("markers", "visualization_msgs/MarkerArray"), ("track", "nav_msgs/Path")):
            self.assertEqual(rec.headers[key]["type"], typ, key)
        self.assertEqual(rec.headers["markers"].get("latching"), "1", "markers are latched")
        odoms = [m for _, m in rec.messages("odom")]
        self.assertGreater(len(odoms), 100)
        for m in odoms:
            self.assertEqual((m.header.frame_id, m.child_frame_id), (WORLD, BASE))
        tf_children = {(t.header.frame_id, t.child_frame_id) for _, m in rec.messages("tf") for t in m.transforms}
        self.assertIn((WORLD, BASE), tf_children)
        self.assertNotIn("girona500/base_link", {c for _, c in tf_children})

        # --- the odometry is the filter's estimate: near the truth, within its own uncertainty
        truth = sorted((to_sec(m.header.stamp), m) for _, m in rec.messages("truth_viz"))
        tt = [t for t, _ in truth]
        import bisect
        checked = 0
        for m in odoms[20:]:
            t = to_sec(m.header.stamp)
            i = bisect.bisect_left(tt, t)
            if i >= len(tt) or abs(tt[i] - t) > 0.06:
                continue
            tr = truth[i][1]
            p = m.pose.pose.position
            cov = m.pose.covariance
            for val, ref, var in ((p.x, tr.position.north, cov[0]), (p.y, tr.position.east, cov[7]),
                                  (p.z, tr.position.depth, cov[14])):
                self.assertTrue(var > 0.0 and math.isfinite(var))
                # 5 sigma of the filter plus what the vehicle moves in one navigation period
                self.assertLess(abs(val - ref), 5.0 * math.sqrt(var) + 0.1)
            q = m.pose.pose.orientation
            yaw = 2.0 * math.atan2(q.z, q.w)
            self.assertAlmostEqual(q.x, 0.0)
            self.assertAlmostEqual(q.y, 0.0)
            dyaw = (yaw - tr.orientation.yaw + math.pi) % (2 * math.pi) - math.pi
            self.assertLess(abs(dyaw), 5.0 * math.sqrt(cov[35]) + 0.02)
            checked += 1
        self.assertGreater(checked, 50, "odometry samples matched with the ground truth")

        # --- markers: the whole mission, numbered, the active target highlighted
        n = int(g.last_progress()["n_waypoints"])
        arrays = [m for _, m in rec.messages("markers")]
        last = arrays[-1]
        by_ns: dict[str, list] = {}
        for mk in last.markers:
            self.assertEqual(mk.header.frame_id, WORLD)
            by_ns.setdefault(mk.ns, []).append(mk)
        self.assertEqual(sorted(mk.id for mk in by_ns["acceptance"]), list(range(n)))
        self.assertEqual(sorted(mk.text for mk in by_ns["labels"]), sorted(str(i + 1) for i in range(n)))
        self.assertEqual(len(by_ns["coverage"][0].points), 5, "closed rectangle")
        active = int(g.last_progress()["active_waypoint"])
        alphas = {mk.id: mk.color.a for mk in by_ns["acceptance"]}
        self.assertGreater(alphas[active], max(a for i, a in alphas.items() if i != active))
        self.assertEqual(len(by_ns["active_leg"][0].points), 2)

        # --- the track grows, in world_ned
        lengths = [len(m.poses) for _, m in rec.messages("track")]
        self.assertGreater(lengths[-1], lengths[0])
        self.assertTrue(all(m.header.frame_id == WORLD for _, m in rec.messages("track")))


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "viz_check", Viz, sys.argv)
