"""ros/admission.py: the bridge's clock-offset and caller admission from its parameters (no ROS master)."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from g500_onshore.gnc.navigation import Reason
from g500_onshore.params import ParameterError
from g500_onshore.records import NavSample
from g500_onshore.ros.admission import InputAdmission, caller_of

from ros_stubs import getter as _getter  # noqa: E402


def _msg(caller: str | None) -> SimpleNamespace:
    return SimpleNamespace(_connection_header=None if caller is None else {"callerid": caller})


def _sample(stamp: float) -> NavSample:
    return NavSample(stamp=stamp, north=0.0, east=0.0, depth=4.0, yaw=0.0, u=0.0, v=0.0, w=0.0, r=0.0,
                     latitude=41.98, longitude=3.21)


def test_caller_of_reads_the_connection_header() -> None:
    assert caller_of(_msg("/joy_node")) == "/joy_node"
    assert caller_of(_msg(None)) == "" and caller_of(object()) == ""


def test_defaults_obey_the_first_joystick_and_any_service_caller() -> None:
    adm = InputAdmission.from_params(_getter({}))
    assert adm.admit_joystick(_msg("/joy_a")).admitted
    verdict = adm.admit_joystick(_msg("/joy_b"))
    assert not verdict.admitted and "/joy_b" in verdict.warning
    assert adm.admit_service(_msg("/anyone")).admitted
    names = [s[0] for s in adm.status()]
    assert len(names) == 4 and "access" in names[1] and "access" in names[2] and "navigation" in names[3]


def test_private_parameters_override_the_bridge_file() -> None:
    adm = InputAdmission.from_params(_getter({"joystick_publishers": ["/op_joy"], "service_callers": ["/op_gui"],
                                              "bridge": {"access": {"service_callers": ["/other"]}}}))
    assert not adm.admit_joystick(_msg("/joy_a")).admitted and adm.admit_joystick(_msg("/op_joy")).admitted
    assert adm.admit_service(_msg("/op_gui")).admitted and not adm.admit_service(_msg("/other")).admitted


@pytest.mark.parametrize("values,name", [({"clock_offset": "soon"}, "clock_offset"),
                                         ({"joystick_publishers": 3}, "joystick_publishers"),
                                         ({"bridge": {"clock": {"offset": "soon"}}}, "bridge.clock.offset")])
def test_a_bad_value_names_the_parameter_given(values: dict, name: str) -> None:
    with pytest.raises(ParameterError) as ei:
        InputAdmission.from_params(_getter(values))
    assert ei.value.name == name


def test_auto_offset_corrects_stamps_and_explains_rejections() -> None:
    strict = InputAdmission.from_params(_getter({}))
    s = _sample(103.0)
    assert strict.correct(s, 100.1) is s                         # strict: measured, not corrected
    assert "ahead" in strict.explain(Reason.FUTURE) and strict.explain("non-finite") == "non-finite"
    auto = InputAdmission.from_params(_getter({"clock_offset": "auto"}))
    for k in range(200):                                         # 3 s ahead, 0.1 s link delay, 10 Hz
        out = auto.correct(_sample(103.0 + 0.1 * k), 100.1 + 0.1 * k)
    assert out.stamp == pytest.approx(100.1 + 0.1 * 199, abs=0.01)
    assert "corrected" in auto.clock.describe()
