"""COLA2's captain, the parts an outside computer meets (SPEC 12).

* States of ``cola2_msgs/CaptainStatus`` (IDLE, EXTERNALMISSION, ...), published about 2 Hz.
* ``captain/enable_external_mission`` / ``captain/disable_external_mission`` (Trigger): the
  captain records the caller's node name; while it runs an external mission it is not idle,
  which silences the heartbeat rule.
* When the captain ends an external mission itself (e.g. on ABORT or ABORT_AND_SURFACE), it
  calls the ``disable`` Trigger service under the caller's node name (``<caller>/disable``):
  :meth:`Captain.abort` returns those service names for the shell to call.
* ABORT_AND_SURFACE sets it idle and keeps position on the surface at priority SAFETY = 30:
  a request into the vehicle's controller (:meth:`Captain.requests`), a PD on the position
  held (N, E where the abort happened), the heading held, and a constant upward force.

Time is passed in; navigation as (north, east, depth, yaw, u, v, w, r).
"""
from __future__ import annotations

import math
from typing import Sequence

from .constants import CaptainState, Priority
from .controller import BodyForceRequest

__all__ = ["Captain", "KEEP_POSITION_REQUESTER"]

KEEP_POSITION_REQUESTER = "captain/safety_keep_position"


class Captain:
    """The captain of SPEC 12 (module docstring). ``state`` a :class:`CaptainState`,
    ``message`` its status text, ``external_caller`` the node that enabled the external
    mission (None when none), ``surface_hold`` the (N, E, yaw) kept on the surface, or None."""

    #: keep-position gains: X, Y [N/m, N/(m/s)], N [N m/rad, N m/(rad/s)]; upward force [N]
    KP_XY, KD_XY, KP_YAW, KD_YAW, UP_FORCE = 60.0, 120.0, 40.0, 40.0, 60.0

    def __init__(self) -> None:
        self.state = CaptainState.IDLE
        self.message = "Idle"
        self.external_caller: str | None = None
        self.surface_hold: tuple[float, float, float] | None = None
        self.disable_calls: list[str] = []     # every <caller>/disable asked for, in order

    @property
    def idle(self) -> bool:
        return self.state == CaptainState.IDLE

    def enable_external_mission(self, caller: str) -> tuple[bool, str]:
        """Trigger ``captain/enable_external_mission`` from node ``caller``."""
        if self.state not in (CaptainState.IDLE, CaptainState.EXTERNALMISSION):
            return False, f"captain busy ({self.state.name})"
        if self.state == CaptainState.EXTERNALMISSION and self.external_caller not in (None, caller):
            return False, f"external mission already enabled by {self.external_caller}"
        self.state, self.external_caller = CaptainState.EXTERNALMISSION, caller
        self.surface_hold = None
        self.message = f"External mission of {caller}"
        return True, "external mission enabled"

    def disable_external_mission(self, caller: str) -> tuple[bool, str]:
        """Trigger ``captain/disable_external_mission`` (the caller ends it: no disable call)."""
        if self.state != CaptainState.EXTERNALMISSION:
            return False, "no external mission running"
        self.state, self.external_caller, self.message = CaptainState.IDLE, None, "Idle"
        return True, "external mission disabled"

    def abort(self, reason: str, surface: bool = False,
              navigation: Sequence[float] | None = None) -> list[str]:
        """ABORT (``surface`` False) or ABORT_AND_SURFACE: missions end, the captain is idle;
        with ``surface`` it keeps position on the surface from ``navigation``. Returns the
        ``<caller>/disable`` services to call (the external mission it ended itself)."""
        calls = []
        if self.state == CaptainState.EXTERNALMISSION and self.external_caller:
            calls.append(f"{self.external_caller.rstrip('/')}/disable")
        self.state, self.external_caller = CaptainState.IDLE, None
        self.message = f"Aborted: {reason}"
        if surface:
            n, e, yaw = (navigation[0], navigation[1], navigation[3]) if navigation is not None else (0.0, 0.0, 0.0)
            self.surface_hold = (float(n), float(e), float(yaw))
            self.message = f"Keep position on the surface: {reason}"
        self.disable_calls.extend(calls)
        return calls

    def requests(self, t: float, navigation: Sequence[float] | None) -> list[BodyForceRequest]:
        """The captain's own requests at ``t`` (the keep position on the surface at SAFETY)."""
        if self.surface_hold is None or navigation is None:
            return []
        n0, e0, yaw0 = self.surface_hold
        n, e, _d, yaw, u, v, _w, r = navigation
        c, s = math.cos(yaw), math.sin(yaw)
        dn, de = n0 - n, e0 - e
        ex, ey = c * dn + s * de, -s * dn + c * de          # position error in the body frame
        dyaw = math.atan2(math.sin(yaw0 - yaw), math.cos(yaw0 - yaw))
        X = self.KP_XY * ex - self.KD_XY * u
        Y = self.KP_XY * ey - self.KD_XY * v
        N = self.KP_YAW * dyaw - self.KD_YAW * r
        return [BodyForceRequest(t, KEEP_POSITION_REQUESTER, int(Priority.SAFETY),
                                 (X, Y, -self.UP_FORCE, 0.0, 0.0, N), (False, False, False, True, True, False))]
