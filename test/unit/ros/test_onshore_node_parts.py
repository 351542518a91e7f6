"""ros/onshore_node.py's own decisions about the COLA2 vehicle (issue 20), with a stand-in
rospy and no master: what the vehicle's Trigger services said, in words; why a start is
refused (thruster check, captain, the navigator's origin); a running lat/lon mission paused
when the navigator's origin moves."""
from __future__ import annotations

import threading
from dataclasses import replace
from types import SimpleNamespace

import pytest

pytest.importorskip("rospy")

from g500_onshore import geodesy  # noqa: E402
from g500_onshore.gnc.cola2_link import Cola2Link  # noqa: E402
from g500_onshore.gnc.origin import NavigatorOrigin  # noqa: E402
from g500_onshore.gnc.output import OutputStage  # noqa: E402
from g500_onshore.gnc.thruster_check import ThrusterCheck  # noqa: E402
from g500_onshore.params import load_bridge  # noqa: E402
from g500_onshore.ros.onshore_node import OnshoreNode  # noqa: E402

ORIGIN = (41.7775, 3.0345)
B = load_bridge()


class _ROSException(Exception):
    pass


class _Rospy:
    ROSException = _ROSException

    def __init__(self, answer=None) -> None:
        self.answer = answer          # None: the service is missing; else (success, message)
        self.logs: list[str] = []

    def wait_for_service(self, name, timeout=None):
        if self.answer is None:
            raise _ROSException(f"timeout exceeded while waiting for service {name}")

    def ServiceProxy(self, name, cls):  # noqa: N802 - rospy's name
        return lambda: SimpleNamespace(success=self.answer[0], message=self.answer[1])

    def get_name(self):
        return "/onshore"

    def logwarn(self, text):
        self.logs.append(text)

    loginfo = logwarn


class _Cycle:
    def __init__(self, mode: str = "running") -> None:
        self.arbiter = SimpleNamespace(mode=mode)
        self.paused: list[str] = []

    def pause(self, now, reason=""):
        self.paused.append(reason)
        self.arbiter.mode = "paused"
        return True, "mission paused"


def node(answer=None, *, mission_origin=ORIGIN, required: bool = False) -> OnshoreNode:
    n = OnshoreNode.__new__(OnshoreNode)        # the parts under test, without a ROS graph
    n.rospy = _Rospy(answer)
    n.vehicle_names = {"enable_thrusters": "/girona500/controller/enable_thrusters"}
    n.settings = B
    n.check = ThrusterCheck(replace(B.thruster_check, required=required))
    n.link = Cola2Link(B.cola2)
    n.output = OutputStage(B.output, B.arbiter.frame_ids, "setpoints")
    n.origin_check = NavigatorOrigin(mission_origin, B.cola2.origin_tolerance)
    n.cycle = _Cycle()
    return n


@pytest.mark.parametrize("answer, said", [
    (None, "/girona500/controller/enable_thrusters: service missing"),
    ((False, "in a recovery action"),
     "/girona500/controller/enable_thrusters: REFUSED by the vehicle (in a recovery action)"),
    ((True, ""), "/girona500/controller/enable_thrusters: ok"),
])
def test_the_vehicles_answer_to_enable_thrusters_is_said_plainly(answer, said) -> None:
    assert node(answer)._call_vehicle("enable_thrusters") == said


def test_a_start_is_refused_until_the_navigators_origin_is_the_missions() -> None:
    n = node()
    assert "no navigation with a usable NavSts.origin" in n._start_blocker("start", 0.0)
    assert n._start_blocker("start", 0.0, autostart=True) == ""      # the node's own start: paused later
    n.origin_check.observe(*geodesy.ned_to_latlon(3.0, 4.0, ORIGIN))
    assert "5.0 m from the origin" in n._start_blocker("resume", 0.0)
    assert n._start_blocker("pause", 0.0) == ""                       # only start / resume are blocked
    n.origin_check.observe(*ORIGIN)
    assert n._start_blocker("start", 0.0) == ""


def test_a_ned_mission_is_not_held_by_the_origin_and_the_check_and_captain_still_are() -> None:
    n = node(mission_origin=None, required=True)
    assert "pre-dive thruster check has not passed" in n._start_blocker("start", 0.0)
    assert "/onshore/thruster_check" in n._start_blocker("start", 0.0)
    n = node(mission_origin=None)
    n.link.on_captain(0.0, 2, "survey")                               # MISSION
    assert "captain runs a mission of its own" in n._start_blocker("start", 0.5)


def test_a_running_mission_pauses_when_the_navigator_moves_its_origin() -> None:
    n = node()
    n._check_origin(1.0)                      # no navigation yet: nothing to say
    n.origin_check.observe(*ORIGIN)
    n._check_origin(2.0)
    assert n.cycle.paused == []
    n.origin_check.observe(*geodesy.ned_to_latlon(0.0, 50.0, ORIGIN))
    n._check_origin(3.0)
    (why,) = n.cycle.paused
    assert "50.0 m from the origin the mission was converted about" in why and "mission paused" in n.rospy.logs[-1]
    n._check_origin(4.0)                      # paused: once
    assert len(n.cycle.paused) == 1


def test_the_captains_disable_pauses_autonomy_and_says_why() -> None:
    n = node(mission_origin=None)
    n._now = lambda: 12.0
    n._external_active, n.state, n._lock = True, SimpleNamespace(path=""), threading.RLock()
    res = n._on_disable()
    assert res.success and "captain ended our external mission" in res.message
    assert n.cycle.paused == [n.link.disabled_by_captain] and not n._external_active
