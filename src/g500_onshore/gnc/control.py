"""Motion control (article Section 3.2, Table 3): position/yaw PIDs -> body wrench.

Two modes share the Table 3 PIDs:

``paper`` — the article's scheme as printed. Separate PIDs on North, East and Down drive the
vehicle to the active target waypoint (N_{k+1}, E_{k+1}, D_{k+1}) and a yaw PID tracks the
LOS heading psi_d of Eq. 13. The NED forces are rotated into the body frame (Eq. 2's
kinematics, J(psi)^T) to give [X, Y, Z, N]. No compensation of environmental forces: the
Down PID alone leaves the steady error (B - W) / K_P ~ 0.54 m against the 81 N of buoyancy.

``pathframe`` — the product's default, the article's future work (compensate environmental
forces, less oscillation). The position error is split along and across the active leg:

* along-track: a speed loop to a speed profile U_d = min(U_cruise, sqrt(2 a d)) with the
  model's own damping D(U_d) U_d as feed-forward (Eq. 9-11) and an integral against current;
* cross-track: the Table 3 position PID on e (Eq. 16) plus an integral that rejects current;
* heave: the Down PID plus the buoyancy feed-forward B - W (Eq. 7-8) and an integral;
* yaw: the Table 3 yaw PID on psi_d of the LOS law (Eq. 13-15).

While turning at a waypoint (cascade switching, Section 3.1) both modes hold position on the
waypoint with the NED PIDs (the pathframe mode with its feed-forwards and integrals).

Derivative terms act on the filter's estimated velocity, never on differentiated noisy
positions (K_D ~ 1081 N s/m). Integrators are clamped (anti-windup) and frozen while the
allocation saturated in the previous cycle. Angles are wrapped.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..params import ControllerParams, PidGains, VehicleParams

_PI = math.pi
_TWO_PI = 2.0 * math.pi

__all__ = [
    "Pid",
    "ControlInput",
    "ControlOutput",
    "Controller",
    "ned_to_body",
]


def ned_to_body(f_n: float, f_e: float, psi: float) -> tuple[float, float]:
    """Rotate a horizontal NED force into the body frame: [X, Y] = R(psi)^T [F_N, F_E]."""
    c, s = math.cos(psi), math.sin(psi)
    return c * f_n + s * f_e, -s * f_n + c * f_e


class Pid:
    """One PID of Table 3, derivative on the measured rate, clamped integral (anti-windup).

    ``update(error, rate, dt)`` returns ``kp*error + ki*I - kd*rate`` where ``rate`` is the
    time derivative of the measured quantity (so that the D term damps motion and does not
    kick on reference steps) and ``I`` integrates the error while ``freeze`` is false.
    """

    __slots__ = ("kp", "ki", "kd", "limit", "integral")

    def __init__(self, gains: PidGains, integral_limit: float | None = None) -> None:
        self.kp, self.ki, self.kd = gains.kp, gains.ki, gains.kd
        lim = gains.integral_limit if integral_limit is None else integral_limit
        self.limit = lim
        self.integral = 0.0

    def reset(self) -> None:
        self.integral = 0.0

    def update(self, error: float, rate: float, dt: float, freeze: bool = False) -> float:
        if self.ki > 0.0 and not freeze and dt > 0.0:
            self.integral += error * dt
            if math.isfinite(self.limit):
                bound = self.limit / self.ki
                self.integral = min(max(self.integral, -bound), bound)
        return self.kp * error + self.ki * self.integral - self.kd * rate


@dataclass(frozen=True, slots=True)
class ControlInput:
    """What the controller needs each cycle: the estimate and the guidance's reference."""

    t: float
    north: float
    east: float
    depth: float
    yaw: float
    v_north: float        # estimated NED velocity [m/s]
    v_east: float
    v_down: float
    yaw_rate: float       # r [rad/s]
    start: tuple[float, float, float]    # leg start (N, E, D)
    target: tuple[float, float, float]   # leg end / active waypoint (N, E, D)
    psi_d: float          # desired yaw (Eq. 13) [rad]
    holding: bool         # True while turning at the target (cascade switching) or done


@dataclass(frozen=True, slots=True)
class ControlOutput:
    """Body wrench [X, Y, Z, N] and the NED force and references behind it."""

    wrench: tuple[float, float, float, float]
    force_ned: tuple[float, float, float]
    yaw_error: float
    speed_reference: float


class Controller:
    """The motion controller of one mode; ``update`` is called once per control cycle."""

    def __init__(self, params: ControllerParams, vehicle: VehicleParams) -> None:
        self.params = params
        self.mode = params.mode
        x = params.pathframe
        pf = self.mode == "pathframe"
        ilim = x.integral_limit if pf else math.inf
        self.north = Pid(params.north, ilim)
        self.east = Pid(params.east, ilim)
        self.down = Pid(params.down)
        self.yaw = Pid(params.yaw)
        # the path-frame loops (used in that mode only)
        self.cross = Pid(PidGains(params.east.kp, x.cross_track_ki, params.east.kd), ilim)
        self.speed = Pid(PidGains(x.speed_kp, x.speed_ki, 0.0), ilim)
        if pf:
            self.down = Pid(PidGains(params.down.kp, params.down.ki + x.depth_ki, params.down.kd), x.integral_limit)
        self.cruise = x.cruise_speed
        self.decel = x.approach_deceleration
        self.z_ff = vehicle.net_buoyancy if (pf and x.buoyancy_feedforward) else 0.0
        c = vehicle.coefficients
        self._xu, self._xuu = c.X_u, c.X_uu
        self._last_t: float | None = None
        self.saturated = False   # set by the caller after allocation (freezes integrators)

    def reset(self) -> None:
        for p in (self.north, self.east, self.down, self.yaw, self.cross, self.speed):
            p.reset()
        self._last_t = None
        self.saturated = False

    def _dt(self, t: float) -> float:
        dt = 0.0 if self._last_t is None else t - self._last_t
        self._last_t = t
        # A long gap (pause, link outage) must not integrate a huge step.
        return min(max(dt, 0.0), 1.0)

    def update(self, u: ControlInput) -> ControlOutput:
        """One control cycle: PIDs on the errors, NED force -> body wrench (Section 3.2)."""
        return ControlOutput(*self.update_values(u.t, u.north, u.east, u.depth, u.yaw, u.v_north, u.v_east,
                                                 u.v_down, u.yaw_rate, u.start, u.target, u.psi_d, u.holding))

    def update_values(self, t: float, north: float, east: float, depth: float, yaw: float, v_north: float,
                      v_east: float, v_down: float, yaw_rate: float, start: tuple[float, float, float],
                      target: tuple[float, float, float], psi_d: float, holding: bool
                      ) -> tuple[tuple[float, float, float, float], tuple[float, float, float], float, float]:
        """:meth:`update` with the :class:`ControlInput` fields as arguments (the control
        cycle's path: no records built); returns the :class:`ControlOutput` fields
        (wrench, force_ned, yaw_error, speed_reference) as a tuple."""
        dt = self._dt(t)
        freeze = self.saturated
        yaw_err = (psi_d - yaw + _PI) % _TWO_PI - _PI      # wrap_angle
        m_yaw = self.yaw.update(yaw_err, yaw_rate, dt, freeze)
        f_d = self.down.update(target[2] - depth, v_down, dt, freeze) + self.z_ff
        speed_ref = 0.0
        if self.mode == "paper" or holding:
            f_n = self.north.update(target[0] - north, v_north, dt, freeze)
            f_e = self.east.update(target[1] - east, v_east, dt, freeze)
            if self.mode == "pathframe":
                self.cross.update(0.0, 0.0, 0.0)
        else:
            f_n, f_e, speed_ref = self._pathframe(north, east, v_north, v_east, start, target, dt, freeze)
        c, s = math.cos(yaw), math.sin(yaw)         # ned_to_body
        return (c * f_n + s * f_e, -s * f_n + c * f_e, f_d, m_yaw), (f_n, f_e, f_d), yaw_err, speed_ref

    def _pathframe(self, north: float, east: float, v_north: float, v_east: float,
                   start: tuple[float, float, float], target: tuple[float, float, float], dt: float,
                   freeze: bool) -> tuple[float, float, float]:
        (n0, e0, _), (n1, e1, _) = start, target
        chi = math.atan2(e1 - e0, n1 - n0)                     # Eq. 14
        c, s = math.cos(chi), math.sin(chi)
        dn, de = north - n0, east - e0
        e = -dn * s + de * c                                   # Eq. 16
        along_to_go = (n1 - north) * c + (e1 - east) * s
        v_t = v_north * c + v_east * s
        v_n = -v_north * s + v_east * c
        u_d = min(self.cruise, math.sqrt(2.0 * self.decel * max(along_to_go, 0.0)))
        # Feed-forward: the model's damping at the reference speed (Eq. 9-11).
        ff = -(self._xu * u_d + self._xuu * abs(u_d) * u_d)
        f_t = ff + self.speed.update(u_d - v_t, 0.0, dt, freeze)
        f_c = self.cross.update(-e, v_n, dt, freeze)
        # keep the NED position integrators from carrying stale values into the next hold
        self.north.integral = self.east.integral = 0.0
        return c * f_t - s * f_c, s * f_t + c * f_c, u_d
