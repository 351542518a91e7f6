"""Motion control (article Section 3.2, Table 3): position/yaw PIDs -> body wrench.

Two modes:

``paper`` — the article's scheme as printed. Separate PIDs on North, East and Down drive the
vehicle to the active target waypoint (N_{k+1}, E_{k+1}, D_{k+1}) and a yaw PID tracks the
LOS heading psi_d of Eq. 13. The NED forces are rotated into the body frame (Eq. 2's
kinematics, J(psi)^T) to give [X, Y, Z, N]. No compensation of environmental forces: the
Down PID alone leaves the steady error (B - W) / K_P ~ 0.54 m against the 81 N of buoyancy.

``pathframe`` — the product's default, robust by design (docs/control_design.md). It acts on
the state predicted over the whole loop delay (``gnc/prediction.py``: fix age + downlink
transit + thruster lag, rolled through the configured model with the wrenches already sent)
and splits the position error along and across the active leg:

* along-track: a P+I speed loop to U_d = min(U_cruise, sqrt(2 a d)), feed-forward of the
  model's damping D(U_d) U_d (Eq. 9-11) and of the online disturbance estimate, bounded to
  ``along_share`` of what the thrusters have left once heave, yaw and the cross-track force
  are served (:meth:`ThrusterModel.headroom` on Eq. 6): the path comes before the speed, so
  the allocation's scaling never takes authority from the cross-track force, and against a
  head current with no cross demand the whole surge thrust is there (never less than
  ``along_floor`` of the surge thrust: when heave, yaw and cross alone saturate, the vehicle
  keeps moving along the leg);
* cross-track: a PID on e (Eq. 16) and the disturbance estimate; a steady cross force
  (current) turns the heading into it (crab), so the surge thrusters carry part of it;
* heave: a PID + the buoyancy feed-forward B - W (Eq. 7-8) + the disturbance estimate;
* yaw: a PID on psi_d of the LOS law (Eq. 13-15) plus the crab angle.

Gains are not Table 3's: each loop's bandwidth w is set by pole placement on the configured
inertia M (K_P = M w^2, K_D = 2 zeta M w, K_I = M w^3 / ratio) and lowered against the loop
delay T, w = w0 / (1 + w0 T / phase). Integrators use conditional anti-windup: while the
part of the wrench they act on was cut by the allocation they only move back out of the
saturation (surge/sway: ``saturated``; heave/yaw, which the priority allocation keeps whole
unless they alone exceed the thrusters: ``saturated_zn``). Every value comes from
``config/controller.yaml``; none is defaulted here.

While turning at a waypoint (cascade switching, Section 3.1) both modes hold position on the
waypoint with NED PIDs (the pathframe mode with its feed-forwards and integrals).

Derivative terms act on the filter's estimated (or predicted) velocity, never on
differentiated noisy positions. Angles are wrapped.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from ..params import ControllerParams, PidGains, VehicleParams
from ..vehicle.thrusters import shared_thruster_model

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


class _Axis:
    """A PID of the robust mode with gains from a bandwidth (pole placement on the model's
    inertia M: K_P = M w^2, K_D = 2 zeta M w, K_I = M w^3 / integral_ratio) and conditional
    anti-windup: while the output saturated in the previous cycle the integral moves only when
    its increment pulls the output back inside (never further into the saturation), so a long
    stretch of saturation neither winds it up nor freezes it at a stale value."""

    __slots__ = ("inertia", "zeta", "ratio", "limit", "integral", "kp", "kd", "ki", "last")

    def __init__(self, inertia: float, zeta: float, ratio: float, limit: float) -> None:
        self.inertia, self.zeta, self.ratio, self.limit = inertia, zeta, ratio, limit
        self.integral = 0.0
        self.kp = self.kd = self.ki = 0.0
        self.last = 0.0

    def tune(self, w: float) -> None:
        m = self.inertia
        self.kp, self.kd = m * w * w, 2.0 * self.zeta * m * w
        self.ki = m * w * w * w / self.ratio if self.ratio > 0.0 else 0.0

    def reset(self) -> None:
        self.integral = 0.0
        self.last = 0.0

    def update(self, error: float, rate: float, dt: float, saturated: bool) -> float:
        ki = self.ki
        if ki > 0.0 and dt > 0.0 and (not saturated or error * self.last < 0.0):
            b = self.limit / ki
            i = self.integral + error * dt
            self.integral = b if i > b else -b if i < -b else i
        out = self.kp * error + ki * self.integral - self.kd * rate
        self.last = out
        return out


class Controller:
    """The motion controller of one mode; ``update`` is called once per control cycle.

    ``loop_delay`` [s] (set by the cycle each cycle: the fix's age + the expected transit and
    lag) schedules the robust mode's bandwidths (see :meth:`_schedule`); ``disturbance``
    (North, East, Down [N], yaw [N m]) is the predictor's online estimate, fed forward when
    the mode's ``disturbance_feedforward`` is set.
    """

    def __init__(self, params: ControllerParams, vehicle: VehicleParams) -> None:
        self.params = params
        self.mode = params.mode
        x = params.pathframe      # typed, validated by the params package (config/controller.yaml)
        pf = self.mode == "pathframe"
        # the paper mode: Table 3's PIDs exactly as printed
        self.north = Pid(params.north)
        self.east = Pid(params.east)
        self.down = Pid(params.down)
        self.yaw = Pid(params.yaw)
        self.saturated = False   # set by the caller after allocation
        # ... and whether the heave/yaw part itself was cut (the priority allocation keeps it
        # whole otherwise): the robust mode's heave and yaw integrators follow this one
        self.saturated_zn = False
        self.loop_delay = 0.0
        self.disturbance: Sequence[float] = (0.0, 0.0, 0.0, 0.0)
        self._last_t: float | None = None
        c = vehicle.coefficients
        self._xu, self._xuu = c.X_u, c.X_uu
        if not pf:
            return
        self.cruise = x.cruise_speed
        self.decel = x.approach_deceleration
        self.z_ff = vehicle.net_buoyancy if x.buoyancy_feedforward else 0.0
        self.damping_ff = x.damping_feedforward
        self.dist_ff = x.disturbance_feedforward
        self.crab = x.crab_into_disturbance
        self.max_crab = math.radians(x.max_crab_deg)
        self.phase = x.delay_phase
        zeta = x.damping_ratio
        ratio = x.integral_ratio
        ilim = x.integral_limit
        mass = (vehicle.mass - c.X_udot, vehicle.mass - c.Y_vdot, vehicle.mass - c.Z_wdot,
                vehicle.inertia_z - c.N_rdot)
        self.inertia = mass
        self.w0 = {k: getattr(x, f"bandwidth_{k}") for k in ("position", "depth", "yaw", "speed")}
        m_h = 0.5 * (mass[0] + mass[1])
        self.ax_cross = _Axis(mass[1], zeta, ratio, ilim)
        self.ax_north = _Axis(m_h, zeta, ratio, ilim)
        self.ax_east = _Axis(m_h, zeta, ratio, ilim)
        self.ax_down = _Axis(mass[2], zeta, ratio, ilim)
        self.ax_yaw = _Axis(mass[3], x.yaw_damping_ratio, ratio, x.yaw_integral_limit)
        self.ax_speed = _Axis(mass[0], 0.0, 0.0, ilim)     # a P+I speed loop: tuned in _schedule
        self.speed_ratio = x.speed_integral_ratio
        th = vehicle.thrusters
        fmax = min(th.positive.max_force, th.negative.max_force)
        self.along_limit = 2.0 * fmax       # what two surge thrusters give at most
        self.along_share = x.along_share
        self.along_floor = x.along_floor * self.along_limit   # never cut below this [N]
        self._thrusters = shared_thruster_model(th)
        self._along_capped = False          # the along force was cut to the headroom last cycle
        self._tuned_for = math.nan
        self._schedule(0.0)

    def _schedule(self, delay: float) -> None:
        """Bandwidths against the loop delay T: w = w0 / (1 + w0 T / phase), i.e. w -> w0 for
        a prompt loop and w T -> phase (the phase the delay may take at crossover) for a slow
        one. Gains follow by pole placement on the configured model's inertia."""
        if abs(delay - self._tuned_for) < 0.02:
            return
        self._tuned_for = delay
        ph = self.phase

        def w(k: str) -> float:
            w0 = self.w0[k]
            return w0 / (1.0 + w0 * delay / ph) if ph > 0.0 else w0

        wp, wd, wy, ws = w("position"), w("depth"), w("yaw"), w("speed")
        for a in (self.ax_cross, self.ax_north, self.ax_east):
            a.tune(wp)
        self.ax_down.tune(wd)
        self.ax_yaw.tune(wy)
        sp = self.ax_speed
        sp.kp, sp.kd = sp.inertia * ws, 0.0
        sp.ki = sp.inertia * ws * ws / self.speed_ratio if self.speed_ratio > 0.0 else 0.0

    def reset(self) -> None:
        for p in (self.north, self.east, self.down, self.yaw):
            p.reset()
        if self.mode == "pathframe":
            for a in (self.ax_cross, self.ax_north, self.ax_east, self.ax_down, self.ax_yaw, self.ax_speed):
                a.reset()
        self._last_t = None
        self.saturated = False
        self.saturated_zn = False
        self._along_capped = False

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
        if self.mode != "pathframe":
            return self._paper(north, east, depth, yaw, v_north, v_east, v_down, yaw_rate, target, psi_d, dt)
        return self._robust(north, east, depth, yaw, v_north, v_east, v_down, yaw_rate, start, target, psi_d,
                            holding, dt)

    def _paper(self, north: float, east: float, depth: float, yaw: float, v_north: float, v_east: float,
               v_down: float, yaw_rate: float, target: tuple[float, float, float], psi_d: float, dt: float
               ) -> tuple[tuple[float, float, float, float], tuple[float, float, float], float, float]:
        """The article's scheme as printed: NED PIDs on the active waypoint, yaw PID on psi_d,
        integrators frozen while the allocation saturated in the previous cycle."""
        freeze = self.saturated
        yaw_err = (psi_d - yaw + _PI) % _TWO_PI - _PI      # wrap_angle
        m_yaw = self.yaw.update(yaw_err, yaw_rate, dt, freeze)
        f_d = self.down.update(target[2] - depth, v_down, dt, freeze)
        f_n = self.north.update(target[0] - north, v_north, dt, freeze)
        f_e = self.east.update(target[1] - east, v_east, dt, freeze)
        c, s = math.cos(yaw), math.sin(yaw)         # ned_to_body
        return (c * f_n + s * f_e, -s * f_n + c * f_e, f_d, m_yaw), (f_n, f_e, f_d), yaw_err, 0.0

    def _robust(self, north: float, east: float, depth: float, yaw: float, v_north: float, v_east: float,
                v_down: float, yaw_rate: float, start: tuple[float, float, float],
                target: tuple[float, float, float], psi_d: float, holding: bool, dt: float
                ) -> tuple[tuple[float, float, float, float], tuple[float, float, float], float, float]:
        """The product's default (module docstring), on the state predicted over the loop delay."""
        self._schedule(self.loop_delay)
        sat = self.saturated            # surge/sway cut: the horizontal integrators hold
        sat_zn = self.saturated_zn      # heave/yaw cut: only then do their integrators hold
        dn, de, dd, dr = self.disturbance if self.dist_ff else (0.0, 0.0, 0.0, 0.0)
        f_d = self.ax_down.update(target[2] - depth, v_down, dt, sat_zn) + self.z_ff - dd
        speed_ref = 0.0
        chi = psi_d
        if holding:
            f_n = self.ax_north.update(target[0] - north, v_north, dt, sat) - dn
            f_e = self.ax_east.update(target[1] - east, v_east, dt, sat) - de
            self.ax_cross.reset()
            self.ax_speed.reset()
        else:
            (n0, e0, _), (n1, e1, _) = start, target
            chi = math.atan2(e1 - e0, n1 - n0)                     # Eq. 14
            c, s = math.cos(chi), math.sin(chi)
            e = -(north - n0) * s + (east - e0) * c                # Eq. 16
            along_to_go = (n1 - north) * c + (e1 - east) * s
            v_t = v_north * c + v_east * s
            v_n = -v_north * s + v_east * c
            u_d = min(self.cruise, math.sqrt(2.0 * self.decel * max(along_to_go, 0.0)))
            speed_ref = u_d
            # feed-forwards: the model's damping at the reference speed (Eq. 9-11) and the
            # online disturbance estimate in the path frame
            ff = -(self._xu * u_d + self._xuu * abs(u_d) * u_d) if self.damping_ff else 0.0
            d_t, d_c = dn * c + de * s, -dn * s + de * c
            lim = self.along_limit
            f_t = ff - d_t + self.ax_speed.update(u_d - v_t, 0.0, dt, sat or self._along_capped)
            f_t = lim if f_t > lim else -lim if f_t < -lim else f_t
            f_c = self.ax_cross.update(-e, v_n, dt, sat) - d_c
            f_n, f_e = c * f_t - s * f_c, s * f_t + c * f_c
            self.ax_north.reset()
            self.ax_east.reset()
            if self.crab:
                # point the surge thrusters partly into a steady cross force (current): the
                # slow part of the cross demand (integral and disturbance) over the along one
                slow_c = self.ax_cross.ki * self.ax_cross.integral - d_c
                beta = math.atan2(slow_c, max(abs(f_t), 1.0))
                beta = min(max(beta, -self.max_crab), self.max_crab)
                psi_d = psi_d + beta
        yaw_err = (psi_d - yaw + _PI) % _TWO_PI - _PI      # wrap_angle
        m_yaw = self.ax_yaw.update(yaw_err, yaw_rate, dt, sat_zn) - dr
        if not holding and abs(f_t) <= self.along_floor:
            self._along_capped = False      # within the floor: never cut (no headroom needed)
        elif not holding:
            # the path before the speed: the along force takes only a share of what the
            # thrusters have left after heave, yaw and the cross-track force (body frame)
            cd, sd = math.cos(chi - yaw), math.sin(chi - yaw)
            sign = 1.0 if f_t >= 0.0 else -1.0
            room = self.along_share * self._thrusters.headroom(
                (-f_c * sd, f_c * cd, f_d, m_yaw), (sign * cd, sign * sd, 0.0, 0.0))
            if room < self.along_floor:
                room = self.along_floor     # heave/yaw/cross alone saturate: keep moving along
            self._along_capped = abs(f_t) > room
            if self._along_capped:
                f_t = sign * room
                f_n, f_e = c * f_t - s * f_c, s * f_t + c * f_c
        c, s = math.cos(yaw), math.sin(yaw)         # ned_to_body
        return (c * f_n + s * f_e, -s * f_n + c * f_e, f_d, m_yaw), (f_n, f_e, f_d), yaw_err, speed_ref
