"""Typed parameters of the product, loaded from the YAML files in ``config/``.

Every table of the article and every setting lives once, in ``config/``; this package turns
those files into frozen dataclasses and checks them, all in one way (:mod:`.core`): a bad
value raises :class:`ParameterError`, whose message names the dotted parameter
(``vehicle.mass``, ``mission.coverage.width``, ``scenario.plant.thrust_scale``,
``bridge.timeouts.joystick``), and every loader takes dotted-key overrides through
:func:`apply_overrides`.

=================  ==========================================================
:mod:`.core`       ParameterError, load_yaml, validators, apply_overrides
:mod:`.vehicle`    ``vehicle.yaml``, ``coefficients_*.yaml`` (Tables 1-2)
:mod:`.control`    ``controller.yaml`` (Table 3 and the pathframe mode)
:mod:`.mission`    mission files (coverage rectangle or waypoints)
:mod:`.scenario`   ``scenarios/*.yaml`` (current, noise, link, plant)
:mod:`.bridge`     ``bridge.yaml`` (filter, arbiter, joystick, clock, access, viz)
:mod:`.topics`     ``topics.yaml`` (ROS topic names)
:mod:`.limits`     ``limits.yaml`` (bounds on every size a user types)
=================  ==========================================================

Nothing here imports ROS.
"""
from __future__ import annotations

from .bridge import (CAPTAIN_STATES, OUTPUT_MODES, BodyForceSettings, Cola2Settings, OutputSettings, ThrusterCheckSettings,
                     AccessSettings, ArbiterSettings, BridgeSettings, ClockSettings, JoystickSettings,
                     NavFilterSettings, ProcessNoise, SigmaFloors, VizSettings, load_bridge, parse_access,
                     parse_bridge, parse_clock, parse_viz)
from .control import (CONTROL_MODES, ControllerParams, PathframeSettings, PidGains, PredictionSettings,
                      load_controller, parse_controller)
from .core import (CONFIG_DIR, ParameterError, apply_overrides, check_keys, config_path, flatten, load_yaml,
                   mapping, number, vector)
from .limits import Limits, load_limits
from .mission import CoverageSpec, MissionSpec, load_mission, mission_to_mapping, parse_mission
from .scenario import (BUILTIN_SCENARIOS, LinkParams, NavigationNoise, PlantParams, ScenarioParams, load_scenario,
                       parse_scenario, resolve_plant_coefficients, scenario_from_mapping, scenario_path)
from .topics import Topics, load_topics
from .vehicle import (Cola2SideParams, HydroCoefficients, load_cola2_side, ThrusterParams, ThrusterPolynomial, VehicleParams, load_coefficients,
                      load_vehicle, parse_vehicle)

__all__ = [
    "CONFIG_DIR",
    "ParameterError",
    "HydroCoefficients",
    "ThrusterPolynomial",
    "ThrusterParams",
    "VehicleParams",
    "Cola2SideParams",
    "load_cola2_side",
    "PidGains",
    "PathframeSettings",
    "PredictionSettings",
    "ControllerParams",
    "CONTROL_MODES",
    "CoverageSpec",
    "MissionSpec",
    "NavigationNoise",
    "LinkParams",
    "PlantParams",
    "ScenarioParams",
    "BUILTIN_SCENARIOS",
    "SigmaFloors",
    "ProcessNoise",
    "NavFilterSettings",
    "JoystickSettings",
    "ArbiterSettings",
    "VizSettings",
    "ClockSettings",
    "AccessSettings",
    "BridgeSettings",
    "Topics",
    "load_yaml",
    "config_path",
    "apply_overrides",
    "flatten",
    "check_keys",
    "mapping",
    "number",
    "vector",
    "load_coefficients",
    "load_vehicle",
    "parse_vehicle",
    "load_controller",
    "parse_controller",
    "load_mission",
    "parse_mission",
    "mission_to_mapping",
    "load_scenario",
    "parse_scenario",
    "scenario_from_mapping",
    "scenario_path",
    "resolve_plant_coefficients",
    "parse_viz",
    "parse_clock",
    "parse_access",
    "parse_bridge",
    "load_bridge",
    "OUTPUT_MODES",
    "CAPTAIN_STATES",
    "BodyForceSettings",
    "Cola2Settings",
    "OutputSettings",
    "ThrusterCheckSettings",
    "load_topics",
    "Limits",
    "load_limits",
]
