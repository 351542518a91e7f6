"""Plain records that cross module boundaries, and the one JSON convention of the product.

* inputs: :class:`NavSample` (``cola2_msgs/NavSts``), :class:`JoySample` (``sensor_msgs/Joy``),
  :class:`SafetySample` (``cola2_msgs/SafetySupervisorStatus``);
* outputs: :class:`Command` (``cola2_msgs/Setpoints``) and :class:`Progress`, the mission
  progress of one control cycle (built by the cycle, published by the bridge, recorded in
  bags, read back by the analysis and the demo), with one JSON codec;
* the vocabularies: :class:`Driver` (who drives), :class:`MissionState`, :class:`Phase`;
* :func:`json_safe` (JSON has no NaN: what could not be computed is ``null``) and
  :func:`split_stamp` (float seconds -> ROS 1 time).

ROS messages are converted to these at the edge (``ros/``, ``trials/bags.py``); the core works
on them only. Times are seconds (float) on whatever clock the caller uses (ROS time,
simulated time): the core never reads a clock itself.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from enum import Enum, StrEnum
from typing import Any, Mapping, Sequence

__all__ = [
    "waypoint_number",
    "NavSample",
    "JoySample",
    "SafetySample",
    "Command",
    "Driver",
    "MissionState",
    "Phase",
    "Progress",
    "PROGRESS_KEYS",
    "split_stamp",
    "json_safe",
]


def split_stamp(t: float, what: str = "time") -> tuple[int, int]:
    """Float seconds -> (secs, nsecs) of a ROS 1 time; ValueError unless finite, >= 0, < 2**32 s.

    >>> split_stamp(12.5)
    (12, 500000000)
    """
    if not math.isfinite(t) or t < 0.0:
        raise ValueError(f"{what} must be a finite, non-negative ROS time in seconds, got {t!r}")
    secs = int(math.floor(t))
    nsecs = int(round((t - secs) * 1e9))
    if nsecs >= 1_000_000_000:
        secs, nsecs = secs + 1, nsecs - 1_000_000_000
    if secs >= 2**32:
        raise ValueError(f"{what} {t!r} s is beyond the ROS 1 time range")
    return secs, nsecs


def json_safe(x: Any) -> Any:
    """A copy of ``x`` that ``json.dumps(..., allow_nan=False)`` accepts.

    NaN and infinities become ``null``, tuples lists, enums their value, numpy scalars and
    arrays plain Python.

    >>> json_safe({"rmse": float("nan"), "wp": (1.0, 2), "ok": True})
    {'rmse': None, 'wp': [1.0, 2], 'ok': True}
    """
    if isinstance(x, Enum):
        return json_safe(x.value)
    if x is None or isinstance(x, (bool, int, str)):
        return x
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, Mapping):
        return {str(k): json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if hasattr(x, "tolist"):          # numpy arrays and scalars
        return json_safe(x.tolist())
    if hasattr(x, "item"):
        return json_safe(x.item())
    return str(x)


# --------------------------------------------------------------------------- inputs

@dataclass(frozen=True, slots=True)
class NavSample:
    """What COLA2's navigator publishes (``cola2_msgs/NavSts``), in SI units and radians.

    ``stamp`` is ``header.stamp``: the time the navigation refers to, not the arrival time.
    Position is NED [m] relative to the origin; depth positive down; yaw positive clockwise
    seen from above; (u, v, w) body velocities from the DVL; r the yaw rate.
    Invalid navigation in COLA2 has ``latitude == longitude == 0``.
    """

    stamp: float
    north: float
    east: float
    depth: float
    yaw: float
    u: float = 0.0
    v: float = 0.0
    w: float = 0.0
    r: float = 0.0
    altitude: float = -1.0
    latitude: float = 0.0
    longitude: float = 0.0
    origin_latitude: float = 0.0
    origin_longitude: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    position_variance: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation_variance: tuple[float, float, float] = (0.0, 0.0, 0.0)
    frame_id: str = ""


@dataclass(frozen=True, slots=True)
class JoySample:
    """An operator joystick message (``sensor_msgs/Joy``): time received, axes, buttons."""

    stamp: float
    axes: tuple[float, ...] = ()
    buttons: tuple[int, ...] = ()


@dataclass(frozen=True, slots=True)
class SafetySample:
    """The safety supervisor's status (``cola2_msgs/SafetySupervisorStatus``).

    ``recovery_action`` uses COLA2's RecoveryAction codes: NONE=0, INFORMATIVE=1, ABORT=2,
    ABORT_AND_SURFACE=3, EMERGENCY_SURFACE=4, DROP_WEIGHT=5.
    """

    stamp: float
    status_code: int = 0
    recovery_action: int = 0
    error_string: str = ""


# --------------------------------------------------------------------------- vocabularies

class Driver(StrEnum):
    """Who drives the thrusters in a cycle (the arbiter's decision, priority order).

    ``joystick``: the operator teleoperates; ``stop``: the operator's stop button (zero thrust
    on the operator's channel); ``safety``: zero thrust because autonomy may not drive (stale
    navigation, safety supervisor, latched abort); ``autonomy``: the controller; ``idle``:
    nobody (no mission running).
    """

    JOYSTICK = "joystick"
    STOP = "stop"
    SAFETY = "safety"
    AUTONOMY = "autonomy"
    IDLE = "idle"


class MissionState(StrEnum):
    """The mission's state machine (start, pause, resume, abort services; completion)."""

    IDLE = "idle"
    RUNNING = "running"
    PAUSED = "paused"
    ABORTED = "aborted"
    COMPLETED = "completed"


class Phase(StrEnum):
    """Guidance phase: ``tracking`` a leg, ``turning`` at its target (cascade switching,
    Section 3.1), ``done`` after the last waypoint."""

    TRACKING = "tracking"
    TURNING = "turning"
    DONE = "done"


# --------------------------------------------------------------------------- outputs

@dataclass(frozen=True, slots=True)
class Command:
    """Thruster setpoints to send (``cola2_msgs/Setpoints``), each in [-1, 1].

    ``frame_id`` is the COLA2 setpoint selector's priority key ("open_loop" for joystick,
    the controller frame for autonomy); ``source`` is the :class:`Driver` (control layer)
    that produced it (tools may use their own label, e.g. "ident").
    """

    stamp: float
    setpoints: tuple[float, ...]
    frame_id: str
    source: str
    saturated: bool = False
    reason: str = ""
    wrench: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    extra: dict = field(default_factory=dict)


def _enum(cls: type[Enum], value: Any, default: Enum | None) -> Any:
    """``cls(value)`` or ``default`` (a lookup, no exception: called once per bag record)."""
    if isinstance(value, cls):
        return value
    if isinstance(value, str):
        return cls._value2member_map_.get(value, default)
    return default


#: The progress "mode" of records written before Progress existed: who drives, or else the
#: mission state ("done" meant completed).
_LEGACY_MODE = {"paused": MissionState.PAUSED, "aborted": MissionState.ABORTED, "done": MissionState.COMPLETED}


def _vec3(value: Any) -> tuple[float, float, float] | None:
    if isinstance(value, (list, tuple)) and len(value) == 3:
        try:
            return tuple(math.nan if x is None else float(x) for x in value)  # type: ignore[return-value]
        except (TypeError, ValueError):
            return None
    return None


def _num(value: Any, default: float = math.nan) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return default
    return float(value)


def _str(value: Any) -> str:
    return value if isinstance(value, str) else ""


def _int(value: Any, default: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return default
    return int(value)



def waypoint_number(index: int, n: int | None = None) -> int:
    """The waypoint as a person counts it (README "Waypoint numbering"): waypoints are
    numbered 1..n; ``index`` is the 0-based ``active_waypoint`` (the target), so "k/n" means
    heading to waypoint k of n; never beyond n.

    >>> waypoint_number(0, 4), waypoint_number(3, 4), waypoint_number(4, 4)
    (1, 4, 4)
    """
    k = int(index) + 1
    return min(k, int(n)) if n else k


@dataclass(frozen=True, slots=True)
class Progress:
    """The mission progress of one control cycle (the ``mission_progress`` JSON object).

    ``segment`` is the leg index (-1: no leg yet), ``start``/``target`` the leg's end points
    (N, E, D) [m], ``active_waypoint`` the index of the target waypoint, ``cross_track`` the
    Eq. 16 error [m], ``along_track`` the distance flown along the leg [m], ``psi_d`` the
    Eq. 13 desired yaw [rad] (NaN: not computed). ``source`` is who drove the cycle,
    ``mission_state`` the mission's state, ``reason`` why autonomy did not drive (or "").
    ``frame_id`` is the COLA2 setpoint frame of the command sent and ``clock`` the bridge's
    measured clock offset in plain words ("" when fine); both are "" in the core.
    The COLA2 vehicle's side (issue 20; "" / NaN in the core and against other vehicles):
    ``output_mode`` the bridge's output mode (setpoints | body_force, with a fallback
    said), ``sent`` what went out this cycle (setpoints | body_force | nothing),
    ``heartbeat_age`` [s] since the vehicle's last teleoperation heartbeat, ``captain`` the
    captain's state (IDLE, MISSION, EXTERNALMISSION, ...), ``vehicle_recovery`` the vehicle's
    newest recovery action in words ("NONE", "EMERGENCY_SURFACE (...)").
    ``mission_start`` is the time the mission's first leg began, as the bridge knows it (kept
    across a bridge restart; NaN: not started), ``path_remaining`` and ``path_length`` the
    horizontal path left (from the vehicle's estimate to the active waypoint, then the legs
    after it) and in all [m], ``eta`` the time left [s] as the bridge estimates it
    (:mod:`~g500_onshore.gnc.eta`; NaN: not known yet): the monitor's elapsed time and ETA
    (issue 21).

    JSON (:meth:`to_json` / :meth:`from_json`): NaN <-> ``null``, enums as their value.
    Records written before this type (a ``mode`` key meaning who drives or the mission
    state) read back the same way.
    """

    t: float
    source: Driver = Driver.IDLE
    mission_state: MissionState = MissionState.IDLE
    phase: Phase = Phase.TRACKING
    segment: int = -1
    start: tuple[float, float, float] | None = None
    target: tuple[float, float, float] | None = None
    active_waypoint: int = 0
    n_waypoints: int = 0
    reason: str = ""
    cross_track: float = math.nan
    along_track: float = math.nan
    psi_d: float = math.nan
    saturated: bool = False
    frame_id: str = ""
    clock: str = ""
    output_mode: str = ""
    sent: str = ""
    heartbeat_age: float = math.nan
    captain: str = ""
    vehicle_recovery: str = ""
    mission_start: float = math.nan
    path_remaining: float = math.nan
    path_length: float = math.nan
    eta: float = math.nan

    def as_dict(self) -> dict[str, Any]:
        """The record as a mapping of plain values (NaN kept; enums as strings)."""
        return {
            "t": self.t, "source": self.source.value, "mission_state": self.mission_state.value,
            "phase": self.phase.value, "segment": self.segment,
            "start": None if self.start is None else list(self.start),
            "target": None if self.target is None else list(self.target),
            "active_waypoint": self.active_waypoint, "n_waypoints": self.n_waypoints,
            "reason": self.reason, "cross_track": self.cross_track, "along_track": self.along_track,
            "psi_d": self.psi_d, "saturated": self.saturated, "frame_id": self.frame_id, "clock": self.clock,
            "output_mode": self.output_mode, "sent": self.sent, "heartbeat_age": self.heartbeat_age,
            "captain": self.captain, "vehicle_recovery": self.vehicle_recovery,
            "mission_start": self.mission_start, "path_remaining": self.path_remaining,
            "path_length": self.path_length, "eta": self.eta,
        }

    def to_json(self) -> str:
        """Compact, strict JSON (NaN and infinities become ``null``)."""
        return json.dumps(json_safe(self.as_dict()), separators=(",", ":"), allow_nan=False)

    @staticmethod
    def labels(data: Mapping[str, Any]) -> tuple[Driver, MissionState, Phase]:
        """(source, mission_state, phase) of a decoded record, old records included: their
        ``mode`` key meant who drives, or ``paused``/``aborted``/``done`` (completed)."""
        legacy = data.get("mode")
        source = _enum(Driver, data.get("source"), None)
        state = _enum(MissionState, data.get("mission_state"), None)
        if legacy is not None:
            if source is None:
                source = _enum(Driver, legacy, None)
            if state is None:
                state = _LEGACY_MODE.get(str(legacy))
        phase = _enum(Phase, data.get("phase"), Phase.TRACKING)
        if state is None:
            if phase is Phase.DONE:
                state = MissionState.COMPLETED
            elif source is Driver.AUTONOMY:
                state = MissionState.RUNNING
            else:
                state = MissionState.IDLE
        return (source if source is not None else Driver.IDLE), state, phase

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any]) -> "Progress":
        """A decoded JSON object -> Progress. Tolerant: missing or malformed values take the
        defaults (NaN, -1, ""), unknown keys are ignored, old records are understood
        (:meth:`labels`)."""
        source, state, phase = cls.labels(data)
        reason = data.get("reason")
        frame, clock = data.get("frame_id"), data.get("clock")
        return cls(
            t=_num(data.get("t")),
            source=source,
            mission_state=state,
            phase=phase,
            segment=_int(data.get("segment"), -1),
            start=_vec3(data.get("start")),
            target=_vec3(data.get("target")),
            active_waypoint=_int(data.get("active_waypoint"), 0),
            n_waypoints=_int(data.get("n_waypoints"), 0),
            reason=reason if isinstance(reason, str) else "",
            cross_track=_num(data.get("cross_track")),
            along_track=_num(data.get("along_track")),
            psi_d=_num(data.get("psi_d")),
            saturated=data.get("saturated") is True,
            frame_id=frame if isinstance(frame, str) else "",
            clock=clock if isinstance(clock, str) else "",
            output_mode=_str(data.get("output_mode")),
            sent=_str(data.get("sent")),
            heartbeat_age=_num(data.get("heartbeat_age")),
            captain=_str(data.get("captain")),
            vehicle_recovery=_str(data.get("vehicle_recovery")),
            mission_start=_num(data.get("mission_start")),
            path_remaining=_num(data.get("path_remaining")),
            path_length=_num(data.get("path_length")),
            eta=_num(data.get("eta")),
        )

    @classmethod
    def from_json(cls, text: str | bytes) -> "Progress":
        """Parse one JSON object (ValueError if the text is not one)."""
        data = json.loads(text)
        if not isinstance(data, dict):
            raise ValueError(f"a progress record must be a JSON object, got {type(data).__name__}")
        return cls.from_mapping(data)


#: The keys of the progress JSON object, in order.
PROGRESS_KEYS: Sequence[str] = tuple(Progress(0.0).as_dict())
