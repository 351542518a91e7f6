"""Closed-loop scenarios (``config/scenarios/*.yaml``): current, sensor noise, link, plant, limits.

The ``plant:`` section (SPEC section 10) lets a simulator fly a plant other than the
controller's model: ``coefficients`` (``current`` | ``previous`` | a coefficients YAML path),
``thruster_time_constant`` [s] (first-order lag of each thruster's force, >= 0) and
``thrust_scale`` (delivered / commanded thrust, > 0). The controller and the filter always use
``config/``'s model.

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
from .core import (CONFIG_DIR, ParameterError, check_keys, config_path, integer, load_yaml, mapping, number,
                   parse_with_overrides, vector)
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

    @property
    def current_ned(self) -> tuple[float, float, float]:
        a = math.radians(self.current_direction_deg)
        return (self.current_speed * math.cos(a), self.current_speed * math.sin(a), 0.0)


_KEYS = ("name", "mode", "current", "navigation_noise", "link", "max_time", "seed", "start", "plant")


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
    d = PlantParams()
    return PlantParams(
        coefficients=_plant_coefficients_name(f"{n}.coefficients", m.get("coefficients", d.coefficients)),
        thruster_time_constant=number(f"{n}.thruster_time_constant",
                                      m.get("thruster_time_constant", d.thruster_time_constant), nonneg=True, hi=10.0),
        thrust_scale=number(f"{n}.thrust_scale", m.get("thrust_scale", d.thrust_scale), positive=True, hi=2.0),
        accept_flagged=_flag(f"{n}.accept_flagged", m.get("accept_flagged", d.accept_flagged)),
    )


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ParameterError(name, f"must be true or false, got {value!r}")
    return value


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
        current_speed=number("scenario.current.speed", cur.get("speed", 0.0), nonneg=True),
        current_direction_deg=number("scenario.current.direction_deg", cur.get("direction_deg", 0.0)),
        navigation_noise=noise,
        link=link,
        max_time=number("scenario.max_time", data.get("max_time", 600.0), positive=True),
        seed=seed,
        plant=_plant(mapping("scenario.plant", data.get("plant"))),
    )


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
