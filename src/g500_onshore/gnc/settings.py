"""Typed settings of the onshore bridge core, loaded from ``config/bridge.yaml``.

Three groups (SPEC section 6): the navigation filter (:class:`NavFilterSettings`, used by
:mod:`g500_onshore.gnc.navigation`), the priority arbiter with its joystick mapping
(:class:`ArbiterSettings`, :class:`JoystickSettings`, used by :mod:`g500_onshore.gnc.arbiter`),
and the timeouts, which the loader distributes into those two. A bad value raises
:class:`~g500_onshore.params.ParameterError` naming the dotted parameter
(``bridge.navigation_filter.max_age``, ...).

Angles are degrees in the YAML file (``*_deg`` keys) and radians in the dataclasses.
Sections of the file other than ``timeouts``, ``navigation_filter``, ``arbiter`` and
``joystick`` belong to the bridge node's own loader and are ignored here.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from scipy.stats import chi2

from g500_onshore.params import CONFIG_DIR, ParameterError, _mapping, _number, load_yaml

__all__ = [
    "SigmaFloors",
    "ProcessNoise",
    "NavFilterSettings",
    "JoystickSettings",
    "ArbiterSettings",
    "BridgeSettings",
    "parse_bridge",
    "load_bridge",
]

_P = "bridge"


@dataclass(frozen=True)
class SigmaFloors:
    """Measurement standard deviations used when NavSts reports no (or a smaller) variance.

    The measurement variance of a channel is ``max(reported variance, floor**2)``; NavSts has
    no variance field for (u, v, w, r), so those always use the floor.
    """

    north: float = 0.1          # [m]
    east: float = 0.1           # [m]
    depth: float = 0.05         # [m]
    yaw: float = math.radians(0.5)        # [rad]
    velocity: float = 0.02      # [m/s]
    yaw_rate: float = math.radians(0.5)   # [rad/s]


@dataclass(frozen=True)
class ProcessNoise:
    """Spectral densities (as standard deviations per sqrt(Hz)) of the constant-velocity model."""

    acceleration: float = 0.1             # [m/s^2/sqrt(Hz)] on u, v
    vertical_acceleration: float = 0.05   # [m/s^2/sqrt(Hz)] on w
    yaw_acceleration: float = math.radians(5.0)  # [rad/s^2/sqrt(Hz)] on r
    position: float = 0.01                # [m/sqrt(s)] random walk on N, E, D
    yaw: float = math.radians(0.1)        # [rad/sqrt(s)] random walk on psi


@dataclass(frozen=True)
class NavFilterSettings:
    """Gates and noise of :class:`g500_onshore.gnc.navigation.NavigationFilter`.

    ``gate_threshold`` is the chi-square (3 degrees of freedom) quantile of
    ``gate_probability``; it is derived, not read. ``frozen_after = None`` disables the
    frozen-stream check (e.g. for a noise-free simulated navigator at rest).
    """

    max_age: float = 1.0
    future_tolerance: float = 0.25
    duplicate_tolerance: float = 1e-6
    reject_zero_latlon: bool = True
    gate_probability: float = 0.99999
    reinit_after: int = 5
    reinit_consistency: float = 2.0
    reinit_gap: float = 5.0
    frozen_after: float | None = 2.0
    max_position_sigma: float = 5.0
    sigma_floor: SigmaFloors = SigmaFloors()
    process_noise: ProcessNoise = ProcessNoise()
    gate_threshold: float = field(init=False, repr=False, compare=False, default=0.0)
    #: chi-square (1 degree of freedom) quantile of ``gate_probability``: the gate on each of
    #: the yaw, DVL velocity and yaw-rate innovations (y_i^2 / S_ii), derived as well
    gate_threshold_component: float = field(init=False, repr=False, compare=False, default=0.0)

    def __post_init__(self) -> None:
        if not (0.0 < self.gate_probability < 1.0):
            raise ParameterError(f"{_P}.navigation_filter.gate_probability",
                                 f"must lie in (0, 1), got {self.gate_probability!r}")
        object.__setattr__(self, "gate_threshold", float(chi2.ppf(self.gate_probability, 3)))
        object.__setattr__(self, "gate_threshold_component", float(chi2.ppf(self.gate_probability, 1)))


@dataclass(frozen=True)
class JoystickSettings:
    """sensor_msgs/Joy -> body wrench [X, Y, Z, N] mapping and the operator's buttons.

    ``axes`` are the Joy axis indices of (surge, sway, heave, yaw); ``signs`` multiply them;
    ``max_wrench`` [N, N, N, N m] is the wrench at full deflection; ``deadband`` is applied
    before scaling (rescaled, so that the output is continuous). ``timeout`` [s]: a joystick
    holding control with no valid message for this long commands zero thrust.
    """

    axes: tuple[int, int, int, int] = (1, 0, 4, 3)
    signs: tuple[float, float, float, float] = (1.0, -1.0, -1.0, -1.0)
    deadband: float = 0.05
    max_wrench: tuple[float, float, float, float] = (150.0, 80.0, 150.0, 40.0)
    button_take_control: int = 0
    button_stop: int = 1
    timeout: float = 0.5

    @property
    def min_axes(self) -> int:
        return max(self.axes) + 1

    @property
    def min_buttons(self) -> int:
        return max(self.button_take_control, self.button_stop) + 1


@dataclass(frozen=True)
class ArbiterSettings:
    """Priority arbiter (joystick > safety > autonomy) parameters.

    ``nav_timeout`` [s]: navigation older than this withholds autonomous thrust;
    ``nav_latch_after`` [s] (or None): unusable navigation for this long latches autonomy off
    until ``resume()``; ``safety_timeout`` [s] (or None): a supervisor status older than this
    counts as lost (only once one was received); ``abort_level``: supervisor
    ``recovery_action`` at or above which autonomy is latched off. ``frame_ids`` maps each
    source ("joystick", "stop", "safety", "autonomy", "idle") to the COLA2 setpoint frame_id.
    """

    joystick: JoystickSettings = JoystickSettings()
    nav_timeout: float = 1.0
    nav_latch_after: float | None = 5.0
    safety_timeout: float | None = None
    abort_level: int = 2
    frame_ids: Mapping[str, str] = field(default_factory=lambda: {
        "joystick": "open_loop", "stop": "open_loop", "safety": "girona500/base_link",
        "autonomy": "girona500/base_link", "idle": "girona500/base_link"})


@dataclass(frozen=True)
class BridgeSettings:
    navigation: NavFilterSettings
    arbiter: ArbiterSettings
    source: str = ""


# --------------------------------------------------------------------------- parsing helpers

def _check_keys(name: str, m: Mapping[str, Any], known: set[str]) -> None:
    unknown = sorted(set(m) - known)
    if unknown:
        raise ParameterError(f"{name}.{unknown[0]}", f"unknown key; expected one of {', '.join(sorted(known))}")


def _index(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ParameterError(name, f"must be a non-negative integer index, got {value!r}")
    return int(value)


def _optional(name: str, value: Any, **kw: Any) -> float | None:
    return None if value is None else _number(name, value, **kw)


def _bool(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ParameterError(name, f"must be true or false, got {value!r}")
    return value


def _apply_overrides(data: dict[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Apply ``{"section.key[.sub]": value}`` overrides to a (copied) nested mapping."""
    out: dict[str, Any] = {k: (dict(v) if isinstance(v, Mapping) else v) for k, v in data.items()}
    for dotted, value in overrides.items():
        parts = str(dotted).split(".")
        node = out
        for i, p in enumerate(parts[:-1]):
            child = node.get(p)
            if child is None:
                child = {}
            elif not isinstance(child, Mapping):
                raise ParameterError(f"{_P}.{'.'.join(parts[:i + 1])}", "is not a mapping; cannot override below it")
            child = dict(child)
            node[p] = child
            node = child
        node[parts[-1]] = value
    return out


_AXES = ("surge", "sway", "heave", "yaw")


def _four(name: str, value: Any, default: tuple, conv) -> tuple:
    m = _mapping(name, value)
    _check_keys(name, m, set(_AXES))
    return tuple(conv(f"{name}.{k}", m[k]) if k in m else default[i] for i, k in enumerate(_AXES))


def _parse_filter(m: Mapping[str, Any]) -> NavFilterSettings:
    n = f"{_P}.navigation_filter"
    d = NavFilterSettings()
    _check_keys(n, m, {"max_age", "future_tolerance", "duplicate_tolerance", "reject_zero_latlon",
                       "gate_probability", "reinit_after", "reinit_consistency", "reinit_gap",
                       "frozen_after", "max_position_sigma", "sigma_floor", "process_noise"})
    sf = _mapping(f"{n}.sigma_floor", m.get("sigma_floor"))
    _check_keys(f"{n}.sigma_floor", sf, {"north", "east", "depth", "yaw_deg", "velocity", "yaw_rate_deg"})
    ds = d.sigma_floor
    floors = SigmaFloors(
        north=_number(f"{n}.sigma_floor.north", sf.get("north", ds.north), positive=True),
        east=_number(f"{n}.sigma_floor.east", sf.get("east", ds.east), positive=True),
        depth=_number(f"{n}.sigma_floor.depth", sf.get("depth", ds.depth), positive=True),
        yaw=math.radians(_number(f"{n}.sigma_floor.yaw_deg", sf.get("yaw_deg", math.degrees(ds.yaw)), positive=True)),
        velocity=_number(f"{n}.sigma_floor.velocity", sf.get("velocity", ds.velocity), positive=True),
        yaw_rate=math.radians(_number(f"{n}.sigma_floor.yaw_rate_deg",
                                      sf.get("yaw_rate_deg", math.degrees(ds.yaw_rate)), positive=True)),
    )
    pn = _mapping(f"{n}.process_noise", m.get("process_noise"))
    _check_keys(f"{n}.process_noise", pn, {"acceleration", "vertical_acceleration", "yaw_acceleration_deg",
                                           "position", "yaw_deg"})
    dp = d.process_noise
    noise = ProcessNoise(
        acceleration=_number(f"{n}.process_noise.acceleration", pn.get("acceleration", dp.acceleration),
                             positive=True),
        vertical_acceleration=_number(f"{n}.process_noise.vertical_acceleration",
                                      pn.get("vertical_acceleration", dp.vertical_acceleration), positive=True),
        yaw_acceleration=math.radians(_number(f"{n}.process_noise.yaw_acceleration_deg",
                                              pn.get("yaw_acceleration_deg", math.degrees(dp.yaw_acceleration)),
                                              positive=True)),
        position=_number(f"{n}.process_noise.position", pn.get("position", dp.position), nonneg=True),
        yaw=math.radians(_number(f"{n}.process_noise.yaw_deg", pn.get("yaw_deg", math.degrees(dp.yaw)),
                                 nonneg=True)),
    )
    reinit_after = m.get("reinit_after", d.reinit_after)
    if isinstance(reinit_after, bool) or not isinstance(reinit_after, int) or reinit_after < 1:
        raise ParameterError(f"{n}.reinit_after", f"must be an integer >= 1, got {reinit_after!r}")
    return NavFilterSettings(
        max_age=_number(f"{n}.max_age", m.get("max_age", d.max_age), positive=True),
        future_tolerance=_number(f"{n}.future_tolerance", m.get("future_tolerance", d.future_tolerance), nonneg=True),
        duplicate_tolerance=_number(f"{n}.duplicate_tolerance", m.get("duplicate_tolerance", d.duplicate_tolerance),
                                    nonneg=True),
        reject_zero_latlon=_bool(f"{n}.reject_zero_latlon", m.get("reject_zero_latlon", d.reject_zero_latlon)),
        gate_probability=_number(f"{n}.gate_probability", m.get("gate_probability", d.gate_probability),
                                 positive=True, hi=1.0 - 1e-12),
        reinit_after=reinit_after,
        reinit_consistency=_number(f"{n}.reinit_consistency", m.get("reinit_consistency", d.reinit_consistency),
                                   positive=True),
        reinit_gap=_number(f"{n}.reinit_gap", m.get("reinit_gap", d.reinit_gap), positive=True),
        frozen_after=_optional(f"{n}.frozen_after", m.get("frozen_after", d.frozen_after), positive=True),
        max_position_sigma=_number(f"{n}.max_position_sigma", m.get("max_position_sigma", d.max_position_sigma),
                                   positive=True),
        sigma_floor=floors,
        process_noise=noise,
    )


def _parse_joystick(m: Mapping[str, Any], timeout: float) -> JoystickSettings:
    n = f"{_P}.joystick"
    d = JoystickSettings()
    _check_keys(n, m, {"axes", "signs", "deadband", "max_wrench", "buttons"})
    axes = _four(f"{n}.axes", m.get("axes"), d.axes, _index)
    if len(set(axes)) != 4:
        raise ParameterError(f"{n}.axes", f"surge, sway, heave and yaw need four different axes, got {axes}")
    signs = _four(f"{n}.signs", m.get("signs"), d.signs, lambda nm, v: _number(nm, v, lo=-1.0, hi=1.0))
    wrench = _four(f"{n}.max_wrench", m.get("max_wrench"), d.max_wrench, lambda nm, v: _number(nm, v, nonneg=True))
    b = _mapping(f"{n}.buttons", m.get("buttons"))
    _check_keys(f"{n}.buttons", b, {"take_control", "stop"})
    tc = _index(f"{n}.buttons.take_control", b.get("take_control", d.button_take_control))
    st = _index(f"{n}.buttons.stop", b.get("stop", d.button_stop))
    if tc == st:
        raise ParameterError(f"{n}.buttons.stop", f"must differ from take_control (both {tc})")
    return JoystickSettings(
        axes=axes, signs=signs,
        deadband=_number(f"{n}.deadband", m.get("deadband", d.deadband), nonneg=True, hi=0.95),
        max_wrench=wrench, button_take_control=tc, button_stop=st, timeout=timeout,
    )


_SOURCES = ("joystick", "stop", "safety", "autonomy", "idle")


def parse_bridge(data: Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
                 source: str = "") -> BridgeSettings:
    """Check a bridge mapping (the shape of ``config/bridge.yaml``) and return the settings.

    ``overrides`` maps dotted names to values, e.g. ``{"timeouts.joystick": 1.0}``.
    """
    data = dict(_mapping(_P, data))
    if overrides:
        data = _apply_overrides(data, overrides)
    t = _mapping(f"{_P}.timeouts", data.get("timeouts"))
    _check_keys(f"{_P}.timeouts", t, {"navigation", "joystick", "safety_status", "navigation_latch"})
    da = ArbiterSettings()
    nav_timeout = _number(f"{_P}.timeouts.navigation", t.get("navigation", da.nav_timeout), positive=True)
    joy_timeout = _number(f"{_P}.timeouts.joystick", t.get("joystick", JoystickSettings().timeout), positive=True)
    safety_timeout = _optional(f"{_P}.timeouts.safety_status", t.get("safety_status", da.safety_timeout),
                               positive=True)
    nav_latch = _optional(f"{_P}.timeouts.navigation_latch", t.get("navigation_latch", da.nav_latch_after),
                          positive=True)

    nav = _parse_filter(_mapping(f"{_P}.navigation_filter", data.get("navigation_filter")))
    joy = _parse_joystick(_mapping(f"{_P}.joystick", data.get("joystick")), joy_timeout)

    a = _mapping(f"{_P}.arbiter", data.get("arbiter"))
    _check_keys(f"{_P}.arbiter", a, {"abort_level", "frame_ids"})
    level = a.get("abort_level", da.abort_level)
    if isinstance(level, bool) or not isinstance(level, int) or not 1 <= level <= 5:
        raise ParameterError(f"{_P}.arbiter.abort_level",
                             f"must be a RecoveryAction code 1..5 (ABORT = 2), got {level!r}")
    f = _mapping(f"{_P}.arbiter.frame_ids", a.get("frame_ids"))
    _check_keys(f"{_P}.arbiter.frame_ids", f, set(_SOURCES))
    frames = dict(da.frame_ids)
    for k, v in f.items():
        if not isinstance(v, str) or not v.strip():
            raise ParameterError(f"{_P}.arbiter.frame_ids.{k}", f"must be a non-empty string, got {v!r}")
        frames[k] = v.strip()
    arb = ArbiterSettings(joystick=joy, nav_timeout=nav_timeout, nav_latch_after=nav_latch,
                          safety_timeout=safety_timeout, abort_level=level, frame_ids=frames)
    return BridgeSettings(navigation=nav, arbiter=arb, source=source)


def load_bridge(path: str | os.PathLike[str] | None = None,
                overrides: Mapping[str, Any] | None = None) -> BridgeSettings:
    """Load ``config/bridge.yaml`` (or ``path``), with optional dotted-name ``overrides``."""
    p = Path(path) if path is not None else CONFIG_DIR / "bridge.yaml"
    return parse_bridge(load_yaml(p, _P), overrides, str(p))
