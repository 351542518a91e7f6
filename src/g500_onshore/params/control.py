"""Guidance and control parameters (Section 3.1-3.2, Table 3; ``config/controller.yaml``)."""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from .core import (CONFIG_DIR, ParameterError, apply_overrides, boolean, check_keys, load_yaml, mapping,
                   number, vector)

__all__ = [
    "CONTROL_MODES",
    "PidGains",
    "PathframeSettings",
    "ControllerParams",
    "parse_controller",
    "load_controller",
]

CONTROL_MODES = ("paper", "pathframe")


@dataclass(frozen=True)
class PidGains:
    """One PID of Table 3. ``integral_limit`` bounds |ki * integral| (anti-windup) [N or N m]."""

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    integral_limit: float = math.inf


@dataclass(frozen=True)
class PredictionSettings:
    """``modes.pathframe.prediction`` of ``config/controller.yaml`` (``gnc/prediction.py``):
    ``enabled`` (false: control on the filter's estimate), ``transit`` [s] the expected
    downlink transit or None for ``auto`` (the fixes' measured age: a symmetric link), ``lag``
    [s] the expected thruster time constant, the rollout ``step`` [s], the disturbance
    observer's time constant [s] (0: none), the bound of that estimate per axis (N, E, D [N],
    yaw [N m]) and the longest rollout [s]."""

    enabled: bool
    transit: float | None
    lag: float
    step: float
    observer_time_constant: float
    disturbance_limit: tuple[float, float, float, float]
    max_horizon: float


@dataclass(frozen=True)
class PathframeSettings:
    """The ``modes.pathframe`` section of ``config/controller.yaml`` (``gnc/control.py``, whose
    docstring and docs/control_design.md give the design): along-track ``cruise_speed`` [m/s]
    and ``approach_deceleration`` [m/s^2]; the LOS gains of this mode (Eq. 15); the loops'
    bandwidths [rad/s] with no delay, damping ratios and integral ratios (gains by pole
    placement on the model's inertia); ``delay_phase`` [rad] of the bandwidth schedule; the
    integrals' bounds [N, N m]; the along-track share of the thrust left after heave, yaw and
    the cross-track force; the feed-forward switches; the crab into a
    steady cross force (``max_crab_deg``); and the loop-delay ``prediction``."""

    cruise_speed: float
    approach_deceleration: float
    los_kp: float
    los_ki: float
    bandwidth_position: float
    bandwidth_depth: float
    bandwidth_yaw: float
    bandwidth_speed: float
    damping_ratio: float
    yaw_damping_ratio: float
    integral_ratio: float
    speed_integral_ratio: float
    delay_phase: float
    integral_limit: float
    yaw_integral_limit: float
    along_share: float
    along_floor: float
    buoyancy_feedforward: bool
    damping_feedforward: bool
    disturbance_feedforward: bool
    crab_into_disturbance: bool
    max_crab_deg: float
    prediction: PredictionSettings


@dataclass(frozen=True)
class ControllerParams:
    """Guidance and control parameters (Section 3.1-3.2, Table 3).

    ``mode``: ``"paper"`` reproduces the article's scheme (the Table 3 PIDs only);
    ``"pathframe"`` is the product's default and uses ``pathframe`` as well (the
    ``modes.pathframe`` section, always loaded, so that a mode switch needs no reload).
    """

    rate_hz: float
    mode: str
    north: PidGains
    east: PidGains
    down: PidGains
    yaw: PidGains
    los: PidGains
    pathframe: PathframeSettings

    @property
    def los_gains(self) -> PidGains:
        """The LOS gains of Eq. 15 in the active mode."""
        if self.mode == "pathframe":
            return PidGains(self.pathframe.los_kp, self.pathframe.los_ki, 0.0, self.los.integral_limit)
        return self.los


def _pid(name: str, value: Any) -> PidGains:
    m = mapping(name, value)
    check_keys(name, m, ("kp", "ki", "kd", "integral_limit"))
    if "kp" not in m:
        raise ParameterError(f"{name}.kp", "missing")
    return PidGains(
        kp=number(f"{name}.kp", m["kp"], nonneg=True),
        ki=number(f"{name}.ki", m.get("ki", 0.0), nonneg=True),
        kd=number(f"{name}.kd", m.get("kd", 0.0), nonneg=True),
        integral_limit=(math.inf if m.get("integral_limit") is None
                        else number(f"{name}.integral_limit", m["integral_limit"], positive=True)),
    )


def _prediction(m: Mapping[str, Any], n: str) -> PredictionSettings:
    keys = PredictionSettings.__dataclass_fields__
    check_keys(n, m, keys)
    for k in keys:
        if k not in m:
            raise ParameterError(f"{n}.{k}", "missing")
    transit = m["transit"]
    lim = vector(f"{n}.disturbance_limit", m["disturbance_limit"], 4)
    for i, v in enumerate(lim):
        if v < 0.0:
            raise ParameterError(f"{n}.disturbance_limit[{i}]", f"must be >= 0, got {v!r}")
    return PredictionSettings(
        enabled=boolean(f"{n}.enabled", m["enabled"]),
        transit=None if transit == "auto" else number(f"{n}.transit", transit, nonneg=True),
        lag=number(f"{n}.lag", m["lag"], nonneg=True),
        step=number(f"{n}.step", m["step"], positive=True),
        observer_time_constant=number(f"{n}.observer_time_constant", m["observer_time_constant"], nonneg=True),
        disturbance_limit=lim,  # type: ignore[arg-type]
        max_horizon=number(f"{n}.max_horizon", m["max_horizon"], positive=True),
    )


def _pathframe(m: Mapping[str, Any]) -> PathframeSettings:
    n = "controller.modes.pathframe"
    keys = PathframeSettings.__dataclass_fields__
    check_keys(n, m, keys)
    for k in keys:
        if k not in m:
            raise ParameterError(f"{n}.{k}", "missing")
    positive = {"cruise_speed", "approach_deceleration", "integral_limit", "step"}
    flags = {"buoyancy_feedforward", "damping_feedforward", "disturbance_feedforward", "crab_into_disturbance"}
    vals: dict[str, Any] = {}
    for k in keys:
        if k in flags:
            vals[k] = boolean(f"{n}.{k}", m[k])
        elif k == "prediction":
            vals[k] = _prediction(mapping(f"{n}.prediction", m[k]), f"{n}.prediction")
        else:
            vals[k] = number(f"{n}.{k}", m[k], positive=k in positive, nonneg=k not in positive)
    if not 0.0 < vals["along_share"] <= 1.0:
        raise ParameterError(f"{n}.along_share", f"must be in (0, 1], got {vals['along_share']!r}")
    if not 0.0 <= vals["along_floor"] <= 1.0:
        raise ParameterError(f"{n}.along_floor", f"must be in [0, 1], got {vals['along_floor']!r}")
    return PathframeSettings(**vals)


def parse_controller(data: Mapping[str, Any], mode: str | None = None) -> ControllerParams:
    """Check a controller mapping (the shape of ``config/controller.yaml``); ``mode``
    overrides the file's mode."""
    data = mapping("controller", data)
    check_keys("controller", data, ("rate_hz", "mode", "pid", "los", "modes"))
    m = str(mode if mode is not None else data.get("mode"))
    if m not in CONTROL_MODES:
        raise ParameterError("controller.mode", f"must be one of {', '.join(CONTROL_MODES)}, got {m!r}")
    pid = mapping("controller.pid", data.get("pid"))
    check_keys("controller.pid", pid, ("north", "east", "down", "yaw"))
    modes = mapping("controller.modes", data.get("modes"))
    check_keys("controller.modes", modes, CONTROL_MODES)
    check_keys("controller.modes.paper", mapping("controller.modes.paper", modes.get("paper")), ())
    return ControllerParams(
        rate_hz=number("controller.rate_hz", data.get("rate_hz"), positive=True),
        mode=m,
        north=_pid("controller.pid.north", pid.get("north")),
        east=_pid("controller.pid.east", pid.get("east")),
        down=_pid("controller.pid.down", pid.get("down")),
        yaw=_pid("controller.pid.yaw", pid.get("yaw")),
        los=_pid("controller.los", data.get("los")),
        pathframe=_pathframe(mapping("controller.modes.pathframe", modes.get("pathframe"))),
    )


def load_controller(path: str | os.PathLike[str] | None = None, mode: str | None = None,
                    overrides: Mapping[str, Any] | None = None) -> ControllerParams:
    """Load ``config/controller.yaml`` (or ``path``); ``mode`` overrides the file's mode;
    ``overrides`` maps dotted names to values (``{"modes.pathframe.cruise_speed": 0.5}``)."""
    p = Path(path) if path is not None else CONFIG_DIR / "controller.yaml"
    return parse_controller(apply_overrides(load_yaml(p, "controller"), overrides, "controller"), mode)
