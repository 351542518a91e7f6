"""Bad parameters, mission files, scenarios and bridge settings (issue 8, SPEC sections 6-7).

Every bad value gives a ParameterError naming the parameter (dotted name). Moved here from
``test/unit/faults/test_input_faults.py`` with the params package.
"""
from __future__ import annotations

import math

import pytest

from g500_onshore.params import (CONFIG_DIR, ParameterError, load_bridge, load_coefficients, load_controller,
                                 load_mission, load_scenario, load_vehicle, load_yaml, parse_bridge, parse_mission,
                                 parse_scenario)

BAD_NUMBERS = [-1.0, 0.0, "abc", math.nan, math.inf, -math.inf, None, True, [1.0], {"a": 1}]
BAD_POSITIVE = [v for v in BAD_NUMBERS]


def _raises(fn, name):
    with pytest.raises(ParameterError) as ei:
        fn()
    assert ei.value.name == name, (ei.value.name, str(ei.value))
    assert f"'{name}'" in str(ei.value)
    return str(ei.value)


# --------------------------------------------------------------------------- vehicle / controller

@pytest.mark.parametrize("key", ["mass", "volume", "inertia_z", "l_y1", "l_y2", "water_density", "gravity"])
@pytest.mark.parametrize("value", BAD_POSITIVE, ids=repr)
def test_bad_vehicle_parameter(key, value):
    _raises(lambda: load_vehicle(overrides={key: value}), f"vehicle.{key}")


VEH = load_yaml(CONFIG_DIR / "vehicle.yaml")


@pytest.mark.parametrize("thrusters,name", [
    ({**VEH["thrusters"], "names": []}, "vehicle.thrusters.names"),
    ({**VEH["thrusters"], "configuration_matrix": [[0] * 5] * 3}, "vehicle.thrusters.configuration_matrix"),
    ({**VEH["thrusters"], "configuration_matrix": [[0] * 4] * 4}, "vehicle.thrusters.configuration_matrix[0]"),
    ({**VEH["thrusters"], "positive": {"coefficients": [1, 2], "max_force": 95.0}},
     "vehicle.thrusters.positive.coefficients"),
    ({**VEH["thrusters"], "negative": {**VEH["thrusters"]["negative"], "max_force": -1}},
     "vehicle.thrusters.negative.max_force"),
], ids=["no-names", "3-rows", "short-row", "short-poly", "neg-max-force"])
def test_bad_thruster_parameters(thrusters, name):
    _raises(lambda: load_vehicle(overrides={"thrusters": thrusters}), name)


@pytest.mark.parametrize("overrides,name", [
    ({"rate_hz": 0}, "controller.rate_hz"),
    ({"rate_hz": "fast"}, "controller.rate_hz"),
    ({"rate_hz": math.nan}, "controller.rate_hz"),
    ({"mode": "turbo"}, "controller.mode"),
    ({"pid": {"north": {"kp": -1.0}}}, "controller.pid.north.kp"),
    ({"pid": {"north": {}}}, "controller.pid.north.kp"),
    ({"pid": {"north": {"kp": 1.0, "ki": "x"}}}, "controller.pid.north.ki"),
    ({"pid": {"north": {"kp": 1.0, "kd": math.inf}}}, "controller.pid.north.kd"),
    ({"pid": {"north": {"kp": 1.0, "integral_limit": 0}}}, "controller.pid.north.integral_limit"),
    ({"pid": "none"}, "controller.pid"),
    ({"los": {"kp": "x"}}, "controller.los.kp"),
    ({"los": None}, "controller.los.kp"),
])
def test_bad_controller_parameter(overrides, name):
    _raises(lambda: load_controller(overrides=overrides), name)


@pytest.mark.parametrize("text,name", [
    ("X_u: -21.75\n", None),                     # missing keys: the first missing one is named
    ("nonsense: [\n", "coefficients"),
    ("- 1\n- 2\n", "coefficients"),
])
def test_bad_coefficient_files(tmp_path, text, name):
    p = tmp_path / "c.yaml"
    p.write_text(text)
    with pytest.raises(ParameterError) as ei:
        load_coefficients(p)
    assert ei.value.name.startswith("coefficients") and (name is None or ei.value.name == name)
    print(f"\n[param coefficients] {ei.value}")


@pytest.mark.parametrize("key", ["X_u", "N_rr", "Z_wdot"])
@pytest.mark.parametrize("value", ["abc", math.nan, None, True], ids=repr)
def test_bad_coefficient_value(tmp_path, key, value):
    data = load_yaml(CONFIG_DIR / "coefficients_current.yaml")
    body = data.get("coefficients", data)
    body[key] = value
    import yaml
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(ParameterError) as ei:
        load_coefficients(p)
    assert key in ei.value.name


# --------------------------------------------------------------------------- missions

COV = {"corner1": [0, 0], "corner2": [40, 20], "width": -20, "radius": 5, "depth": 4}
BAD_MISSIONS = [
    ({}, "mission"),
    ({"coverage": COV, "waypoints": [[0, 0, 4], [1, 1, 4]]}, "mission"),
    ({"route": []}, "mission.route"),
    ({"waypoints": [[0, 0, 4]]}, "mission.waypoints"),
    ({"waypoints": "0,0,4"}, "mission.waypoints"),
    ({"waypoints": [[0, 0, 4], [1, 1]]}, "mission.waypoints[1]"),
    ({"waypoints": [[0, 0, 4], [1, "x", 4]]}, "mission.waypoints[1][1]"),
    ({"waypoints": [[0, 0, 4], [1, math.nan, 4]]}, "mission.waypoints[1][1]"),
    ({"waypoints": [[0, 0, 4], [1, 1, -2]]}, "mission.waypoints[1][2]"),
    ({"waypoints": [[0, 0, 4], [0, 0, 5]]}, "mission.waypoints[1]"),
    ({"waypoints": [[0, 0, 4], {"position": [1, 1, 4], "acceptance_radius": 0}]},
     "mission.waypoints[1].acceptance_radius"),
    ({"waypoints": [[0, 0, 4], {"position": [1, 1, 4], "yaw_tolerance_deg": 270}]},
     "mission.waypoints[1].yaw_tolerance_deg"),
    ({"waypoints": [[0, 0, 4], [1, 1, 4]], "acceptance_radius": -1}, "mission.acceptance_radius"),
    ({"waypoints": [[0, 0, 4], [1, 1, 4]], "yaw_tolerance_deg": "one"}, "mission.yaw_tolerance_deg"),
    ({"coverage": {**COV, "corner2": [0, 0]}}, "mission.coverage.corner2"),
    ({"coverage": {**COV, "corner1": [0]}}, "mission.coverage.corner1"),
    ({"coverage": {**COV, "width": 0}}, "mission.coverage.width"),
    ({"coverage": {**COV, "width": math.inf}}, "mission.coverage.width"),
    ({"coverage": {**COV, "radius": 0}}, "mission.coverage.radius"),
    ({"coverage": {**COV, "radius": "big"}}, "mission.coverage.radius"),
    ({"coverage": {**COV, "depth": -4}}, "mission.coverage.depth"),
    ({"coverage": {k: v for k, v in COV.items() if k != "radius"}}, "mission.coverage.radius"),
    ({"coverage": {**COV, "height": 3}}, "mission.coverage.height"),
    ({"coverage": [1, 2]}, "mission.coverage"),
]


@pytest.mark.parametrize("data,name", BAD_MISSIONS, ids=[n + f"#{i}" for i, (_, n) in enumerate(BAD_MISSIONS)])
def test_bad_mission(data, name):
    msg = _raises(lambda: parse_mission(data), name)
    print(f"\n[mission] {msg}")


@pytest.mark.parametrize("text", ["waypoints: [[0, 0, 4], [1, 1, 4]\n", "- a\n- b\n", "coverage: 3\n"])
def test_bad_mission_files(tmp_path, text):
    p = tmp_path / "m.yaml"
    p.write_text(text)
    with pytest.raises(ParameterError) as ei:
        load_mission(p)
    assert ei.value.name.startswith("mission")


def test_missing_mission_file(tmp_path):
    _raises(lambda: load_mission(tmp_path / "nope.yaml"), "mission")


# --------------------------------------------------------------------------- scenarios

BAD_SCENARIOS = [
    ({"link": {"delay": -0.1}}, "scenario.link.delay"),
    ({"link": {"delay": "slow"}}, "scenario.link.delay"),
    ({"link": {"jitter": math.nan}}, "scenario.link.jitter"),
    ({"link": {"loss": 1.5}}, "scenario.link.loss"),
    ({"link": {"loss": -0.1}}, "scenario.link.loss"),
    ({"link": {"outages": [[40.0, 0.0]]}}, "scenario.link.outages[0]"),
    ({"link": {"outages": [[-1.0, 5.0]]}}, "scenario.link.outages[0]"),
    ({"link": {"outages": [[40.0]]}}, "scenario.link.outages[0]"),
    ({"current": {"speed": -0.2}}, "scenario.current.speed"),
    ({"current": {"direction_deg": "north"}}, "scenario.current.direction_deg"),
    ({"navigation_noise": {"position": -0.1}}, "scenario.navigation_noise.position"),
    ({"navigation_noise": {"colour": 1}}, "scenario.navigation_noise.colour"),
    ({"mode": "turbo"}, "scenario.mode"),
    ({"seed": -1}, "scenario.seed"),
    ({"seed": 1.5}, "scenario.seed"),
    ({"max_time": 0}, "scenario.max_time"),
    ({"start": {"depth": -1}}, "scenario.start.depth"),
    ({"start": {"x": 1}}, "scenario.start.x"),
    ({"weather": "bad"}, "scenario.weather"),
]


@pytest.mark.parametrize("data,name", BAD_SCENARIOS, ids=[n + f"#{i}" for i, (_, n) in enumerate(BAD_SCENARIOS)])
def test_bad_scenario(data, name):
    _raises(lambda: parse_scenario(data), name)


def test_unknown_scenario_name():
    _raises(lambda: load_scenario("stormy"), "scenario")


# --------------------------------------------------------------------------- bridge settings

BAD_BRIDGE = [
    ("timeouts.navigation", 0), ("timeouts.navigation", -1.0), ("timeouts.navigation", "x"),
    ("timeouts.navigation", math.nan), ("timeouts.joystick", 0), ("timeouts.joystick", math.inf),
    ("timeouts.safety_status", -1.0), ("timeouts.navigation_latch", 0), ("timeouts.typo", 1.0),
    ("navigation_filter.max_age", 0), ("navigation_filter.future_tolerance", -0.1),
    ("navigation_filter.duplicate_tolerance", "x"), ("navigation_filter.reject_zero_latlon", "yes"),
    ("navigation_filter.gate_probability", 1.0), ("navigation_filter.gate_probability", 0),
    ("navigation_filter.reinit_after", 0), ("navigation_filter.reinit_after", 2.5),
    ("navigation_filter.reinit_consistency", 0), ("navigation_filter.reinit_gap", -5),
    ("navigation_filter.frozen_after", 0), ("navigation_filter.max_position_sigma", math.nan),
    ("navigation_filter.backend", "gpu"), ("navigation_filter.sigma_floor.north", 0),
    ("navigation_filter.sigma_floor.yaw_deg", -1), ("navigation_filter.process_noise.acceleration", 0),
    ("navigation_filter.process_noise.position", -1), ("navigation_filter.bogus", 1),
    ("arbiter.abort_level", 0), ("arbiter.abort_level", 6), ("arbiter.abort_level", 2.0),
    ("arbiter.abort_level", True), ("arbiter.frame_ids.joystick", ""), ("arbiter.frame_ids.joystick", 3),
    ("arbiter.frame_ids.pilot", "x"),
    ("joystick.axes.surge", -1), ("joystick.axes.surge", 1.5), ("joystick.axes.surge", 0),
    ("joystick.signs.yaw", 2.0), ("joystick.deadband", 0.99), ("joystick.deadband", -0.1),
    ("joystick.max_wrench.heave", -10), ("joystick.buttons.stop", 0), ("joystick.buttons.take_control", "A"),
    ("joystick.buttons.fire", 2), ("joystick.axes.roll", 5),
]


def _bridge_name(dotted, value):
    """The parameter the loader must name for ``dotted``."""
    if dotted == "joystick.axes.surge" and value == 0:
        return "bridge.joystick.axes"           # duplicates sway's axis 0
    if dotted == "navigation_filter.gate_probability" and value == 1.0:
        return "bridge.navigation_filter.gate_probability"
    return "bridge." + dotted


@pytest.mark.parametrize("dotted,value", BAD_BRIDGE, ids=[f"{d}={v!r}" for d, v in BAD_BRIDGE])
def test_bad_bridge_parameter(dotted, value):
    _raises(lambda: load_bridge(overrides={dotted: value}), _bridge_name(dotted, value))


def test_bad_bridge_file(tmp_path):
    p = tmp_path / "b.yaml"
    p.write_text("timeouts: [1, 2]\n")
    _raises(lambda: load_bridge(p), "bridge.timeouts")
    p.write_text("timeouts: {navigation: 1.0\n")
    with pytest.raises(ParameterError):
        load_bridge(p)
    with pytest.raises(ParameterError):
        parse_bridge([1, 2])   # type: ignore[arg-type]
