"""ros/bridge_inputs.py: the bridge's callbacks with a stand-in rospy and cycle (no ROS master)."""
from __future__ import annotations

import threading
from types import SimpleNamespace

import pytest

pytest.importorskip("rospy")

from sensor_msgs.msg import Joy  # noqa: E402

from g500_onshore.gnc.navigation import Reason, Verdict  # noqa: E402
from g500_onshore.records import NavSample  # noqa: E402
from g500_onshore.ros import convert as C  # noqa: E402
from g500_onshore.ros.admission import InputAdmission  # noqa: E402
from g500_onshore.ros.bridge_inputs import BridgeInputs  # noqa: E402


class _Rospy:
    """get_time from a list of times, the log calls recorded."""

    def __init__(self, t: float) -> None:
        self.t = t
        self.warnings: list[str] = []

    def get_time(self) -> float:
        return self.t

    def logwarn(self, text: str) -> None:
        self.warnings.append(text)

    def logwarn_throttle(self, period: float, text: str) -> None:
        self.warnings.append(text)


class _Cycle:
    def __init__(self, nav_verdict: Verdict) -> None:
        self.nav_verdict = nav_verdict
        self.navigation: list = []
        self.joystick: list = []
        self.arbiter = SimpleNamespace(malformed_joystick=0, last_warning="joystick message malformed")

    def on_navigation(self, sample, now):
        self.navigation.append((sample, now))
        return self.nav_verdict

    def on_joystick(self, joy, now):
        self.joystick.append((joy, now))
        return None


def _inputs(t: float, verdict: Verdict = Verdict(True, "accepted"), **params) -> tuple[BridgeInputs, _Rospy, _Cycle]:
    get = lambda name, default=None: params.get(name.lstrip("~"), default)   # noqa: E731
    rospy, cycle = _Rospy(t), _Cycle(verdict)
    return BridgeInputs(rospy, cycle, threading.RLock(), InputAdmission.from_params(get)), rospy, cycle


def _navsts(stamp: float, caller: str = "/girona500/navigator"):
    msg = C.sample_to_navsts(NavSample(stamp=stamp, north=1.0, east=2.0, depth=4.0, yaw=0.1, u=0.5,
                                       latitude=41.98, longitude=3.21))
    msg._connection_header = {"callerid": caller}
    return msg


def _joy(caller: str) -> Joy:
    msg = Joy(axes=[0.0] * 8, buttons=[0] * 12)
    msg._connection_header = {"callerid": caller}
    return msg


def test_navigation_goes_to_the_cycle_and_a_rejection_is_counted_with_the_clock_offset() -> None:
    inputs, rospy, cycle = _inputs(100.1, Verdict(False, Reason.FUTURE))
    inputs.on_nav(_navsts(103.0))
    (sample, now), = cycle.navigation
    assert sample.stamp == pytest.approx(103.0) and now == 100.1
    assert inputs.navigation_rejected() == {f"navigation_rejected_{inputs.admission.explain(Reason.FUTURE)}": 1}
    assert "ahead" in rospy.warnings[-1] and "1 so far" in rospy.warnings[-1]
    inputs.on_nav(object())                    # not a NavSts: counted, never raised
    assert sum(inputs.navigation_rejected().values()) == 2 and len(cycle.navigation) == 1


def test_navigation_from_a_stranger_is_never_fused_and_is_named() -> None:
    inputs, rospy, cycle = _inputs(100.1)
    inputs.on_nav(_navsts(100.0, caller="/spoofer"))      # before the navigator: still a stranger
    inputs.on_nav(_navsts(100.05))
    inputs.on_nav(_navsts(100.06, caller="/spoofer"))
    assert len(cycle.navigation) == 1 and cycle.navigation[0][0].stamp == pytest.approx(100.05)
    assert inputs.navigation_rejected() == {"navigation_rejected_foreign publisher": 2}
    assert sum("/spoofer" in w for w in rospy.warnings) == 1     # named once
    name, level, msg, values = inputs.admission.status()[-1]
    assert "navigation" in name and level == 1 and values["ignored /spoofer"] == "2"


def test_the_navigators_origin_reaches_the_origin_check_and_a_strangers_does_not() -> None:
    from g500_onshore.gnc.origin import NavigatorOrigin

    inputs, _, _ = _inputs(100.1)
    check = NavigatorOrigin((41.7775, 3.0345), 1.0)
    inputs.on_nav_origin = check.observe
    spoof = _navsts(100.0, caller="/spoofer")
    spoof.origin.latitude, spoof.origin.longitude = 41.7775, 3.0345
    inputs.on_nav(spoof)
    assert check.newest is None                           # a stranger's origin is not believed
    msg = _navsts(100.05)
    msg.origin.latitude, msg.origin.longitude = 41.7785, 3.0345   # 111 m north
    inputs.on_nav(msg)
    assert check.newest == (41.7785, 3.0345) and "111.1 m from the origin" in check.problem()


def test_the_joystick_of_an_intruder_is_ignored_and_receive_times_increase() -> None:
    inputs, rospy, cycle = _inputs(10.0)
    inputs.on_joy(_joy("/op_joy"))
    inputs.on_joy(_joy("/op_joy"))                   # the same clock tick: a later receive time
    inputs.on_joy(_joy("/intruder"))
    assert [now for _, now in cycle.joystick] == [10.0, pytest.approx(10.0 + 1e-6)]
    assert any("/intruder" in w for w in rospy.warnings) and inputs.joystick_rejected == 0
    cycle.arbiter.malformed_joystick = 2                # the core found malformed ones meanwhile
    inputs.on_joy(_joy("/op_joy"))
    assert inputs.joystick_rejected == 2 and "2 ignored so far" in rospy.warnings[-1]
    assert inputs.admitted(inputs.admission.admit_service, _joy("/anyone"))
