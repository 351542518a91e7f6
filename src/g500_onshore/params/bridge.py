"""Typed settings of the onshore bridge core, loaded from ``config/bridge.yaml``.

Three groups (SPEC section 6): the navigation filter (:class:`NavFilterSettings`, used by
:mod:`g500_onshore.gnc.navigation`), the priority arbiter with its joystick mapping
(:class:`ArbiterSettings`, :class:`JoystickSettings`, used by :mod:`g500_onshore.gnc.arbiter`),
and the timeouts, which the loader distributes into those two. A bad value raises
:class:`~g500_onshore.params.core.ParameterError` naming the dotted parameter
(``bridge.navigation_filter.max_age``, ...).

The values live in ``config/bridge.yaml`` only: the dataclasses have no defaults, and a
mapping given to :func:`parse_bridge` is merged over that file (so it may name only what it
changes). Code that needs the default settings calls :func:`load_bridge`.

The ``viz`` section (the operator's view in RViz) is :class:`VizSettings`, ``clock`` (the
navigation clock offset) :class:`ClockSettings` and ``access`` (who may drive)
:class:`AccessSettings`.

Angles are degrees in the YAML file (``*_deg`` keys) and radians in the dataclasses.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Mapping

from .chi2 import chi2_quantile
from .core import (CONFIG_DIR, ParameterError, apply_overrides, boolean, check_keys, flatten, index, integer,
                   load_yaml, mapping, number, optional_number, parse_with_overrides, required)

__all__ = [
    "DRIVERS",
    "SigmaFloors",
    "ProcessNoise",
    "NavFilterSettings",
    "JoystickSettings",
    "ArbiterSettings",
    "VizSettings",
    "ClockSettings",
    "AccessSettings",
    "BridgeSettings",
    "OUTPUT_MODES",
    "BodyForceSettings",
    "OutputSettings",
    "Cola2Settings",
    "ThrusterCheckSettings",
    "CAPTAIN_STATES",
    "node_name",
    "parse_viz",
    "parse_clock",
    "parse_access",
    "parse_bridge",
    "load_bridge",
]

_P = "bridge"
#: Who may drive (``records.Driver`` values), each with a COLA2 setpoint frame_id.
DRIVERS = ("joystick", "stop", "safety", "autonomy", "idle")


@dataclass(frozen=True)
class SigmaFloors:
    """Measurement standard deviations used when NavSts reports no (or a smaller) variance.

    The measurement variance of a channel is ``max(reported variance, floor**2)``; NavSts has
    no variance field for (u, v, w, r), so those always use the floor.
    """

    north: float      # [m]
    east: float       # [m]
    depth: float      # [m]
    yaw: float        # [rad]
    velocity: float   # [m/s]
    yaw_rate: float   # [rad/s]


@dataclass(frozen=True)
class ProcessNoise:
    """Spectral densities (as standard deviations per sqrt(Hz)) of the constant-velocity model."""

    acceleration: float            # [m/s^2/sqrt(Hz)] on u, v
    vertical_acceleration: float   # [m/s^2/sqrt(Hz)] on w
    yaw_acceleration: float        # [rad/s^2/sqrt(Hz)] on r
    position: float                # [m/sqrt(s)] random walk on N, E, D
    yaw: float                     # [rad/sqrt(s)] random walk on psi


@dataclass(frozen=True)
class NavFilterSettings:
    """Gates and noise of :class:`g500_onshore.gnc.navigation.NavigationFilter`.

    ``gate_threshold`` is the chi-square (3 degrees of freedom) quantile of
    ``gate_probability``; it is derived, not read. ``frozen_after = None`` disables the
    frozen-stream check (e.g. for a noise-free simulated navigator at rest).
    """

    max_age: float
    future_tolerance: float
    duplicate_tolerance: float
    reject_zero_latlon: bool
    gate_probability: float
    reinit_after: int
    reinit_consistency: float
    reinit_gap: float
    frozen_after: float | None
    max_position_sigma: float
    sigma_floor: SigmaFloors
    process_noise: ProcessNoise
    gate_threshold: float = field(init=False, repr=False, compare=False, default=0.0)
    #: chi-square (1 degree of freedom) quantile of ``gate_probability``: the gate on each of
    #: the yaw, DVL velocity and yaw-rate innovations (y_i^2 / S_ii), derived as well
    gate_threshold_component: float = field(init=False, repr=False, compare=False, default=0.0)

    def __post_init__(self) -> None:
        if not (0.0 < self.gate_probability < 1.0):
            raise ParameterError(f"{_P}.navigation_filter.gate_probability",
                                 f"must lie in (0, 1), got {self.gate_probability!r}")
        object.__setattr__(self, "gate_threshold", chi2_quantile(self.gate_probability, 3))
        object.__setattr__(self, "gate_threshold_component", chi2_quantile(self.gate_probability, 1))


@dataclass(frozen=True)
class JoystickSettings:
    """sensor_msgs/Joy -> body wrench [X, Y, Z, N] mapping and the operator's buttons.

    ``axes`` are the Joy axis indices of (surge, sway, heave, yaw); ``signs`` multiply them;
    ``max_wrench`` [N, N, N, N m] is the wrench at full deflection; ``deadband`` is applied
    before scaling (rescaled, so that the output is continuous). ``timeout`` [s]: a joystick
    holding control with no valid message for this long commands zero thrust.
    """

    axes: tuple[int, int, int, int]
    signs: tuple[float, float, float, float]
    deadband: float
    max_wrench: tuple[float, float, float, float]
    button_take_control: int
    button_stop: int
    timeout: float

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
    driver ("joystick", "stop", "safety", "autonomy", "idle") to the COLA2 setpoint frame_id.
    """

    joystick: JoystickSettings
    nav_timeout: float
    nav_latch_after: float | None
    safety_timeout: float | None
    abort_level: int
    frame_ids: Mapping[str, str]


@dataclass(frozen=True)
class VizSettings:
    """The operator's view in RViz (``viz`` section; SPEC section 11): the frames of the
    bridge's estimate and the decimation of the published track (``ros/viz.py``).

    ``world_frame``: x = North, y = East, z = depth; ``base_frame``: the bridge's estimate
    (never the vehicle's own ``girona500/base_link``); a track point when the estimate moved
    ``track_spacing`` [m] or ``track_interval`` [s] passed; beyond ``track_max_points`` the
    older half is thinned out; the track topic at most every ``track_period`` [s].
    """

    world_frame: str
    base_frame: str
    track_spacing: float
    track_interval: float
    track_max_points: int
    track_period: float


#: ``clock.offset`` value: estimate the clock offset and correct it (``gnc/clock.py``).
CLOCK_AUTO = "auto"


@dataclass(frozen=True)
class ClockSettings:
    """``clock`` section (``gnc/clock.py``). ``offset``: "auto" (estimate and correct) or a
    fixed correction [s] added to every stamp (0: none, strict); ``window`` [s]: the estimate
    looks at this much of the newest arrivals, in ``bin``-second bins; ``tolerance`` [s]: a
    measured |offset + minimum delay| beyond this is reported (and, with "auto", corrected)."""

    offset: float | str
    window: float
    bin: float
    tolerance: float

    @property
    def auto(self) -> bool:
        return self.offset == CLOCK_AUTO


@dataclass(frozen=True)
class AccessSettings:
    """``access`` section (``gnc/access.py``): ``joystick_publishers`` (empty: the first
    publisher seen), ``service_callers`` (empty: anyone) and ``navigation_publishers`` (issue
    21; COLA2's navigator ``/girona500/navigator`` in ``config/bridge.yaml``; empty: the first
    publisher seen), node names."""

    joystick_publishers: tuple[str, ...]
    service_callers: tuple[str, ...]
    navigation_publishers: tuple[str, ...] = ()


#: ``output.mode`` values (``gnc/output.py``)
OUTPUT_MODES = ("setpoints", "body_force")
#: ``cola2_msgs/CaptainStatus`` state constants (SPEC 3), by value
CAPTAIN_STATES = ("IDLE", "GOTO", "MISSION", "KEEPPOSITION", "SAFETYKEEPPOSITION", "EXTERNALMISSION", "SECTION")


@dataclass(frozen=True)
class BodyForceSettings:
    """``output.body_force``: the ``BodyForceReq``'s ``requester`` and ``priority``, and the
    transit guard: body_force drives only while the 90th percentile of the newest
    ``transit_window`` navigation ages (at least ``min_samples``) is at most ``max_transit`` [s];
    ``resend``: the cycle's request sent again this many times between two cycles."""

    requester: str
    priority: int
    max_transit: float
    transit_window: int
    min_samples: int
    resend: int = 0


@dataclass(frozen=True)
class OutputSettings:
    """``output`` section (``gnc/output.py``): ``mode`` (setpoints | body_force), ``fallback``
    (setpoints, or None: refuse) when body_force cannot drive, ``zero_hold`` [s] of our own
    zeros before silence."""

    mode: str
    fallback: str | None
    zero_hold: float
    body_force: BodyForceSettings


@dataclass(frozen=True)
class Cola2Settings:
    """``cola2`` section: the vehicle's own software (SPEC 12): answer the heartbeat as the
    ``station`` on shore, run as the captain's ``external_mission``, ``enable_thrusters`` on
    start, the control loop's ``loop_timeout`` [s] for health, the captain states
    (``captain_busy``) that refuse a start, and for a mission in latitude/longitude the
    largest distance [m] between its NED origin and the navigator's ``NavSts.origin``
    (``origin_tolerance``) and how long [s] a bridge given one with no origin of its own waits
    for the navigator's (``origin_wait``)."""

    station: bool
    external_mission: bool
    enable_thrusters: bool
    loop_timeout: float
    captain_busy: tuple[str, ...]
    origin_tolerance: float
    origin_wait: float


@dataclass(frozen=True)
class ThrusterCheckSettings:
    """``thruster_check`` section (``gnc/thruster_check.py``): ``required`` before autonomy,
    ``pulse`` / ``rest`` [s], ``magnitude`` per axis [N or N m], ``threshold`` per axis
    [m/s, rad/s for yaw]."""

    required: bool
    pulse: float
    rest: float
    magnitude: Mapping[str, float]
    threshold: Mapping[str, float]


@dataclass(frozen=True)
class BridgeSettings:
    """The bridge's settings; ``origin`` says where they were read from."""

    navigation: NavFilterSettings
    arbiter: ArbiterSettings
    viz: VizSettings
    clock: ClockSettings
    access: AccessSettings
    output: OutputSettings | None = None
    cola2: Cola2Settings | None = None
    thruster_check: ThrusterCheckSettings | None = None
    origin: str = ""


# --------------------------------------------------------------------------- parsing

_AXES = ("surge", "sway", "heave", "yaw")


def _four(name: str, value: Any, conv) -> tuple:
    m = mapping(name, value)
    check_keys(name, m, _AXES)
    return tuple(conv(f"{name}.{k}", required(name, m, k)) for k in _AXES)


def _parse_filter(m: Mapping[str, Any]) -> NavFilterSettings:
    n = f"{_P}.navigation_filter"
    check_keys(n, m, ("max_age", "future_tolerance", "duplicate_tolerance", "reject_zero_latlon",
                      "gate_probability", "reinit_after", "reinit_consistency", "reinit_gap",
                      "frozen_after", "max_position_sigma", "sigma_floor", "process_noise"))

    def num(key: str, **kw: Any) -> float:
        return number(f"{n}.{key}", required(n, m, key), **kw)

    sn = f"{n}.sigma_floor"
    sf = mapping(sn, m.get("sigma_floor"))
    check_keys(sn, sf, ("north", "east", "depth", "yaw_deg", "velocity", "yaw_rate_deg"))
    floors = SigmaFloors(*(number(f"{sn}.{k}", required(sn, sf, k), positive=True) for k in
                           ("north", "east", "depth", "yaw_deg", "velocity", "yaw_rate_deg")))
    floors = SigmaFloors(floors.north, floors.east, floors.depth, math.radians(floors.yaw), floors.velocity,
                         math.radians(floors.yaw_rate))
    pnn = f"{n}.process_noise"
    pn = mapping(pnn, m.get("process_noise"))
    check_keys(pnn, pn, ("acceleration", "vertical_acceleration", "yaw_acceleration_deg", "position", "yaw_deg"))
    noise = ProcessNoise(
        acceleration=number(f"{pnn}.acceleration", required(pnn, pn, "acceleration"), positive=True),
        vertical_acceleration=number(f"{pnn}.vertical_acceleration", required(pnn, pn, "vertical_acceleration"),
                                     positive=True),
        yaw_acceleration=math.radians(number(f"{pnn}.yaw_acceleration_deg",
                                             required(pnn, pn, "yaw_acceleration_deg"), positive=True)),
        position=number(f"{pnn}.position", required(pnn, pn, "position"), nonneg=True),
        yaw=math.radians(number(f"{pnn}.yaw_deg", required(pnn, pn, "yaw_deg"), nonneg=True)),
    )
    reinit_after = integer(f"{n}.reinit_after", required(n, m, "reinit_after"), lo=1, what="an integer >= 1")
    return NavFilterSettings(
        max_age=num("max_age", positive=True),
        future_tolerance=num("future_tolerance", nonneg=True),
        duplicate_tolerance=num("duplicate_tolerance", nonneg=True),
        reject_zero_latlon=boolean(f"{n}.reject_zero_latlon", required(n, m, "reject_zero_latlon")),
        gate_probability=num("gate_probability", positive=True, hi=1.0 - 1e-12),
        reinit_after=reinit_after,
        reinit_consistency=num("reinit_consistency", positive=True),
        reinit_gap=num("reinit_gap", positive=True),
        frozen_after=optional_number(f"{n}.frozen_after", required(n, m, "frozen_after"), positive=True),
        max_position_sigma=num("max_position_sigma", positive=True),
        sigma_floor=floors,
        process_noise=noise,
    )


def _parse_joystick(m: Mapping[str, Any], timeout: float) -> JoystickSettings:
    n = f"{_P}.joystick"
    check_keys(n, m, ("axes", "signs", "deadband", "max_wrench", "buttons"))
    axes = _four(f"{n}.axes", m.get("axes"), index)
    if len(set(axes)) != 4:
        raise ParameterError(f"{n}.axes", f"surge, sway, heave and yaw need four different axes, got {axes}")
    signs = _four(f"{n}.signs", m.get("signs"), lambda nm, v: number(nm, v, lo=-1.0, hi=1.0))
    wrench = _four(f"{n}.max_wrench", m.get("max_wrench"), lambda nm, v: number(nm, v, nonneg=True))
    bn = f"{n}.buttons"
    b = mapping(bn, m.get("buttons"))
    check_keys(bn, b, ("take_control", "stop"))
    tc = index(f"{bn}.take_control", required(bn, b, "take_control"))
    st = index(f"{bn}.stop", required(bn, b, "stop"))
    if tc == st:
        raise ParameterError(f"{bn}.stop", f"must differ from take_control (both {tc})")
    return JoystickSettings(
        axes=axes, signs=signs,
        deadband=number(f"{n}.deadband", required(n, m, "deadband"), nonneg=True, hi=0.95),
        max_wrench=wrench, button_take_control=tc, button_stop=st, timeout=timeout,
    )


def parse_viz(data: Any) -> VizSettings:
    """Check the ``viz`` mapping (all keys required; frames without a leading '/')."""
    name = f"{_P}.viz"
    m = mapping(name, data)
    keys = [f.name for f in fields(VizSettings)]
    check_keys(name, m, keys)
    for k in keys:
        required(name, m, k)
    frames = {}
    for k in ("world_frame", "base_frame"):
        v = m[k]
        if not isinstance(v, str) or not v.strip() or v.startswith("/"):
            raise ParameterError(f"{name}.{k}", f"must be a frame name (no leading '/'), got {v!r}")
        frames[k] = v.strip()
    if frames["base_frame"] == "girona500/base_link":
        raise ParameterError(f"{name}.base_frame", "must not be the vehicle's own girona500/base_link "
                             "(the onshore estimate needs a frame of its own)")
    nums = {}
    for k in ("track_spacing", "track_interval", "track_period"):
        v = m[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ParameterError(f"{name}.{k}", f"must be a positive number, got {v!r}")
        nums[k] = float(v)
    points = integer(f"{name}.track_max_points", m["track_max_points"], lo=4, what="an integer >= 4")
    return VizSettings(frames["world_frame"], frames["base_frame"], nums["track_spacing"], nums["track_interval"],
                       points, nums["track_period"])


def _all_keys(name: str, m: Mapping[str, Any], keys: tuple[str, ...]) -> None:
    check_keys(name, m, keys)
    for k in keys:
        if k not in m:
            raise ParameterError(f"{name}.{k}", "missing (config/bridge.yaml holds every key)")


def parse_clock(m: Mapping[str, Any], name: str = f"{_P}.clock") -> ClockSettings:
    """The ``clock`` section (every key required: the file holds the defaults)."""
    m = mapping(name, m)
    _all_keys(name, m, ("offset", "window", "bin", "tolerance"))
    off = m["offset"]
    if isinstance(off, str) and off.strip().lower() == CLOCK_AUTO:
        offset: float | str = CLOCK_AUTO
    else:
        try:
            offset = number(f"{name}.offset", off)
        except ParameterError:
            raise ParameterError(f"{name}.offset", f"must be auto or a number of seconds, got {off!r}") from None
    window = number(f"{name}.window", m["window"], positive=True)
    bin_ = number(f"{name}.bin", m["bin"], positive=True, hi=window)
    return ClockSettings(offset, window, bin_, number(f"{name}.tolerance", m["tolerance"], positive=True))


def node_name(name: str) -> str:
    """A node name as ROS gives it in a connection header (``/joy_node``): leading slash."""
    name = str(name).strip()
    return name if name.startswith("/") else "/" + name


def _names(name: str, value: Any) -> tuple[str, ...]:
    if value is None:
        return ()
    if isinstance(value, str):
        value = [v for v in value.replace(",", " ").split()]
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) and v.strip() for v in value):
        raise ParameterError(name, f"must be a list of node names, got {value!r}")
    return tuple(node_name(v) for v in value)


def parse_access(m: Mapping[str, Any], name: str = f"{_P}.access") -> AccessSettings:
    """The ``access`` section (every key required)."""
    m = mapping(name, m)
    _all_keys(name, m, ("joystick_publishers", "service_callers", "navigation_publishers"))
    return AccessSettings(_names(f"{name}.joystick_publishers", m["joystick_publishers"]),
                          _names(f"{name}.service_callers", m["service_callers"]),
                          _names(f"{name}.navigation_publishers", m["navigation_publishers"]))


def parse_output(m: Any, name: str = f"{_P}.output") -> OutputSettings:
    """The ``output`` section (every key required)."""
    m = mapping(name, m)
    _all_keys(name, m, ("mode", "fallback", "zero_hold", "body_force"))
    mode = m["mode"]
    if mode not in OUTPUT_MODES:
        raise ParameterError(f"{name}.mode", f"must be one of {', '.join(OUTPUT_MODES)}, got {mode!r}")
    fb = m["fallback"]
    if fb in (None, "none", ""):
        fb = None
    elif fb != "setpoints":
        raise ParameterError(f"{name}.fallback", f"must be setpoints or none, got {fb!r}")
    bn = f"{name}.body_force"
    b = mapping(bn, m["body_force"])
    _all_keys(bn, b, ("requester", "priority", "max_transit", "transit_window", "min_samples", "resend"))
    req = b["requester"]
    if not isinstance(req, str) or not req.strip():
        raise ParameterError(f"{bn}.requester", f"must be a non-empty string, got {req!r}")
    window = integer(f"{bn}.transit_window", b["transit_window"], lo=1)
    body = BodyForceSettings(req.strip(), integer(f"{bn}.priority", b["priority"], lo=0),
                             number(f"{bn}.max_transit", b["max_transit"], positive=True, hi=0.3),
                             window, integer(f"{bn}.min_samples", b["min_samples"], lo=1, hi=window),
                             integer(f"{bn}.resend", b["resend"], lo=0, hi=4))
    return OutputSettings(mode, fb, number(f"{name}.zero_hold", m["zero_hold"], nonneg=True), body)


def parse_cola2(m: Any, name: str = f"{_P}.cola2") -> Cola2Settings:
    """The ``cola2`` section (every key required)."""
    m = mapping(name, m)
    _all_keys(name, m, ("station", "external_mission", "enable_thrusters", "loop_timeout", "captain_busy",
                        "origin_tolerance", "origin_wait"))
    busy = m["captain_busy"]
    if not isinstance(busy, (list, tuple)) or any(b not in CAPTAIN_STATES for b in busy):
        raise ParameterError(f"{name}.captain_busy", f"must be a list of {', '.join(CAPTAIN_STATES)}, got {busy!r}")
    return Cola2Settings(boolean(f"{name}.station", m["station"]),
                         boolean(f"{name}.external_mission", m["external_mission"]),
                         boolean(f"{name}.enable_thrusters", m["enable_thrusters"]),
                         number(f"{name}.loop_timeout", m["loop_timeout"], positive=True), tuple(busy),
                         number(f"{name}.origin_tolerance", m["origin_tolerance"], positive=True),
                         number(f"{name}.origin_wait", m["origin_wait"], positive=True))


def parse_thruster_check(m: Any, name: str = f"{_P}.thruster_check") -> ThrusterCheckSettings:
    """The ``thruster_check`` section (every key required)."""
    m = mapping(name, m)
    _all_keys(name, m, ("required", "pulse", "rest", "magnitude", "threshold"))
    mag = mapping(f"{name}.magnitude", m["magnitude"])
    _all_keys(f"{name}.magnitude", mag, _AXES)
    thr = mapping(f"{name}.threshold", m["threshold"])
    tkeys = ("surge", "sway", "heave", "yaw_deg")
    _all_keys(f"{name}.threshold", thr, tkeys)
    threshold = {k.removesuffix("_deg"): number(f"{name}.threshold.{k}", thr[k], positive=True) for k in tkeys}
    threshold["yaw"] = math.radians(threshold["yaw"])
    return ThrusterCheckSettings(boolean(f"{name}.required", m["required"]),
                                 number(f"{name}.pulse", m["pulse"], positive=True),
                                 number(f"{name}.rest", m["rest"], positive=True),
                                 {k: number(f"{name}.magnitude.{k}", mag[k], positive=True) for k in _AXES},
                                 threshold)


def _parse(data: Mapping[str, Any], origin: str) -> BridgeSettings:
    check_keys(_P, data, ("timeouts", "navigation_filter", "clock", "access", "arbiter", "joystick", "viz",
                          "output", "cola2", "thruster_check"))
    t = mapping(f"{_P}.timeouts", data.get("timeouts"))
    tn = f"{_P}.timeouts"
    check_keys(tn, t, ("navigation", "joystick", "safety_status", "navigation_latch"))
    nav_timeout = number(f"{tn}.navigation", required(tn, t, "navigation"), positive=True)
    joy_timeout = number(f"{tn}.joystick", required(tn, t, "joystick"), positive=True)
    safety_timeout = optional_number(f"{tn}.safety_status", required(tn, t, "safety_status"), positive=True)
    nav_latch = optional_number(f"{tn}.navigation_latch", required(tn, t, "navigation_latch"), positive=True)

    nav = _parse_filter(mapping(f"{_P}.navigation_filter", data.get("navigation_filter")))
    joy = _parse_joystick(mapping(f"{_P}.joystick", data.get("joystick")), joy_timeout)

    an = f"{_P}.arbiter"
    a = mapping(an, data.get("arbiter"))
    check_keys(an, a, ("abort_level", "frame_ids"))
    level = integer(f"{an}.abort_level", required(an, a, "abort_level"), lo=1, hi=5,
                    what="a RecoveryAction code 1..5 (ABORT = 2)")
    fn = f"{an}.frame_ids"
    f = mapping(fn, a.get("frame_ids"))
    check_keys(fn, f, DRIVERS)
    frames = {}
    for k in DRIVERS:
        v = required(fn, f, k)
        if not isinstance(v, str) or not v.strip():
            raise ParameterError(f"{fn}.{k}", f"must be a non-empty string, got {v!r}")
        frames[k] = v.strip()
    arb = ArbiterSettings(joystick=joy, nav_timeout=nav_timeout, nav_latch_after=nav_latch,
                          safety_timeout=safety_timeout, abort_level=level, frame_ids=frames)
    return BridgeSettings(navigation=nav, arbiter=arb, viz=parse_viz(data.get("viz")),
                          clock=parse_clock(data.get("clock")), access=parse_access(data.get("access")),
                          output=parse_output(data.get("output")), cola2=parse_cola2(data.get("cola2")),
                          thruster_check=parse_thruster_check(data.get("thruster_check")), origin=origin)


def parse_bridge(data: Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
                 origin: str = "") -> BridgeSettings:
    """Check a bridge mapping (the shape of ``config/bridge.yaml``, merged over that file) and
    return the settings. ``overrides`` maps dotted names to values, e.g.
    ``{"timeouts.joystick": 1.0}``."""
    given = mapping(_P, data)
    base = load_yaml(CONFIG_DIR / "bridge.yaml", _P)
    merged = apply_overrides(base, flatten(given), _P)
    return parse_with_overrides(lambda d: _parse(d, origin), merged, overrides, _P)


def load_bridge(path: str | os.PathLike[str] | None = None,
                overrides: Mapping[str, Any] | None = None) -> BridgeSettings:
    """Load ``config/bridge.yaml`` (or ``path``, over it), with optional dotted-name ``overrides``."""
    p = Path(path) if path is not None else CONFIG_DIR / "bridge.yaml"
    return parse_bridge(load_yaml(p, _P), overrides, str(p))
