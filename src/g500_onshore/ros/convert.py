"""Conversions between ROS messages and the core's plain records (``records.py``).

This is the only place where the ROS message layout meets the core. Two rules:

* **Faithful**: a message is converted as it is, NaN and all (``navsts_to_sample`` keeps a
  NaN position; the navigation filter of the core is what rejects it, and says why).
* **Or rejected with a reason**: where a record cannot be built at all (a ``Setpoints`` with
  the wrong number of values for the simulated vehicle, a time that is not a number, a
  message of the wrong type), the function raises :class:`ConversionError` whose message says
  what is wrong. :func:`safely` wraps a conversion so that a rospy callback gets
  ``(value, None)`` or ``(None, reason)`` and never an exception.

Time: ROS stamps (``genpy.Time``) <-> float seconds on whatever clock the graph runs
(simulated time under ``/use_sim_time``). Nothing here reads a clock.

Frames: ``cola2_msgs/NavSts`` is NED (depth positive down, yaw clockwise from North); the
``nav_msgs/Path`` of the mission uses the same axes (x = North, y = East, z = Down) in the
frame ``world_ned``, as COLA2 does.
"""
from __future__ import annotations

import json
import math
from typing import Any, Callable, Iterable, Sequence, TypeVar

import genpy

from ..interfaces import rospy_class
from ..records import Command, JoySample, NavSample, SafetySample, json_safe, split_stamp

__all__ = [
    "ConversionError",
    "safely",
    "rejection",
    "to_sec",
    "to_stamp",
    "navsts_to_sample",
    "sample_to_navsts",
    "setpoints_to_values",
    "command_to_setpoints",
    "values_to_setpoints",
    "joy_to_sample",
    "safety_to_sample",
    "diagnostics_to_msg",
    "waypoints_to_path",
    "WORLD_FRAME",
    "DIAGNOSTIC_LEVELS",
]

T = TypeVar("T")

#: Frame of NED positions (COLA2's name for its world frame).
WORLD_FRAME = "world_ned"

#: Diagnostic level names accepted from the core -> diagnostic_msgs/DiagnosticStatus levels.
DIAGNOSTIC_LEVELS = {"ok": 0, "warn": 1, "warning": 1, "error": 2, "stale": 3}


class ConversionError(ValueError):
    """A message that cannot be turned into a core record; the message says why."""


def safely(fn: Callable[..., T], *args: Any, **kwargs: Any) -> tuple[T | None, str | None]:
    """Run a conversion; ``(value, None)`` on success, ``(None, reason)`` on any failure.

    Meant for rospy callbacks, which must never raise: a malformed message of any shape
    (wrong type, missing field, unserialisable value) becomes a reason string to log.
    """
    try:
        return fn(*args, **kwargs), None
    except ConversionError as exc:
        return None, str(exc)
    except Exception as exc:  # noqa: BLE001 - a callback must not raise, whatever the message
        return None, f"{type(exc).__name__}: {exc}"


def rejection(res: Any) -> str | None:
    """The reason in a core answer that means "ignored", else None.

    Accepts a verdict-like object (falsy, with ``reason``), ``(ok, reason)``, a reason string,
    or None/True (accepted).
    """
    if res is None or res is True:
        return None
    if isinstance(res, tuple) and len(res) == 2 and isinstance(res[0], bool):
        return None if res[0] else str(res[1])
    if isinstance(res, str):
        return res or None
    if hasattr(res, "accepted"):
        return None if res.accepted else str(getattr(res, "reason", res))
    return None


# --------------------------------------------------------------------------- time

def to_sec(stamp: Any) -> float:
    """A ROS time or duration (``genpy.Time``/``Duration``, or a number) -> float seconds."""
    if isinstance(stamp, (int, float)) and not isinstance(stamp, bool):
        return float(stamp)
    try:
        return float(stamp.secs) + 1e-9 * float(stamp.nsecs)
    except AttributeError:
        raise ConversionError(f"not a ROS time: {stamp!r}") from None


def to_stamp(t: float) -> genpy.Time:
    """Float seconds -> ``genpy.Time`` (what ``header.stamp`` takes; ``rospy.Time`` is one).

    A negative or non-finite time cannot be a ROS stamp: :class:`ConversionError`.
    """
    try:
        x = float(t)
    except (TypeError, ValueError):
        raise ConversionError(f"time must be a number, got {t!r}") from None
    try:
        secs, nsecs = split_stamp(x)
    except ValueError as exc:
        raise ConversionError(str(exc)) from None
    return genpy.Time(secs, nsecs)


def _check_type(msg: Any, expected: str) -> None:
    got = getattr(msg, "_type", None)
    if got != expected:
        raise ConversionError(f"expected a {expected} message, got {got or type(msg).__name__}")


# --------------------------------------------------------------------------- navigation

def navsts_to_sample(msg: Any) -> NavSample:
    """``cola2_msgs/NavSts`` -> :class:`NavSample`, faithfully (NaN stays NaN).

    ``stamp`` is ``header.stamp`` (the time the navigation refers to, SPEC section 6).
    """
    _check_type(msg, "cola2_msgs/NavSts")
    p, o, v, rate = msg.position, msg.orientation, msg.body_velocity, msg.orientation_rate
    return NavSample(
        stamp=to_sec(msg.header.stamp),
        north=float(p.north), east=float(p.east), depth=float(p.depth),
        yaw=float(o.yaw),
        u=float(v.x), v=float(v.y), w=float(v.z),
        r=float(rate.yaw),
        altitude=float(msg.altitude),
        latitude=float(msg.global_position.latitude),
        longitude=float(msg.global_position.longitude),
        origin_latitude=float(msg.origin.latitude),
        origin_longitude=float(msg.origin.longitude),
        roll=float(o.roll), pitch=float(o.pitch),
        position_variance=(float(msg.position_variance.north), float(msg.position_variance.east),
                           float(msg.position_variance.depth)),
        orientation_variance=(float(msg.orientation_variance.roll), float(msg.orientation_variance.pitch),
                              float(msg.orientation_variance.yaw)),
        frame_id=str(msg.header.frame_id),
    )


def sample_to_navsts(sample: NavSample, frame_id: str | None = None) -> Any:
    """:class:`NavSample` -> ``cola2_msgs/NavSts`` (header.stamp = ``sample.stamp``)."""
    msg = rospy_class("NavSts")()
    msg.header.stamp = to_stamp(sample.stamp)
    msg.header.frame_id = sample.frame_id if frame_id is None else frame_id
    msg.global_position.latitude = float(sample.latitude)
    msg.global_position.longitude = float(sample.longitude)
    msg.origin.latitude = float(sample.origin_latitude)
    msg.origin.longitude = float(sample.origin_longitude)
    msg.position.north = float(sample.north)
    msg.position.east = float(sample.east)
    msg.position.depth = float(sample.depth)
    msg.altitude = float(sample.altitude)
    msg.body_velocity.x = float(sample.u)
    msg.body_velocity.y = float(sample.v)
    msg.body_velocity.z = float(sample.w)
    msg.orientation.roll = float(sample.roll)
    msg.orientation.pitch = float(sample.pitch)
    msg.orientation.yaw = float(sample.yaw)
    msg.orientation_rate.yaw = float(sample.r)
    pv, ov = sample.position_variance, sample.orientation_variance
    msg.position_variance.north, msg.position_variance.east, msg.position_variance.depth = map(float, pv)
    msg.orientation_variance.roll, msg.orientation_variance.pitch, msg.orientation_variance.yaw = map(float, ov)
    return msg


# --------------------------------------------------------------------------- setpoints

def setpoints_to_values(msg: Any, expected: int | None = 5, *, limit: float | None = 1.0) -> tuple[float, ...]:
    """``cola2_msgs/Setpoints`` -> the values, checked for what a vehicle can execute.

    Rejected (:class:`ConversionError`) when the count differs from ``expected`` (None: any
    count), a value is not finite, or a value lies outside [-limit, limit] (None: no check).
    """
    _check_type(msg, "cola2_msgs/Setpoints")
    values = tuple(float(x) for x in msg.setpoints)
    if expected is not None and len(values) != expected:
        raise ConversionError(f"setpoints must have {expected} values (one per thruster), got {len(values)}")
    bad = [i for i, x in enumerate(values) if not math.isfinite(x)]
    if bad:
        raise ConversionError(f"setpoints[{bad[0]}] is not finite ({values[bad[0]]!r})")
    if limit is not None:
        out = [i for i, x in enumerate(values) if abs(x) > limit]
        if out:
            raise ConversionError(f"setpoints[{out[0]}] = {values[out[0]]!r} is outside [-{limit}, {limit}]")
    return values


def values_to_setpoints(values: Sequence[float], stamp: float, frame_id: str) -> Any:
    """Values + stamp + frame_id -> ``cola2_msgs/Setpoints``."""
    msg = rospy_class("Setpoints")()
    msg.header.stamp = to_stamp(stamp)
    msg.header.frame_id = str(frame_id)
    msg.setpoints = [float(x) for x in values]
    return msg


def command_to_setpoints(cmd: Command) -> Any:
    """:class:`Command` -> ``cola2_msgs/Setpoints``; ``header.frame_id`` is the command's
    frame (COLA2's setpoint selector ranks messages by it, SPEC section 3)."""
    return values_to_setpoints(cmd.setpoints, cmd.stamp, cmd.frame_id)


def wrench_to_body_force_req(wrench: Sequence[float], stamp: float, requester: str, priority: int,
                             frame_id: str = "girona500/base_link") -> Any:
    """Body wrench [X, Y, Z, N] -> ``cola2_msgs/BodyForceReq`` (issue 20, SPEC 12): force x, y,
    z and torque z; roll and pitch disabled (``disable_axis`` true = not commanded); ``stamp``
    in the vehicle's clock (COLA2 drops the request 0.3 s after it)."""
    msg = rospy_class("BodyForceReq")()
    msg.header.stamp = to_stamp(stamp)
    msg.header.frame_id = str(frame_id)
    msg.goal.requester = str(requester)
    msg.goal.priority = int(priority)
    x, y, z, n = (float(v) for v in wrench)
    msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = x, y, z
    msg.wrench.torque.x = msg.wrench.torque.y = 0.0
    msg.wrench.torque.z = n
    d = msg.disable_axis
    d.x = d.y = d.z = d.yaw = False
    d.roll = d.pitch = True
    return msg


# --------------------------------------------------------------------------- joystick, safety

def joy_to_sample(msg: Any, received: float) -> JoySample:
    """``sensor_msgs/Joy`` -> :class:`JoySample`, stamped with the time it was received.

    Axes and buttons are copied as they are (too few axes, NaN: the core's joystick mapping
    rejects them with a reason). The receive time, not ``header.stamp``, is what the
    joystick timeout runs on: joystick drivers often leave the stamp empty.
    """
    _check_type(msg, "sensor_msgs/Joy")
    return JoySample(stamp=float(received), axes=tuple(float(a) for a in msg.axes),
                     buttons=tuple(int(b) for b in msg.buttons))


def safety_to_sample(msg: Any, received: float) -> SafetySample:
    """``cola2_msgs/SafetySupervisorStatus`` -> :class:`SafetySample`.

    ``stamp`` is ``header.stamp`` when set, else the receive time.
    """
    _check_type(msg, "cola2_msgs/SafetySupervisorStatus")
    stamp = to_sec(msg.header.stamp)
    return SafetySample(
        stamp=stamp if stamp > 0.0 else float(received),
        status_code=int(msg.status_code),
        recovery_action=int(msg.recovery_action.error_level),
        error_string=str(msg.recovery_action.error_string),
    )


# --------------------------------------------------------------------------- outputs

def diagnostics_to_msg(diagnostics: Iterable[Sequence[Any]], stamp: float, hardware_id: str = "girona500",
                       prefix: str = "") -> Any:
    """Core diagnostics ``[(name, level, message, {key: value}), ...]`` -> DiagnosticArray.

    ``level`` is 0..3 or one of ``ok``, ``warn``, ``error``, ``stale``.
    """
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    arr = DiagnosticArray()
    arr.header.stamp = to_stamp(stamp)
    for item in diagnostics:
        name, level, message = item[0], item[1], item[2]
        values = item[3] if len(item) > 3 and item[3] else {}
        if isinstance(level, str):
            lvl = DIAGNOSTIC_LEVELS.get(level.lower())
            if lvl is None:
                raise ConversionError(f"diagnostic level {level!r} is not one of {', '.join(DIAGNOSTIC_LEVELS)}")
        else:
            lvl = int(level)
            if lvl not in (0, 1, 2, 3):
                raise ConversionError(f"diagnostic level {lvl} is not 0..3")
        st = DiagnosticStatus()
        st.level = lvl
        st.name = f"{prefix}{name}"
        st.message = str(message)
        st.hardware_id = hardware_id
        st.values = [KeyValue(key=str(k), value=_format_value(v)) for k, v in dict(values).items()]
        arr.status.append(st)
    return arr


def _format_value(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (dict, list, tuple)):
        return json.dumps(json_safe(v), separators=(",", ":"))
    return str(v)


def waypoints_to_path(waypoints: Iterable[Sequence[float]], stamp: float, frame_id: str = WORLD_FRAME) -> Any:
    """Mission waypoints ``[(N, E, D), ...]`` -> ``nav_msgs/Path`` (x = N, y = E, z = D)."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path

    path = Path()
    path.header.stamp = to_stamp(stamp)
    path.header.frame_id = frame_id
    for i, w in enumerate(waypoints):
        if len(w) < 2:
            raise ConversionError(f"waypoint {i} must have at least (N, E), got {tuple(w)!r}")
        ps = PoseStamped()
        ps.header = path.header
        ps.pose.position.x = float(w[0])
        ps.pose.position.y = float(w[1])
        ps.pose.position.z = float(w[2]) if len(w) > 2 else 0.0
        ps.pose.orientation.w = 1.0
        path.poses.append(ps)
    return path
