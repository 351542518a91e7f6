"""Prediction over the loop delay (a Smith-predictor-like state predictor) and an online
disturbance estimate.

The onshore loop is late three times: a navigation fix is ``age`` seconds old when the bridge
uses it (the uplink's transit, known exactly from ``header.stamp`` against the bridge's
clock), the setpoints computed now act on the vehicle ``transit`` seconds later (the
downlink), and the thrusters need about their time constant ``lag`` to deliver a new force.
:class:`LoopPredictor` rolls the configured model (Eq. 3-11, ``config/``'s coefficients:
never the plant's) forward from the newest fix to ``now + transit + lag`` with the wrenches
the bridge has already sent and the vehicle has not felt yet, each applied ``transit + lag``
after it was sent (a first-order lag approximated by a pure delay of its time constant). The
controller then acts on the state its command will meet.

Model error: the rollout starts from each new fix (the measured state), so the error of the
model only accumulates over one horizon (at most ~1.3 s), never in a loop. What the model
misses (current, wrong damping or mass, thrust loss, buoyancy) is estimated online as a
disturbance force ``d`` [N, N, N, N m] (North, East, Down, yaw): at each new fix the
velocity the rollout predicted from the previous fix is compared with the measured one and
``d += M (v_measured - v_predicted) / observer_time_constant`` (a first-order observer of
time constant ``observer_time_constant``, M the model's inertia per axis). The rollout uses
``d``, so in steady state the prediction is unbiased; the controller may feed ``-d`` forward.

Nothing here reads a clock: times are passed in.
"""
from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass
from typing import Any

from ..params import ControllerParams, VehicleParams

_ZERO = (0.0, 0.0, 0.0, 0.0)

__all__ = ["PredictorSettings", "LoopPredictor", "Prediction", "predictor_settings"]


@dataclass(frozen=True)
class PredictorSettings:
    """Expected downlink transit [s] and thruster lag [s] (``config/controller.yaml``,
    ``prediction``), the rollout step [s], the observer's time constant [s] and the bound of
    the disturbance estimate per axis [N, N, N, N m]."""

    transit: float = 0.0
    lag: float = 0.0
    enabled: bool = True                    # False: the controller acts on the filter's estimate
    step: float = 0.1
    observer_time_constant: float = 0.0     # 0: no disturbance estimate
    disturbance_limit: tuple[float, float, float, float] = (150.0, 150.0, 150.0, 30.0)
    max_horizon: float = 2.0


def predictor_settings(controller: ControllerParams) -> tuple[PredictorSettings, bool]:
    """The predictor's settings from ``modes.pathframe.prediction`` of ``config/controller.yaml``
    (validated by the params package), and whether the transit is ``auto`` (taken as the
    fixes' measured age: a symmetric link)."""
    p = controller.pathframe.prediction
    return PredictorSettings(
        enabled=p.enabled, transit=0.0 if p.transit is None else p.transit, lag=p.lag, step=p.step,
        observer_time_constant=p.observer_time_constant, disturbance_limit=p.disturbance_limit,
        max_horizon=p.max_horizon,
    ), p.transit is None


@dataclass(frozen=True, slots=True)
class Prediction:
    """The state predicted to ``stamp``: NED position, yaw, NED velocity, heave rate, yaw rate."""

    stamp: float
    north: float
    east: float
    depth: float
    yaw: float
    v_north: float
    v_east: float
    v_down: float
    yaw_rate: float


class LoopPredictor:
    """See the module docstring. ``record(t, wrench)`` each command sent; ``on_fix(...)`` each
    new fix (updates the disturbance estimate); ``predict(...)`` the state at a later time."""

    def __init__(self, vehicle: VehicleParams, settings: PredictorSettings) -> None:
        c = vehicle.coefficients
        m, iz = vehicle.mass, vehicle.inertia_z
        self.settings = settings
        self.mass = (m - c.X_udot, m - c.Y_vdot, m - c.Z_wdot, iz - c.N_rdot)
        self._lin = (-c.X_u, -c.Y_v, -c.Z_w, -c.N_r)
        self._quad = (-c.X_uu, -c.Y_vv, -c.Z_ww, -c.N_rr)
        self._gz = -(vehicle.weight - vehicle.buoyancy)
        self.transit = settings.transit
        self.delay = settings.transit + settings.lag
        self._t: list[float] = []
        self._w: list[tuple[float, float, float, float]] = []
        self.disturbance = [0.0, 0.0, 0.0, 0.0]     # N, E, D [N], yaw [N m]
        self._fix: tuple[float, tuple[float, ...]] | None = None
        self._h = math.nan
        self._hm: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    def set_transit(self, transit: float) -> None:
        """The expected downlink transit [s] (e.g. the measured age of the fixes)."""
        self.transit = transit
        self.delay = transit + self.settings.lag

    def reset(self) -> None:
        self._t.clear()
        self._w.clear()
        self.disturbance = [0.0, 0.0, 0.0, 0.0]
        self._fix = None

    # ------------------------------------------------------------------ history
    def record(self, t: float, wrench: tuple[float, float, float, float]) -> None:
        """The body wrench [X, Y, Z, N] of the setpoints sent at ``t`` (held until the next)."""
        ts, ws = self._t, self._w
        ts.append(t)
        ws.append(wrench)
        if len(ts) > 64:                 # keep the last few seconds (longest rollout + delay)
            keep = t - self.settings.max_horizon - self.delay - 1.0
            j = bisect_right(ts, keep) - 1
            if j > 0:
                del ts[:j], ws[:j]

    def wrench_at(self, s: float) -> tuple[float, float, float, float]:
        """The wrench the vehicle feels at ``s``: the one sent at or before ``s - delay``."""
        i = bisect_right(self._t, s - self.delay + 1e-9) - 1
        return self._w[i] if i >= 0 else _ZERO

    # ------------------------------------------------------------------ rollout
    def _hinv(self, h: float) -> tuple[float, float, float, float]:
        """h / M per axis (cached for the usual step)."""
        if h != self._h:
            self._h = h
            self._hm = tuple(h / m for m in self.mass)  # type: ignore[assignment]
        return self._hm

    def rollout(self, t0: float, x: tuple[float, ...], t1: float) -> tuple[float, ...]:
        """The model's state [N, E, D, psi, u, v, w, r] at ``t1`` from ``x`` at ``t0`` under the
        sent wrenches and the disturbance estimate (explicit Euler on the velocities, the
        kinematics on each step's mean velocity; steps <= ``step``)."""
        span = min(t1 - t0, self.settings.max_horizon)
        if span <= 0.0:
            return x
        n_steps = max(1, int(math.ceil(span / self.settings.step - 1e-9)))
        h = span / n_steps
        n, e, d, psi, u, v, w, r = x
        m1, m2, m3, m4 = self._hinv(h)
        l1, l2, l3, l4 = self._lin
        q1, q2, q3, q4 = self._quad
        dn, de, dd, dr = self.disturbance
        gz = self._gz
        cos, sin = math.cos, math.sin
        ts, ws, delay = self._t, self._w, self.delay
        nt = len(ts)
        i = bisect_right(ts, t0 - delay + 1e-9) - 1   # the wrench felt at t0
        s = t0
        for _ in range(n_steps):
            while i + 1 < nt and ts[i + 1] <= s - delay + 1e-9:
                i += 1
            X, Y, Z, Nm = ws[i] if i >= 0 else _ZERO
            c, sn = cos(psi), sin(psi)
            # disturbance (NED) seen in the body frame
            bx = c * dn + sn * de
            by = c * de - sn * dn
            u1 = u + (X + bx - (l1 + q1 * abs(u)) * u) * m1
            v1 = v + (Y + by - (l2 + q2 * abs(v)) * v) * m2
            w1 = w + (Z + dd - (l3 + q3 * abs(w)) * w - gz) * m3
            r1 = r + (Nm + dr - (l4 + q4 * abs(r)) * r) * m4
            # kinematics on the step's mean velocities (trapezoidal)
            rm = 0.5 * (r + r1)
            um, vm = 0.5 * (u + u1), 0.5 * (v + v1)
            psi_m = psi + 0.5 * h * rm
            cm, sm = cos(psi_m), sin(psi_m)
            n += h * (cm * um - sm * vm)
            e += h * (sm * um + cm * vm)
            d += h * 0.5 * (w + w1)
            psi += h * rm
            u, v, w, r = u1, v1, w1, r1
            s += h
        return (n, e, d, psi, u, v, w, r)

    # ------------------------------------------------------------------ observer
    def on_fix(self, stamp: float, x: tuple[float, ...]) -> None:
        """A new fix: the filter's state ``x`` (8, body velocities) at its ``stamp``."""
        prev = self._fix
        self._fix = (stamp, x)
        tc = self.settings.observer_time_constant
        if prev is None or tc <= 0.0:
            return
        t0, x0 = prev
        dt = stamp - t0
        if not (0.0 < dt <= 1.0):
            return                      # a gap (outage, restart): no velocity comparison
        xp = self.rollout(t0, x0, stamp)
        psi = x[3]
        c, s = math.cos(psi), math.sin(psi)
        eu, ev, ew, er = x[4] - xp[4], x[5] - xp[5], x[6] - xp[6], x[7] - xp[7]
        m1, m2, m3, m4 = self.mass
        k = 1.0 / max(tc, dt)           # d += M err / tc (at most the whole error in one fix)
        fu, fv = m1 * eu * k, m2 * ev * k
        dist = self.disturbance
        lim = self.settings.disturbance_limit
        upd = (c * fu - s * fv, s * fu + c * fv, m3 * ew * k, m4 * er * k)
        for i in range(4):
            val = dist[i] + upd[i]
            dist[i] = min(max(val, -lim[i]), lim[i])

    def predict(self, now: float) -> Prediction | None:
        """The state at ``now + transit + lag`` from the newest fix (None before one)."""
        if self._fix is None:
            return None
        t0, x0 = self._fix
        target = now + self.delay
        n, e, d, psi, u, v, w, r = self.rollout(t0, x0, target)
        c, s = math.cos(psi), math.sin(psi)
        return Prediction(target, n, e, d, psi, c * u - s * v, s * u + c * v, w, r)
