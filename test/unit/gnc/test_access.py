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
    data = {"joystick_publishers": [], "service_callers": []}
    data[key] = value
    with pytest.raises(ParameterError) as exc:
        parse_access(data)
    assert exc.value.name == name


def test_names_from_a_string_list():
    assert parse_access({"joystick_publishers": "joy_node, /b", "service_callers": []}).joystick_publishers == (
        "/joy_node", "/b")
