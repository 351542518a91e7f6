#!/usr/bin/env python3
"""rostest: bad parameters stop the nodes at start, exit status 2, naming the parameter."""
from __future__ import annotations

import subprocess
import sys
import unittest
from pathlib import Path

import rospy
import rostest

SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"
CONFIG = Path(__file__).resolve().parents[2] / "config"

CASES = [
    # (script, node name, {param: value}, text the error must contain)
    ("onshore_node", "bad_joystick_timeout", {"bridge": {"timeouts": {"joystick": -1.0}}},
     "bad parameter /bad_joystick_timeout/bridge/timeouts/joystick"),
    ("onshore_node", "bad_mission", {"mission": {"coverage": {"corner1": [0, 0], "corner2": [40, 20],
                                                             "width": -20, "radius": -5.0}}},
     "bad parameter /bad_mission/mission/coverage/radius"),
    ("onshore_node", "bad_gain", {"controller": {"pid": {"north": {"kp": "fast"}}}},
     "bad parameter /bad_gain/controller/pid/north/kp"),
    ("onshore_node", "bad_mode", {"mode": "turbo"}, "bad parameter /bad_mode/controller/mode"),
    ("onshore_node", "bad_clock", {"clock_offset": "soon"}, "bad parameter /bad_clock/clock_offset"),
    ("onshore_node", "bad_callers", {"joystick_publishers": 3}, "bad parameter /bad_callers/joystick_publishers"),
    ("sim_vehicle_node", "bad_factor", {"time_factor": -10.0}, "bad parameter /bad_factor/time_factor"),
    ("sim_vehicle_node", "bad_current", {"current": {"speed": "strong"}}, "bad parameter /bad_current/current/speed"),
    ("link_emulator_node", "bad_loss", {"link": {"loss": 2.0}}, "bad parameter /bad_loss/link/loss"),
]


class BadParams(unittest.TestCase):
    def test_bad_parameters_stop_the_nodes(self) -> None:
        rospy.init_node("bad_params_test")
        for _, name, params, _ in CASES:
            for k, v in params.items():
                rospy.set_param(f"/{name}/{k}", v)
        # every node started at once (each is its own process with its own private parameters)
        procs = [subprocess.Popen([sys.executable, str(SCRIPTS / script), f"__name:={name}"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for script, name, _, _ in CASES]
        for (script, name, _, text), p in zip(CASES, procs):
            with self.subTest(node=name):
                _, err = p.communicate(timeout=60)
                self.assertEqual(p.returncode, 2, f"{name}: exit {p.returncode}\n{err[-2000:]}")
                self.assertIn(text, err, err[-2000:])
                self.assertNotIn("Traceback", err, err[-2000:])


if __name__ == "__main__":
    rostest.rosrun("g500_onshore", "bad_params_check", BadParams, sys.argv)
