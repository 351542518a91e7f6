"""COLA2's controller on the vehicle: requests merged by priority, allocated, co-published (SPEC 12).

Rules (SPEC 12), each a small class:

* :class:`RequestMerger` keeps the newest ``BodyForceReq`` per ``goal.requester``, drops a
  request 0.3 s after its ``header.stamp`` (the vehicle's clock), and merges per axis: the
  highest priority that commands the axis wins, equal priorities add, ``disable_axis`` true
  means the request does not command that axis.
* :class:`ThrusterSwitch`: ``controller/enable_thrusters`` / ``disable_thrusters``; COLA2's
  Girona500 configuration starts disabled (the simulated vehicle takes a parameter).
* :class:`ZeroVelocityHold`: with no request at all, below 1 m depth the controller holds zero
  velocity at priority SAFETY_LOW = 5. Here a PI on the vehicle's own body velocity (u, v, w, r
  from its navigation), gains documented on the class; COLA2's own velocity controller is not
  reproduced term by term (only the fact that it holds).
* :class:`Cola2Controller` runs at 10 Hz: the merged wrench (or the hold) allocated with the
  VEHICLE's thrust matrix and polynomial tables (``config/cola2_girona500.yaml``, not the
  bridge's), published framed ``girona500/base_link``; zeros while the thrusters are disabled
  or its navigation is older than 1 s. Each cycle reports whose request won (the requester
  name, ``"a+b"`` when equal priorities added), for the "bridge in charge" share.

Wrenches are 6 floats (X, Y, Z, K, M, N) as ``geometry_msgs/Wrench`` (force then torque);
the allocation uses X, Y, Z, N (the 4-DOF vehicle, SPEC 4). Time is passed in.
"""
from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Sequence

from .constants import (CONTROLLER_FRAME, CONTROLLER_RATE_HZ, HOLD_DEPTH, N_THRUSTERS, NAVIGATION_TIMEOUT,
                        REQUEST_TIMEOUT, Priority)

__all__ = ["BodyForceRequest", "Merge", "RequestMerger", "ThrusterSwitch", "ZeroVelocityHold",
           "ControllerOutput", "Cola2Controller", "HOLD_REQUESTER", "AXES"]

AXES = ("x", "y", "z", "roll", "pitch", "yaw")
#: requester name of the controller's own zero-velocity hold
HOLD_REQUESTER = "controller/zero_velocity_hold"


@dataclass(frozen=True)
class BodyForceRequest:
    """A ``cola2_msgs/BodyForceReq`` without ROS: ``stamp`` [s, vehicle clock], ``requester``,
    ``priority``, ``wrench`` (X, Y, Z, K, M, N), ``disable_axis`` (x, y, z, roll, pitch, yaw)."""

    stamp: float
    requester: str
    priority: int
    wrench: tuple[float, float, float, float, float, float]
    disable_axis: tuple[bool, bool, bool, bool, bool, bool] = (False,) * 6

    def __post_init__(self) -> None:
        if len(self.wrench) != 6 or len(self.disable_axis) != 6:
            raise ValueError("wrench and disable_axis need 6 entries (x, y, z, roll, pitch, yaw)")


@dataclass(frozen=True)
class Merge:
    """The merged request of one cycle: ``wrench`` (6), ``commanded`` per axis, ``priority``
    per axis (-1 where no request commands it), ``winner``: the requester(s) at the highest
    priority that contributed ("" when none), ``requesters``: every contributor."""

    wrench: tuple[float, ...]
    commanded: tuple[bool, ...]
    priority: tuple[int, ...]
    winner: str
    requesters: tuple[str, ...]

    @property
    def empty(self) -> bool:
        return not any(self.commanded)


_EMPTY = Merge((0.0,) * 6, (False,) * 6, (-1,) * 6, "", ())


class RequestMerger:
    """Newest request per requester, 0.3 s expiry on stamp, per-axis priority merge (SPEC 12)."""

    def __init__(self, timeout: float = REQUEST_TIMEOUT) -> None:
        self.timeout = float(timeout)
        self._newest: dict[str, BodyForceRequest] = {}
        self.received = 0
        self.expired_on_arrival = 0

    def add(self, request: BodyForceRequest, now: float | None = None) -> None:
        """Keep ``request`` as its requester's newest (``now``: count it if already too old)."""
        if not all(math.isfinite(v) for v in request.wrench) or not math.isfinite(request.stamp):
            return
        self.received += 1
        if now is not None and now - request.stamp > self.timeout:
            self.expired_on_arrival += 1
        self._newest[request.requester] = request

    def alive(self, t: float) -> list[BodyForceRequest]:
        """The requests not older than 0.3 s at ``t`` (by their stamp); expired ones forgotten."""
        out = []
        for name in list(self._newest):
            r = self._newest[name]
            if t - r.stamp > self.timeout:
                del self._newest[name]
            else:
                out.append(r)
        return out

    def merge(self, t: float, extra: Sequence[BodyForceRequest] = ()) -> Merge:
        """The merged request at ``t`` (plus ``extra``, e.g. the captain's, taken as alive)."""
        reqs = self.alive(t) + list(extra) if self._newest else list(extra)
        if not reqs:
            return _EMPTY
        if len(reqs) == 1:                  # the common case: one requester (the fast path)
            r = reqs[0]
            on = tuple(not d for d in r.disable_axis)
            return Merge(tuple(w if c else 0.0 for w, c in zip(r.wrench, on)), on,
                         tuple(r.priority if c else -1 for c in on), r.requester if any(on) else "",
                         (r.requester,) if any(on) else ())
        wrench = [0.0] * 6
        prio = [-1] * 6
        commanded = [False] * 6
        contributors: list[set[str]] = [set() for _ in range(6)]
        for i in range(6):
            best = -1
            for r in reqs:
                if not r.disable_axis[i] and r.priority > best:
                    best = r.priority
            if best < 0:
                continue
            commanded[i], prio[i] = True, best
            for r in reqs:
                if not r.disable_axis[i] and r.priority == best:
                    wrench[i] += r.wrench[i]
                    contributors[i].add(r.requester)
        top = max(prio)
        winners = sorted(set().union(*(c for c, p in zip(contributors, prio) if p == top))) if top >= 0 else []
        return Merge(tuple(wrench), tuple(commanded), tuple(prio), "+".join(winners),
                     tuple(sorted(set().union(*contributors))))


class ThrusterSwitch:
    """``controller/enable_thrusters`` and ``controller/disable_thrusters`` (SPEC 12): COLA2's
    Girona500 starts disabled; ``enabled_at_start`` is the simulated vehicle's parameter."""

    def __init__(self, enabled_at_start: bool = False) -> None:
        self.enabled = bool(enabled_at_start)

    def enable(self) -> tuple[bool, str]:
        self.enabled = True
        return True, "thrusters enabled"

    def disable(self) -> tuple[bool, str]:
        self.enabled = False
        return True, "thrusters disabled"


class ZeroVelocityHold:
    """Zero body velocity (u, v, w, r) by a PI on the vehicle's own navigation, the
    controller's request at SAFETY_LOW when no request arrives below 1 m depth (SPEC 12).

    Gains (per axis X, Y, Z, N): ``kp`` [N/(m/s), N m/(rad/s)] = (200, 200, 200, 60), ``ki`` =
    (20, 20, 40, 5) per second, the integral clamped at (60, 60, 120, 20) N (N m); the heave
    integral takes up the net buoyancy. The integral restarts whenever the hold starts.
    """

    KP = (200.0, 200.0, 200.0, 60.0)
    KI = (20.0, 20.0, 40.0, 5.0)
    I_MAX = (60.0, 60.0, 120.0, 20.0)

    def __init__(self) -> None:
        self._i = [0.0, 0.0, 0.0, 0.0]
        self._t: float | None = None

    def reset(self) -> None:
        self._i = [0.0, 0.0, 0.0, 0.0]
        self._t = None

    def request(self, t: float, velocity: Sequence[float]) -> BodyForceRequest:
        """The hold's request at ``t`` for body velocity (u, v, w, r)."""
        dt = 0.0 if self._t is None else max(0.0, min(t - self._t, 0.5))
        self._t = t
        out = []
        for k in range(4):
            e = -float(velocity[k])
            lim = self.I_MAX[k]
            self._i[k] = max(-lim, min(lim, self._i[k] + self.KI[k] * e * dt))
            out.append(self.KP[k] * e + self._i[k])
        X, Y, Z, N = out
        return BodyForceRequest(t, HOLD_REQUESTER, int(Priority.SAFETY_LOW), (X, Y, Z, 0.0, 0.0, N),
                                (False, False, False, True, True, False))


@dataclass(frozen=True)
class ControllerOutput:
    """One cycle of COLA2's controller: the ``setpoints`` it publishes framed ``frame_id``,
    the allocated ``wrench`` (X, Y, Z, N), ``winner`` (requester whose request won; "" when
    none) and ``reason`` when it outputs zeros ("thrusters disabled", "navigation stale")."""

    t: float
    setpoints: tuple[float, ...]
    frame_id: str
    wrench: tuple[float, float, float, float]
    winner: str
    reason: str = ""
    saturated: bool = False


class Cola2Controller:
    """COLA2's controller of SPEC 12 (see the module docstring).

    ``thrusters``: a :class:`~g500_onshore.vehicle.thrusters.ThrusterModel` of the VEHICLE's
    configuration. ``request(r, now)`` takes a body force request; ``navigation(t, depth,
    velocity)`` the vehicle's own navigation (u, v, w, r); ``step(t, enabled, extra)`` is one
    10 Hz cycle (``extra``: requests of the vehicle's own captain, e.g. a keep-position at
    SAFETY). ``wins`` counts the cycles won by each requester.
    """

    def __init__(self, thrusters, *, frame_id: str = CONTROLLER_FRAME, rate_hz: float = CONTROLLER_RATE_HZ,
                 request_timeout: float = REQUEST_TIMEOUT, navigation_timeout: float = NAVIGATION_TIMEOUT,
                 hold_depth: float = HOLD_DEPTH) -> None:
        self.thrusters = thrusters
        self.frame_id = frame_id
        self.period = 1.0 / float(rate_hz)
        self.merger = RequestMerger(request_timeout)
        self.navigation_timeout = float(navigation_timeout)
        self.hold_depth = float(hold_depth)
        self.hold = ZeroVelocityHold()
        self._holding = False
        self._nav_t = -math.inf
        self._depth = 0.0
        self._velocity: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self._zero = (0.0,) * N_THRUSTERS
        self.wins: Counter[str] = Counter()
        self.cycles = 0
        self.last: ControllerOutput | None = None

    def request(self, request: BodyForceRequest, now: float | None = None) -> None:
        self.merger.add(request, now)

    def navigation(self, t: float, depth: float, velocity: Sequence[float]) -> None:
        """The vehicle's own navigation at ``t``: depth [m] and body velocity (u, v, w, r)."""
        self._nav_t, self._depth = float(t), float(depth)
        u, v, w, r = velocity
        self._velocity = (float(u), float(v), float(w), float(r))

    def step(self, t: float, enabled: bool, extra: Sequence[BodyForceRequest] = ()) -> ControllerOutput:
        """One cycle at ``t``: the setpoints COLA2's controller publishes (see the class)."""
        self.cycles += 1
        merge = self.merger.merge(t, extra)
        reason = ""
        if not enabled:
            reason = "thrusters disabled"
        elif t - self._nav_t > self.navigation_timeout:
            reason = "navigation stale"
        if merge.empty and not reason and self._depth > self.hold_depth:
            if not self._holding:
                self.hold.reset()
            self._holding = True
            merge = self.merger.merge(t, (self.hold.request(t, self._velocity),))
        else:
            self._holding = False
        if reason:
            out = ControllerOutput(t, self._zero, self.frame_id, (0.0, 0.0, 0.0, 0.0), "", reason)
        else:
            w = merge.wrench
            wrench = (w[0], w[1], w[2], w[5])
            sp, saturated = self.thrusters.allocate_setpoints(wrench)
            out = ControllerOutput(t, sp, self.frame_id, wrench, merge.winner, "", saturated)
            if merge.winner:
                self.wins[merge.winner] += 1
        self.last = out
        return out
