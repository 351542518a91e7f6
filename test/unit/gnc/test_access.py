"""Who may drive: joystick publishers and mission service callers (issue 14, item 4)."""
from __future__ import annotations

import pytest

from g500_onshore.gnc.access import CallerFilter, parse_access
from g500_onshore.params import CONFIG_DIR, ParameterError, load_yaml

CONFIG = parse_access(load_yaml(CONFIG_DIR / "bridge.yaml", "bridge")["access"])


def test_defaults_first_joystick_publisher_and_any_service_caller():
    assert CONFIG.joystick_publishers == () and CONFIG.service_callers == ()


def test_joystick_default_first_publisher_seen_others_ignored_and_reported():
    f = CallerFilter("joystick messages", CONFIG.joystick_publishers, first_seen=True)
    assert f.admit("/joy_node").admitted
    second = f.admit("/laptop2/joy_node")
    assert not second.admitted and "/laptop2/joy_node" in second.warning and "/joy_node" in second.warning
    assert f.admit("/laptop2/joy_node") == (False, "")        # warned once, counted always
    assert f.admit("/joy_node").admitted
    name, level, message, values = f.status()
    assert level == 1 and "/laptop2/joy_node (2)" in message and values["allowed"] == "/joy_node"


def test_configured_publishers_only():
    f = CallerFilter("joystick messages", ("joy_node", "/backup_joy"), first_seen=True)
    assert not f.admit("/intruder").admitted                  # even as the first seen
    assert f.admit("/joy_node").admitted and f.admit("/backup_joy").admitted
    assert f.ignored == {"/intruder": 1}


def test_services_default_anyone():
    f = CallerFilter("mission service calls", CONFIG.service_callers)
    assert all(f.admit(c).admitted for c in ("/a", "/b", "/rosservice_123"))
    assert f.status()[1] == 0 and f.ignored == {}


def test_services_restricted():
    f = CallerFilter("mission service calls", ("/operator_gui",))
    assert f.admit("/operator_gui").admitted
    assert not f.admit("/rosservice_99").admitted
    assert "mission service calls from /rosservice_99" in f.status()[2]


def test_unknown_caller_is_not_obeyed_once_a_publisher_is_known():
    f = CallerFilter("joystick messages", first_seen=True)
    assert f.admit("/joy_node").admitted
    assert not f.admit("").admitted


@pytest.mark.parametrize("key,value,name", [("joystick_publishers", 3, "bridge.access.joystick_publishers"),
                                            ("service_callers", [""], "bridge.access.service_callers"),
                                            ("drivers", [], "bridge.access.drivers")])
def test_bad_access_parameter_is_named(key, value, name):
    data = {"joystick_publishers": [], "service_callers": [], "navigation_publishers": []}
    data[key] = value
    with pytest.raises(ParameterError) as exc:
        parse_access(data)
    assert exc.value.name == name


def test_names_from_a_string_list():
    assert parse_access({"joystick_publishers": "joy_node, /b", "service_callers": [],
                         "navigation_publishers": []}).joystick_publishers == (
        "/joy_node", "/b")


# ---------------------------------------------------------------- issue 21: strangers on our topics
def test_navigation_is_fused_only_from_colas_navigator_by_default():
    assert CONFIG.navigation_publishers == ("/girona500/navigator",)
    f = CallerFilter("navigation", CONFIG.navigation_publishers, first_seen=True)
    first = f.admit("/spoofer")                 # started first: still not obeyed
    assert not first.admitted and "/spoofer" in first.warning and "/girona500/navigator" in first.warning
    assert f.admit("/girona500/navigator").admitted
    assert not f.admit("/spoofer").admitted and f.ignored == {"/spoofer": 2}
    name, level, msg, values = f.status()
    assert level == 1 and "/spoofer (2)" in msg and values["ignored /spoofer"] == "2"


def test_output_publishers_sorted_into_colas_own_and_strangers():
    from g500_onshore.gnc.access import output_publishers, output_status

    found = output_publishers("/girona500/controller/thruster_setpoints",
                              ["/onshore", "/link_emulator", "/girona500/controller", "/girona500/teleoperation",
                               "/girona500/safety_supervisor", "/laptop_test"], own=["/onshore", "link_emulator"])
    assert found.expected == ("/girona500/controller", "/girona500/safety_supervisor", "/girona500/teleoperation")
    assert found.strangers == ("/laptop_test",)
    name, level, msg, values = output_status([found])
    assert level == 1 and "/laptop_test on /girona500/controller/thruster_setpoints" in msg
    assert values["strangers"] == "1" and "expected /girona500/controller" in values
    quiet = output_status([output_publishers("/t", ["/onshore", "/girona500/controller"], own=["/onshore"])])
    assert quiet[1] == 0 and "expected" in quiet[2] and "/girona500/controller" in quiet[2]


def test_output_publishers_whole_node_names_expected():
    """The simulated vehicle plays COLA2's controller under its navigator's name: named whole,
    that node is expected; the same base name elsewhere stays a stranger."""
    from g500_onshore.gnc.access import EXPECTED_COLA2, output_publishers

    found = output_publishers("/t", ["/girona500/navigator", "/laptop/navigator"], own=[],
                              expected=EXPECTED_COLA2 + ("/girona500/navigator",))
    assert found.expected == ("/girona500/navigator",) and found.strangers == ("/laptop/navigator",)
