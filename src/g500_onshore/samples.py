"""Plain records that cross module boundaries: navigation, joystick, safety, commands.

ROS messages are converted to these at the edge (``ros/``, ``trials/bagio/``); the core
works on them only. Times are seconds (float) on whatever clock the caller uses
(ROS time, simulated time): the core never reads a clock itself.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["NavSample", "JoySample", "SafetySample", "Command", "wrap_angle", "split_stamp"]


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


def wrap_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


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


@dataclass(frozen=True, slots=True)
class Command:
    """Thruster setpoints to send (``cola2_msgs/Setpoints``), each in [-1, 1].

    ``frame_id`` is the COLA2 setpoint selector's priority key ("open_loop" for joystick,
    the controller frame for autonomy); ``source`` says which layer produced it.
    """

    stamp: float
    setpoints: tuple[float, ...]
    frame_id: str
    source: str
    saturated: bool = False
    reason: str = ""
    wrench: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    extra: dict = field(default_factory=dict)
