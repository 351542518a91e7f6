"""Closed-loop scenarios (``config/scenarios/*.yaml``): current, sensor noise, link, plant, limits.

The ``plant:`` section (SPEC section 10) lets a simulator fly a plant other than the
controller's model: ``coefficients`` (``current`` | ``previous`` | a coefficients YAML path),
``thruster_time_constant`` [s] (first-order lag of each thruster's force, >= 0) and
``thrust_scale`` (delivered / commanded thrust, > 0). Third round (SPEC 12): ``thrust_matrix``
(a named configuration of ``vehicle.yaml``, e.g. ``article``: a plant whose thrusters are wired
with the other matrix than the controller believes; "" = the controller's), ``buoyancy_mass``
[kg] (the plant's buoyancy as a mass; 0 = Table 1's volume), ``max_thrust`` [N] (the plant's
thruster force at setpoint +-1, the curves stretched to it; 0 = the tables' maxima) and
``model``: a named plant of ``config/plants/<model>.yaml`` (a ``plant:`` section) giving the
defaults of every other key, e.g. ``cola2_girona500``, COLA2's own Girona500 simulation model.
The controller and the filter always use ``config/``'s model.

``vehicle_side`` (SPEC 12): ``cola2`` (default: the vehicle's COLA2 software, ``vehicle/cola2/``:
setpoints selector, co-publishing controller, heartbeat, captain, safety supervisor) or
``passive`` (the vehicle obeys whatever arrives, the 0.3 s watchdog); ``safety_events``: a
schedule ``[{t, level, text}]`` of recovery actions the vehicle raises (tests);
``thrusters_enabled_at_start`` (true: the simulated vehicle's thrusters start enabled).

Overrides use the one mechanism of :mod:`g500_onshore.params.core`: dotted scenario keys
(``{"link.delay": 0.3, "plant.coefficients": "previous"}``), as a campaign grid names them.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Mapping

from .control import CONTROL_MODES
from .core import (CONFIG_DIR, ParameterError, boolean, check_keys, config_path, integer, load_yaml, mapping, number,
                   parse_with_overrides, vector)
from .limits import within
from .vehicle import HydroCoefficients, load_coefficients

__all__ = [
    "BUILTIN_SCENARIOS",
    "PLANT_COEFFICIENTS",
    "NavigationNoise",
    "LinkParams",
    "PlantParams",
    "ScenarioParams",
    "parse_scenario",
    "scenario_from_mapping",
    "scenario_path",
    "load_scenario",
    "resolve_plant_coefficients",
    "VEHICLE_SIDES",
    "plant_model_path",
]

BUILTIN_SCENARIOS = ("paper", "harsh")

#: Named plant coefficient sets -> their file in ``config/`` (Table 2's two columns).
PLANT_COEFFICIENTS = {"current": "coefficients_current.yaml", "previous": "coefficients_previous.yaml"}


@dataclass(frozen=True)
class NavigationNoise:
    """Standard deviations of the navigation sensor model (Gaussian, seeded); 0: none."""

    position: float = 0.0      # N, E [m]
    depth: float = 0.0         # D [m]
    yaw_deg: float = 0.0       # psi [deg]
    velocity: float = 0.0      # u, v, w (DVL) [m/s]
    yaw_rate_deg: float = 0.0  # r [deg/s]


@dataclass(frozen=True)
class LinkParams:
    """WiFi buoy link: one-way delay, jitter (std of the delay), loss probability, outages;
    the defaults are a perfect link."""

    delay: float = 0.0
    jitter: float = 0.0
    loss: float = 0.0
    outages: tuple[tuple[float, float], ...] = ()   # (start [s], duration [s])


@dataclass(frozen=True)
class PlantParams:
    """The simulated plant where it differs from the controller's model (SPEC section 10);
    the defaults are the model itself."""

    coefficients: str = "current"        # current | previous | path to a coefficients YAML
    thruster_time_constant: float = 0.0  # [s] first-order lag of each thruster's force
    thrust_scale: float = 1.0            # delivered / commanded thrust
    thrust_matrix: str = ""              # a configuration of vehicle.yaml; "" = the controller's
    buoyancy_mass: float = 0.0           # [kg] buoyancy as a mass; 0 = Table 1's volume
    max_thrust: float = 0.0              # [N] force at setpoint +-1; 0 = the tables' maxima
    model: str = ""                      # named plant (config/plants/<model>.yaml), "" = none
    #: fly a coefficients file that g500 identify flagged (unfit data, issue 22)
    accept_flagged: bool = False


@dataclass(frozen=True)
class ScenarioParams:
    """A closed-loop run's environment: current, sensor noise, link, plant, limits, seed."""

    name: str = "custom"
    mode: str | None = None            # control mode; None = the controller file's default
    current_speed: float = 0.0         # [m/s]
    current_direction_deg: float = 0.0  # direction the water flows towards, from North, clockwise
    navigation_noise: NavigationNoise = NavigationNoise()
    link: LinkParams = LinkParams()
    max_time: float = 600.0            # [s] of mission time before the run is declared failed
    seed: int = 1
    #: initial (N, E, D, yaw_deg) of the vehicle; None: at the first waypoint, facing the first leg
    start: tuple[float, float, float, float] | None = None
    plant: PlantParams = PlantParams()
    vehicle_side: str = "cola2"          # cola2 | passive (SPEC 12)
    safety_events: tuple[tuple[float, int, str], ...] = ()
    thrusters_enabled_at_start: bool = True

    @property
    def current_ned(self) -> tuple[float, float, float]:
        a = math.radians(self.current_direction_deg)
        return (self.current_speed * math.cos(a), self.current_speed * math.sin(a), 0.0)


_KEYS = ("name", "mode", "current", "navigation_noise", "link", "max_time", "seed", "start", "plant",
         "vehicle_side", "safety_events", "thrusters_enabled_at_start")
VEHICLE_SIDES = ("cola2", "passive")


def plant_model_path(name: str) -> Path:
    """The file of a named plant (``config/plants/<name>.yaml``)."""
    return CONFIG_DIR / "plants" / f"{name}.yaml"


def _named_plant(name: str, value: Any) -> Mapping[str, Any]:
    if not isinstance(value, str) or not value.strip():
        raise ParameterError(name, f"must name a plant of config/plants/, got {value!r}")
    p = plant_model_path(value.strip())
    if not p.is_file():
        known = sorted(q.stem for q in (CONFIG_DIR / "plants").glob("*.yaml")
                       if "plant" in load_yaml(q, name))
        raise ParameterError(name, f"no plant {value!r} (named plants: {', '.join(known) or 'none'})")
    data = load_yaml(p, name)
    if "plant" not in data:
        raise ParameterError(name, f"{p.name} has no 'plant' section (a coefficients file is named by "
                                   f"plant.coefficients)")
    sub = mapping(f"{name}:{p.name}.plant", data["plant"])
    if "model" in sub:
        raise ParameterError(f"{name}:{p.name}.plant.model", "a named plant cannot name another")
    return sub


def _plant_coefficients_name(name: str, value: Any) -> str:
    if not isinstance(value, (str, os.PathLike)) or not str(value).strip():
        raise ParameterError(name, f"must be {' or '.join(PLANT_COEFFICIENTS)} or a coefficients file, got {value!r}")
    s = str(value).strip()
    if s not in PLANT_COEFFICIENTS and not config_path(s).is_file():
        raise ParameterError(name, f"must be {' or '.join(PLANT_COEFFICIENTS)} or a readable coefficients "
                                   f"file, got {s!r}")
    return s


def _plant(m: Mapping[str, Any]) -> PlantParams:
    n = "scenario.plant"
    check_keys(n, m, (f.name for f in fields(PlantParams)))
    model = ""
    if m.get("model") not in (None, ""):
        model = str(m["model"]).strip()
        base = _named_plant(f"{n}.model", m["model"])
        check_keys(f"{n}.model:{model}", base, (f.name for f in fields(PlantParams)))
        m = {**base, **{k: v for k, v in m.items() if k != "model"}}
    d = PlantParams()
    matrix = m.get("thrust_matrix", d.thrust_matrix)
    if not isinstance(matrix, str):
        raise ParameterError(f"{n}.thrust_matrix", f"must name a configuration of vehicle.yaml, got {matrix!r}")
    plant = PlantParams(
        model=model,
        thrust_matrix=matrix.strip(),
        buoyancy_mass=number(f"{n}.buoyancy_mass", m.get("buoyancy_mass", d.buoyancy_mass), nonneg=True, hi=1e4),
        max_thrust=number(f"{n}.max_thrust", m.get("max_thrust", d.max_thrust), nonneg=True, hi=1e4),
        coefficients=_plant_coefficients_name(f"{n}.coefficients", m.get("coefficients", d.coefficients)),
        thruster_time_constant=number(f"{n}.thruster_time_constant",
                                      m.get("thruster_time_constant", d.thruster_time_constant), nonneg=True),
        thrust_scale=number(f"{n}.thrust_scale", m.get("thrust_scale", d.thrust_scale), positive=True, hi=2.0),
        accept_flagged=boolean(f"{n}.accept_flagged", m.get("accept_flagged", d.accept_flagged)),
    )
    within(f"{n}.thruster_time_constant", plant.thruster_time_constant, "max_thruster_time_constant", " s")
    return plant


def max_time(name: str, value: Any) -> float:
    """A mission time limit [s]: > 0 and within ``config/limits.yaml`` (``simulation.max_time``)."""
    return within(name, number(name, value, positive=True), "max_time", " s")


def parse_scenario(data: Mapping[str, Any], default_name: str = "custom") -> ScenarioParams:
    """Check a scenario mapping (the shape of ``config/scenarios/*.yaml``)."""
    data = mapping("scenario", data)
    check_keys("scenario", data, _KEYS)
    mode = data.get("mode")
    if mode is not None and mode not in CONTROL_MODES:
        raise ParameterError("scenario.mode", f"must be one of {', '.join(CONTROL_MODES)}, got {mode!r}")
    cur = mapping("scenario.current", data.get("current"))
    check_keys("scenario.current", cur, ("speed", "direction_deg"))
    nn = mapping("scenario.navigation_noise", data.get("navigation_noise"))
    names = [f.name for f in fields(NavigationNoise)]
    noise = NavigationNoise(**{k: number(f"scenario.navigation_noise.{k}", nn.get(k, 0.0), nonneg=True)
                               for k in names})
    check_keys("scenario.navigation_noise", nn, names)
    ln = mapping("scenario.link", data.get("link"))
    check_keys("scenario.link", ln, (f.name for f in fields(LinkParams)))
    outages = []
    for i, o in enumerate(ln.get("outages") or []):
        if isinstance(o, Mapping):
            o = (o.get("start"), o.get("duration"))
        start, dur = vector(f"scenario.link.outages[{i}]", o, 2)
        if start < 0 or dur <= 0:
            raise ParameterError(f"scenario.link.outages[{i}]", "start must be >= 0 and duration > 0")
        outages.append((start, dur))
    link = LinkParams(
        delay=number("scenario.link.delay", ln.get("delay", 0.0), nonneg=True),
        jitter=number("scenario.link.jitter", ln.get("jitter", 0.0), nonneg=True),
        loss=number("scenario.link.loss", ln.get("loss", 0.0), lo=0.0, hi=1.0),
        outages=tuple(outages),
    )
    seed = integer("scenario.seed", data.get("seed", 1), lo=0, what="a non-negative integer")
    start = None
    if data.get("start") is not None:
        st = mapping("scenario.start", data["start"])
        check_keys("scenario.start", st, ("north", "east", "depth", "yaw_deg"))
        start = (number("scenario.start.north", st.get("north", 0.0)),
                 number("scenario.start.east", st.get("east", 0.0)),
                 number("scenario.start.depth", st.get("depth", 0.0), nonneg=True),
                 number("scenario.start.yaw_deg", st.get("yaw_deg", 0.0)))
    return ScenarioParams(
        name=str(data.get("name", default_name)),
        start=start,
        mode=mode,
        current_speed=within("scenario.current.speed", number("scenario.current.speed", cur.get("speed", 0.0),
                                                              nonneg=True), "max_current_speed", " m/s"),
        current_direction_deg=number("scenario.current.direction_deg", cur.get("direction_deg", 0.0)),
        navigation_noise=noise,
        link=link,
        max_time=max_time("scenario.max_time", data.get("max_time", 600.0)),
        seed=seed,
        plant=_plant(mapping("scenario.plant", data.get("plant"))),
        vehicle_side=_vehicle_side(data.get("vehicle_side", "cola2")),
        safety_events=_safety_events(data.get("safety_events")),
        thrusters_enabled_at_start=boolean("scenario.thrusters_enabled_at_start",
                                           data.get("thrusters_enabled_at_start", True)),
    )


def _vehicle_side(value: Any) -> str:
    if value not in VEHICLE_SIDES:
        raise ParameterError("scenario.vehicle_side", f"must be one of {', '.join(VEHICLE_SIDES)}, got {value!r}")
    return str(value)


def _safety_events(value: Any) -> tuple[tuple[float, int, str], ...]:
    """``[{t, level, text}]`` (levels of cola2_msgs/RecoveryAction, 0-5; level 0 clears)."""
    if value in (None, ""):
        return ()
    if not isinstance(value, (list, tuple)):
        raise ParameterError("scenario.safety_events", f"must be a list of {{t, level, text}}, got {value!r}")
    out = []
    for i, ev in enumerate(value):
        k = f"scenario.safety_events[{i}]"
        ev = mapping(k, ev)
        check_keys(k, ev, ("t", "level", "text"))
        t = number(f"{k}.t", ev.get("t"), nonneg=True)
        level = integer(f"{k}.level", ev.get("level"), lo=0, hi=5)
        out.append((t, level, str(ev.get("text", ""))))
    return tuple(sorted(out, key=lambda e: e[0]))


def scenario_from_mapping(data: Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
                          default_name: str = "custom") -> ScenarioParams:
    """A scenario mapping with dotted-key ``overrides`` applied (``{"link.delay": 0.3,
    "plant.coefficients": "previous"}``); an unknown key is a ParameterError naming it
    (``scenario.link.delayy``)."""
    return parse_with_overrides(lambda d: parse_scenario(d, default_name), mapping("scenario", data),
                                overrides, "scenario")


def scenario_path(name_or_path: str | os.PathLike[str]) -> Path:
    """The file of a built-in scenario (``paper``, ``harsh``) or the given scenario file."""
    s = str(name_or_path)
    if s in BUILTIN_SCENARIOS:
        return CONFIG_DIR / "scenarios" / f"{s}.yaml"
    p = Path(s)
    if not p.is_file():
        raise ParameterError("scenario", f"{s!r} is neither a built-in scenario "
                             f"({', '.join(BUILTIN_SCENARIOS)}) nor a readable file")
    return p


def load_scenario(name_or_path: str | os.PathLike[str],
                  overrides: Mapping[str, Any] | None = None) -> ScenarioParams:
    """A built-in scenario by name (``paper``, ``harsh``) or a scenario YAML file, with
    optional dotted-key ``overrides`` (see :func:`scenario_from_mapping`)."""
    p = scenario_path(name_or_path)
    return scenario_from_mapping(load_yaml(p, "scenario"), overrides, default_name=p.stem)


def resolve_plant_coefficients(name_or_path: str | os.PathLike[str], accept_flagged: bool = False
                               ) -> HydroCoefficients:
    """The plant's Table 2 set: ``current`` / ``previous`` (``config/coefficients_*.yaml``)
    or a coefficients file (absolute, relative to the working folder, or in ``config/``); a
    file ``g500 identify`` flagged only with ``accept_flagged``."""
    s = _plant_coefficients_name("scenario.plant.coefficients", name_or_path)
    return load_coefficients(config_path(PLANT_COEFFICIENTS.get(s, s)), accept_flagged=accept_flagged)
