"""ros/convert.py and ros/params.py with real rospy message classes (no ROS master needed)."""
from __future__ import annotations

import io
import json
import math

import pytest

rospy = pytest.importorskip("rospy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from sensor_msgs.msg import Joy  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from g500_onshore.interfaces import rospy_class  # noqa: E402
from g500_onshore.params import ParameterError  # noqa: E402
from g500_onshore.ros import convert as C  # noqa: E402
from g500_onshore.ros import params as RP  # noqa: E402
from g500_onshore.records import Command, NavSample  # noqa: E402

NavSts = rospy_class("NavSts")
Setpoints = rospy_class("Setpoints")
Safety = rospy_class("SafetySupervisorStatus")


def _roundtrip(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    out = type(msg)()
    out.deserialize(buf.getvalue())
    return out


SAMPLE = NavSample(stamp=12.25, north=3.5, east=-7.25, depth=4.0, yaw=0.5, u=0.6, v=-0.05, w=0.01, r=0.02,
                   altitude=16.0, latitude=41.7775, longitude=3.0345, origin_latitude=41.77,
                   origin_longitude=3.03, roll=0.0, pitch=0.0, position_variance=(0.01, 0.02, 0.0004),
                   orientation_variance=(0.0, 0.0, 7.6e-5), frame_id="girona500/base_link")


# ----------------------------------------------------------------------------- time

@pytest.mark.parametrize("t", [0.0, 1.0, 12.25, 1797144980.236705, 3.999999999])
def test_stamp_roundtrip(t: float) -> None:
    st = C.to_stamp(t)
    import genpy

    assert isinstance(st, genpy.Time)
    assert 0 <= st.nsecs < 1_000_000_000
    assert C.to_sec(st) == pytest.approx(t, abs=1e-9)


@pytest.mark.parametrize("bad", [-0.1, math.nan, math.inf, "x", None])
def test_stamp_rejects_what_cannot_be_a_ros_time(bad) -> None:
    with pytest.raises(C.ConversionError):
        C.to_stamp(bad)


def test_to_sec_of_duration_and_number() -> None:
    assert C.to_sec(rospy.Duration(2, 500_000_000)) == 2.5
    assert C.to_sec(3) == 3.0
    with pytest.raises(C.ConversionError):
        C.to_sec(object())


# ----------------------------------------------------------------------------- navigation

def test_navsts_sample_roundtrip_through_serialisation() -> None:
    msg = _roundtrip(C.sample_to_navsts(SAMPLE))
    assert msg._type == "cola2_msgs/NavSts"
    back = C.navsts_to_sample(msg)
    for f in ("stamp", "north", "east", "depth", "latitude", "longitude", "origin_latitude", "origin_longitude"):
        assert getattr(back, f) == pytest.approx(getattr(SAMPLE, f), abs=1e-9), f
    # float32 fields (yaw, rates, altitude, variances of orientation) lose precision
    for f in ("yaw", "r", "altitude"):
        assert getattr(back, f) == pytest.approx(getattr(SAMPLE, f), rel=1e-6), f
    # body_velocity is geometry_msgs/Point (float64)
    assert (back.u, back.v, back.w) == (SAMPLE.u, SAMPLE.v, SAMPLE.w)
    assert back.position_variance == pytest.approx(SAMPLE.position_variance)
    assert back.orientation_variance == pytest.approx(SAMPLE.orientation_variance, rel=1e-6)
    assert back.frame_id == "girona500/base_link"


def test_navsts_field_mapping() -> None:
    msg = NavSts()
    msg.header.stamp = rospy.Time(5, 0)
    msg.position.north, msg.position.east, msg.position.depth = 1.0, 2.0, 3.0
    msg.orientation.yaw = -1.0
    msg.orientation_rate.yaw = 0.25
    msg.body_velocity.x, msg.body_velocity.y, msg.body_velocity.z = 0.5, 0.1, -0.2
    s = C.navsts_to_sample(msg)
    assert (s.stamp, s.north, s.east, s.depth, s.yaw) == (5.0, 1.0, 2.0, 3.0, -1.0)
    assert (s.u, s.v, s.w, s.r) == (0.5, 0.1, -0.2, 0.25)
    assert (s.latitude, s.longitude) == (0.0, 0.0)  # COLA2's invalid mark is kept for the filter


def test_navsts_nan_is_converted_faithfully() -> None:
    msg = C.sample_to_navsts(SAMPLE)
    msg.position.north = math.nan
    s = C.navsts_to_sample(_roundtrip(msg))
    assert math.isnan(s.north)          # the core's filter rejects it, with its reason
    assert s.east == SAMPLE.east


def test_wrong_message_type_is_rejected_with_a_reason() -> None:
    value, reason = C.safely(C.navsts_to_sample, String(data="x"))
    assert value is None and "cola2_msgs/NavSts" in reason and "std_msgs/String" in reason
    value, reason = C.safely(C.navsts_to_sample, object())
    assert value is None and reason


def test_safely_never_raises() -> None:
    def boom(_):
        raise RuntimeError("broken")
    assert C.safely(boom, 1) == (None, "RuntimeError: broken")
    assert C.safely(lambda x: x + 1, 1) == (2, None)


# ----------------------------------------------------------------------------- setpoints

def test_command_to_setpoints() -> None:
    cmd = Command(stamp=7.5, setpoints=(-0.5, -0.5, 0.1, 0.1, 0.0), frame_id="open_loop", source="joystick")
    msg = _roundtrip(C.command_to_setpoints(cmd))
    assert msg._type == "cola2_msgs/Setpoints"
    assert msg.header.frame_id == "open_loop"
    assert C.to_sec(msg.header.stamp) == 7.5
    assert C.setpoints_to_values(msg) == cmd.setpoints


@pytest.mark.parametrize("values, words", [
    ([0.0, 0.0, 0.0, 0.0], "5 values"),
    ([0.0] * 6, "5 values"),
    ([0.0, math.nan, 0.0, 0.0, 0.0], "setpoints[1] is not finite"),
    ([0.0, 0.0, 0.0, math.inf, 0.0], "setpoints[3] is not finite"),
    ([0.0, 0.0, 1.5, 0.0, 0.0], "setpoints[2] = 1.5 is outside"),
])
def test_bad_setpoints_rejected_with_reason(values, words) -> None:
    msg = Setpoints()
    msg.setpoints = values
    value, reason = C.safely(C.setpoints_to_values, msg)
    assert value is None
    assert words in reason


def test_setpoints_limits_can_be_relaxed() -> None:
    msg = Setpoints()
    msg.setpoints = [0.0, 0.0, 1.5]
    assert C.setpoints_to_values(msg, expected=None, limit=None) == (0.0, 0.0, 1.5)


# ----------------------------------------------------------------------------- joystick, safety

def test_joy_to_sample_faithful_and_stamped_on_receipt() -> None:
    j = Joy(axes=[0.0, 1.0], buttons=[1])           # too few axes: the core rejects it
    s = C.joy_to_sample(_roundtrip(j), received=42.0)
    assert s.stamp == 42.0
    assert s.axes == (0.0, 1.0) and s.buttons == (1,)
    j2 = Joy(axes=[math.nan] * 6, buttons=[0] * 8)
    assert all(math.isnan(a) for a in C.joy_to_sample(j2, 1.0).axes)
    assert C.safely(C.joy_to_sample, NavSts(), 1.0)[0] is None


def test_safety_to_sample() -> None:
    m = Safety()
    m.status_code = 3
    m.recovery_action.error_level = m.recovery_action.ABORT
    m.recovery_action.error_string = "battery low"
    s = C.safety_to_sample(_roundtrip(m), received=9.0)
    assert (s.stamp, s.status_code, s.recovery_action, s.error_string) == (9.0, 3, 2, "battery low")
    m.header.stamp = rospy.Time(8)
    assert C.safety_to_sample(m, received=9.0).stamp == 8.0


# ----------------------------------------------------------------------------- outputs

def test_diagnostics_to_msg() -> None:
    arr = C.diagnostics_to_msg([("ekf", "ok", "healthy", {"sigma": 0.12345678}), ("arbiter", 1, "joystick", None),
                                ("x", "error", "bad", {"list": [1, 2]})], 4.0, "g500", prefix="onshore: ")
    arr = _roundtrip(arr)
    assert [s.level for s in arr.status] == [DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR]
    assert arr.status[0].name == "onshore: ekf" and arr.status[0].hardware_id == "g500"
    assert arr.status[0].values[0].key == "sigma" and arr.status[0].values[0].value == "0.123457"
    assert arr.status[2].values[0].value == "[1,2]"
    with pytest.raises(C.ConversionError):
        C.diagnostics_to_msg([("x", "fine", "?", {})], 0.0)
    with pytest.raises(C.ConversionError):
        C.diagnostics_to_msg([("x", 7, "?", {})], 0.0)


def test_waypoints_to_path() -> None:
    p = _roundtrip(C.waypoints_to_path([(0.0, 0.0, 4.0), (40.0, 20.0, 4.0)], 2.0))
    assert p.header.frame_id == C.WORLD_FRAME
    assert [(q.pose.position.x, q.pose.position.y, q.pose.position.z) for q in p.poses] == [
        (0.0, 0.0, 4.0), (40.0, 20.0, 4.0)]
    with pytest.raises(C.ConversionError):
        C.waypoints_to_path([(1.0,)], 0.0)


# ----------------------------------------------------------------------------- ros/params.py

from ros_stubs import getter as _getter  # noqa: E402


def test_ros_name_and_message() -> None:
    assert RP.ros_name("controller.pid.north.kp", "/onshore") == "/onshore/controller/pid/north/kp"
    assert RP.ros_name("mission.waypoints[2]") == "~/mission/waypoints[2]"
    msg = RP.parameter_message(ParameterError("bridge.timeouts.joystick", "must be > 0, got -1.0"), "/onshore")
    assert msg == "bad parameter /onshore/bridge/timeouts/joystick (bridge.timeouts.joystick): must be > 0, got -1.0"


def test_param_readers_name_the_parameter() -> None:
    get = _getter({"rate": -1.0, "flag": "maybe", "topics": {"joy": ""}, "controller": "oops"})
    with pytest.raises(ParameterError) as e:
        RP.get_number(get, "rate", 1.0, positive=True)
    assert e.value.name == "rate"
    with pytest.raises(ParameterError) as e:
        RP.get_bool(get, "flag", True)
    assert e.value.name == "flag"
    with pytest.raises(ParameterError) as e:
        RP.topic_names(get)
    assert e.value.name == "topics.joy"
    with pytest.raises(ParameterError) as e:
        RP.load_controller_params(get)
    assert e.value.name == "controller"


def test_controller_and_mission_from_param_server_shape() -> None:
    import yaml

    from g500_onshore.params import CONFIG_DIR

    ctrl = yaml.safe_load((CONFIG_DIR / "controller.yaml").read_text())
    mission = yaml.safe_load((CONFIG_DIR / "mission_harbour.yaml").read_text())
    ctrl["pid"]["north"]["kp"] = 10.0
    get = _getter({"controller": ctrl, "mission": mission, "mode": "paper"})
    c = RP.load_controller_params(get)
    assert c.mode == "paper" and c.north.kp == 10.0
    m = RP.load_mission_params(get)
    assert m.coverage is not None and m.coverage.width == -20.0
    bad = dict(mission, coverage=dict(mission["coverage"], radius=-5.0))
    with pytest.raises(ParameterError) as e:
        RP.load_mission_params(_getter({"mission": bad}))
    assert e.value.name == "mission.coverage.radius"
    with pytest.raises(ParameterError) as e:
        RP.load_mission_params(_getter({"mission_file": "/nonexistent.yaml"}))
    assert e.value.name == "mission_file"


def test_a_cola2_mission_file_is_read_about_the_origin_given_or_else_asks_for_it(tmp_path, monkeypatch) -> None:
    from g500_onshore.params.cola2_mission import OriginNeeded, write_cola2_mission

    monkeypatch.delenv("G500_ORIGIN", raising=False)
    wps = [(0.0, 0.0, 4.0), (40.0, 20.0, 4.0)]
    text = write_cola2_mission(wps, (41.7775, 3.0345))
    f = tmp_path / "m.xml"
    f.write_text(text.replace(text[text.index("<ned_origin>"):text.index("</ned_origin>") + 13], ""))
    with pytest.raises(OriginNeeded):                   # the node then waits for NavSts.origin
        RP.load_mission_params(_getter({"mission_file": str(f)}))
    m = RP.load_mission_params(_getter({"mission_file": str(f)}), (41.7775, 3.0345))   # the navigator's
    assert m.latlon_origin == (41.7775, 3.0345) and m.waypoints[1] == pytest.approx(wps[1], abs=1e-4)
    m = RP.load_mission_params(_getter({"mission_file": str(f), "origin": "41.7776,3.0345"}), (41.7775, 3.0345))
    assert m.latlon_origin == (41.7776, 3.0345)         # ~origin wins
    with pytest.raises(ParameterError, match="invalid-navigation") as e:
        RP.load_mission_params(_getter({"mission_file": str(f), "origin": "0,0"}))
    assert e.value.name == "origin"


def test_scenario_overrides_key_by_key() -> None:
    s = RP.load_scenario_params(_getter({"scenario": "harsh", "link": {"loss": 0.0}, "seed": 7}))
    assert s.link.loss == 0.0 and s.link.delay == pytest.approx(0.150) and s.seed == 7
    assert s.current_speed == pytest.approx(0.2)
    with pytest.raises(ParameterError) as e:
        RP.load_scenario_params(_getter({"scenario": "paper", "link": {"loss": 2.0}}))
    assert e.value.name == "link.loss"
    with pytest.raises(ParameterError) as e:
        RP.load_scenario_params(_getter({"scenario": "nowhere"}))
    assert e.value.name == "scenario"


def test_finite_vector_accepts_yaml_text() -> None:
    assert RP.finite_vector("x", "[1, 2.5]", 2) == (1.0, 2.5)
    with pytest.raises(ParameterError):
        RP.finite_vector("x", "[1, .nan]", 2)
    with pytest.raises(ParameterError):
        RP.finite_vector("x", "[1, 2", 2)


def test_scenario_plant_and_unknown_keys_from_the_parameter_server() -> None:
    s = RP.load_scenario_params(_getter({"scenario": "harsh", "plant": {"coefficients": "previous",
                                                                        "thrust_scale": 0.9}}))
    assert s.plant.coefficients == "previous" and s.plant.thrust_scale == 0.9 and s.link.loss == pytest.approx(0.05)
    with pytest.raises(ParameterError) as e:
        RP.load_scenario_params(_getter({"scenario": "paper", "link": {"delayy": 0.1}}))
    assert e.value.name == "link.delayy"


def test_rejection_reads_core_answers() -> None:
    from g500_onshore.gnc.navigation import Verdict

    assert C.rejection(None) is None and C.rejection(True) is None
    assert C.rejection((False, "too few axes")) == "too few axes"
    assert C.rejection((True, "fine")) is None
    assert C.rejection(Verdict(False, "non-finite")) == "non-finite"   # a NamedTuple: truthy, yet rejected
    assert C.rejection(Verdict(True, "accepted")) is None
