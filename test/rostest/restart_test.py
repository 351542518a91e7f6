#!/usr/bin/env python3
"""rostest: zero setpoints on shutdown; a restarted bridge comes back paused on the saved
waypoint and resumes from there on the resume service. The test node runs the bridge
(scripts/onshore_node) as a child process so that it can stop and restart it."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import rospy
import rostest

from rostest_helpers import BridgeGraph, RosoutWatch, call_trigger, is_zero

NODE = "/onshore_restart"
SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "onshore_node"


class Restart(unittest.TestCase):
    def _start_bridge(self) -> subprocess.Popen:
        self.logfile = tempfile.NamedTemporaryFile("w+", prefix="bridge_", suffix=".log", delete=False)
        p = subprocess.Popen([sys.executable, str(SCRIPT), f"__name:={NODE.lstrip('/')}"],
                             stdout=self.logfile, stderr=subprocess.STDOUT, text=True)
        self.procs.append(p)
        return p

    def _stop_bridge(self, p: subprocess.Popen) -> int:
        p.send_signal(signal.SIGINT)
        try:
            return p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()
            return p.wait()

    def tearDown(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                p.kill()

    def test_restart(self) -> None:
        rospy.init_node("restart_test")
        self.procs: list[subprocess.Popen] = []
        log = RosoutWatch()
        state = os.path.join(tempfile.mkdtemp(prefix="g500_restart_"), "bridge_state.json")
        rospy.set_param(f"{NODE}/state_file", state)
        g = BridgeGraph()
        g.rec.wait_for(lambda: g.rec.messages("nav"), 20.0, what="the sim vehicle")
        # ---- first run: fly until waypoint 2 is the target
        b1 = self._start_bridge()
        g.rec.wait_for(lambda: (g.last_progress() or {}).get("active_waypoint", 0) >= 2
                       and g.last_progress().get("source") == "autonomy", 120.0, 90.0, "waypoint 2 to become active")
        k_before = g.progress()[-1][1]["active_waypoint"]
        t_stop = rospy.get_time()
        rc = self._stop_bridge(b1)
        self.assertEqual(rc, 0, Path(self.logfile.name).read_text())
        g.rec.wait_sim(0.5)
        last = g.setpoints(t_stop)
        self.assertTrue(last, "setpoints up to the shutdown")
        self.assertTrue(is_zero(last[-1][1]), f"the last setpoints of a stopped bridge are zero: {last[-1]}")
        saved = json.loads(Path(state).read_text())
        k_saved = saved["snapshot"]["guidance"]["active_waypoint"]
        self.assertGreaterEqual(k_saved, 2)
        self.assertLessEqual(k_saved, k_before + 1)
        # ---- second run: comes back paused, on the saved waypoint
        t_restart = rospy.get_time()
        b2 = self._start_bridge()
        try:
            g.rec.wait_for(lambda: g.progress(t_restart), 60.0, 40.0, what="the restarted bridge")
        except AssertionError:
            raise AssertionError("the restarted bridge publishes no progress; its output:\n"
                                 + Path(self.logfile.name).read_text()[-3000:]) from None
        g.rec.wait_sim(3.0)
        back = g.progress(t_restart)
        self.assertTrue(all(p.get("source") != "autonomy" for _, p in back), "autonomy off after a restart")
        self.assertTrue(all(is_zero(v) for _, v, _, _ in g.setpoints(t_restart)))
        self.assertEqual(back[-1][1]["active_waypoint"], k_saved, back[-1][1])
        g.rec.wait_for(lambda: log.find(NODE.lstrip("/"), f"was on waypoint {k_saved + 1}"), 5.0,
                       what="the restart warning naming the waypoint")
        # ---- resume: continues from the saved waypoint, not from the first one
        ok, message = call_trigger(f"{NODE}/resume")
        self.assertTrue(ok, message)
        t_resume = rospy.get_time()
        try:
            g.rec.wait_for(lambda: [p for _, p in g.progress(t_resume) if p.get("source") == "autonomy"], 5.0,
                           what="autonomy after resume")
        except AssertionError as exc:
            raise AssertionError(f"{exc}: resume said {message!r}; progress {g.progress(t_resume)[-1:]}") from None
        g.rec.wait_sim(2.0)
        resumed = [p for _, p in g.progress(t_resume) if p.get("source") == "autonomy"]
        self.assertTrue(resumed)
        self.assertGreaterEqual(min(p["active_waypoint"] for p in resumed), k_saved,
                                f"resumed from waypoint {[p['active_waypoint'] for p in resumed[:3]]}, saved {k_saved}")
        self.assertEqual(self._stop_bridge(b2), 0)


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "restart_check", Restart, sys.argv)
