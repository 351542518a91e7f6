"""The identified 4-DOF Girona500 model (article Section 2.2, Eq. 2-11) and its integrator.

State vector (Eq. 2), 8 floats::

    x = [N, E, D, psi, u, v, w, r]

η = [N, E, D, ψ] in the NED world frame (depth D positive down, ψ positive clockwise seen from
above, kept continuous: *not* wrapped, so that integration never jumps; wrap it where an angle
in [-π, π) is wanted), ν = [u, v, w, r] the body velocities **over ground** (what the DVL
measures in bottom lock).

Dynamics (Eq. 3 with Eq. 4, 7-11, C(ν) = 0 as in the article)::

    M ν̇ = τ − D(ν_r) ν_r − g,          ν_r = ν − R(ψ)ᵀ V_c
    M = diag(m − X_u̇, m − Y_v̇, m − Z_ẇ, I_z − N_ṙ)                         (Eq. 4)
    g = [0, 0, −(W − B), 0],  W = m g, B = ρ g ∇                                 (Eq. 7-8)
    D(ν_r) = −diag(X_u, Y_v, Z_w, N_r) − diag(X_|u|u, Y_|v|v, Z_|w|w, N_|r|r) |ν_r|  (Eq. 9-11)

V_c is an optional constant ocean current in NED [m/s] (the water's velocity, SPEC 4: "the
damping acting on the relative velocity ν_r"); R(ψ)ᵀ V_c is the current seen in the body frame
(yaw-only rotation: u_c = V_N cos ψ + V_E sin ψ, v_c = −V_N sin ψ + V_E cos ψ, w_c = V_D; the
current has no angular part, so r_r = r). The added-mass term acts on ν̇ (not ν̇_r): with the
article's C(ν) = 0 the current's ∂/∂t(R(ψ)ᵀ V_c) coupling (a Coriolis-like term) is neglected
as well; the steady states are exact (zero thrust in a current: ν_r → 0, the vehicle drifts
with the water). With W − B ≈ −81.35 N in sea water (g_z = +81.35 N), the idle vehicle rises.

The sea surface bounds the depth: a step that would end above it ends at D = 0 with w >= 0
(the 81 N buoyant vehicle floats at the surface; ``surface=False`` disables this).

Kinematics η̇ = J(ψ) ν (yaw-only rotation)::

    Ṅ = u cos ψ − v sin ψ,  Ė = u sin ψ + v cos ψ,  Ḋ = w,  ψ̇ = r

Integrator: classical fixed-step RK4 with τ held constant over the step, written in plain
Python floats (8-element numpy arithmetic costs ~1 µs per operation, ~30x slower here).

Step size: :data:`DEFAULT_DT` = 0.05 s, the 20 Hz navigation period (10 Hz control = 2
steps). The slowest/fastest time constants of the model are ~1-5 s (e.g. surge
(m − X_u̇)/(X_u + 2 X_|u|u |u|) ≈ 430/460 ≈ 0.9 s at 1 m/s), so RK4 at 0.05 s is far inside its
accuracy region: halving the step changes a 60 s full-thrust manoeuvre (surge + yaw + heave,
in a 0.2 m/s current) by ~1e-6 m (bar: < 1 mm; see :func:`convergence_error` and the tests).
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..params import HydroCoefficients, ParameterError, VehicleParams

__all__ = ["Girona500Model", "STATE_NAMES", "DOFS", "DEFAULT_DT", "convergence_error"]

#: Names of the 8 state entries, in order (Eq. 2).
STATE_NAMES = ("N", "E", "D", "psi", "u", "v", "w", "r")
#: Velocity DOFs, in order.
DOFS = ("u", "v", "w", "r")
#: Default integration step [s] (see the module docstring).
DEFAULT_DT = 0.05

_COEFF_BY_DOF = {
    "u": ("X_udot", "X_u", "X_uu"),
    "v": ("Y_vdot", "Y_v", "Y_vv"),
    "w": ("Z_wdot", "Z_w", "Z_ww"),
    "r": ("N_rdot", "N_r", "N_rr"),
}


def _floats(name: str, value: ArrayLike | Sequence[float], n: int) -> list[float]:
    """``value`` as a list of n Python floats (finite-ness is checked on the results)."""
    if isinstance(value, np.ndarray):
        if value.shape != (n,):
            raise ValueError(f"{name} must have shape ({n},), got {value.shape}")
        return value.tolist() if value.dtype == float else [float(v) for v in value.tolist()]
    if isinstance(value, (str, bytes)):
        raise ValueError(f"{name} must be a sequence of {n} numbers, got {value!r}")
    try:
        out = [float(v) for v in value]  # type: ignore[union-attr]
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a sequence of {n} numbers, got {value!r}") from exc
    if len(out) != n:
        raise ValueError(f"{name} must have {n} elements, got {len(out)}")
    return out


def _check_finite(name: str, values: Sequence[float]) -> None:
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"{name} must be finite, got {list(values)}")


class Girona500Model:
    """The 4-DOF Girona500 model of the module docstring (Eq. 3-11).

    ``params`` from :func:`g500_onshore.params.load_vehicle` (Table 1, Table 2 set, ρ, g);
    ``current_ned`` the constant NED ocean current [m/s] (default none).

    Exposed terms: ``mass_terms`` = (m − X_u̇, m − Y_v̇, m − Z_ẇ, I_z − N_ṙ) (Eq. 4);
    ``linear_damping`` = (−X_u, −Y_v, −Z_w, −N_r) (Eq. 10); ``quadratic_damping`` =
    (−X_|u|u, −Y_|v|v, −Z_|w|w, −N_|r|r) (Eq. 11); ``restoring`` = g = (0, 0, −(W − B), 0)
    (Eq. 8).
    """

    def __init__(self, params: VehicleParams, current_ned: Sequence[float] = (0.0, 0.0, 0.0),
                 *, surface: bool = True) -> None:
        #: ``surface``: the sea surface bounds the depth (D >= 0, the vehicle floats there);
        #: False lets the equations run above it (for checks of the dynamics alone).
        self.surface = bool(surface)
        self.params = params
        c = params.coefficients
        self._check_coefficients(c)
        m, iz = float(params.mass), float(params.inertia_z)
        self.mass_terms: tuple[float, float, float, float] = (
            m - c.X_udot, m - c.Y_vdot, m - c.Z_wdot, iz - c.N_rdot)
        for name, value in zip(("m - X_udot", "m - Y_vdot", "m - Z_wdot", "I_z - N_rdot"), self.mass_terms):
            if not value > 0.0:
                raise ParameterError("vehicle.coefficients", f"{name} must be > 0, got {value}")
        self.linear_damping: tuple[float, float, float, float] = (-c.X_u, -c.Y_v, -c.Z_w, -c.N_r)
        self.quadratic_damping: tuple[float, float, float, float] = (-c.X_uu, -c.Y_vv, -c.Z_ww, -c.N_rr)
        self.weight = float(params.weight)
        self.buoyancy = float(params.buoyancy)
        #: g_z = −(W − B) [N] (Eq. 8); +81.35 N for Girona500 in sea water.
        self.g_z = -(self.weight - self.buoyancy)
        self.restoring: tuple[float, float, float, float] = (0.0, 0.0, self.g_z, 0.0)
        self._inv_m = tuple(1.0 / v for v in self.mass_terms)
        self.current_ned = current_ned  # property setter checks it

    @staticmethod
    def _check_coefficients(c: HydroCoefficients) -> None:
        for k, v in c.as_dict().items():
            if not math.isfinite(v) or v > 0.0:
                raise ParameterError(f"coefficients.{k}", f"must be finite and <= 0, got {v}")

    # ------------------------------------------------------------------ current
    @property
    def current_ned(self) -> tuple[float, float, float]:
        """Constant ocean current (V_N, V_E, V_D) [m/s], the water's velocity in NED."""
        return self._vc

    @current_ned.setter
    def current_ned(self, value: Sequence[float]) -> None:
        vc = _floats("current_ned", value, 3)
        _check_finite("current_ned", vc)
        self._vc = (vc[0], vc[1], vc[2])

    # ------------------------------------------------------------------ dynamics
    def derivatives(self, x: ArrayLike, tau: ArrayLike) -> np.ndarray:
        """ẋ = [η̇, ν̇] for state x (8) and body wrench τ = [X, Y, Z, N] (4) (Eq. 3, η̇ = J(ψ)ν)."""
        xs = _floats("x", x, 8)
        ts = _floats("tau", tau, 4)
        _check_finite("x", xs)
        _check_finite("tau", ts)
        return np.array(self._deriv(xs, ts))

    def _deriv(self, x: Sequence[float], tau: Sequence[float]) -> tuple[float, ...]:
        _, _, _, psi, u, v, w, r = x
        c, s = math.cos(psi), math.sin(psi)
        vn, ve, vd = self._vc
        ur = u - (c * vn + s * ve)
        vr = v - (-s * vn + c * ve)
        wr = w - vd
        l1, l2, l3, l4 = self.linear_damping
        q1, q2, q3, q4 = self.quadratic_damping
        i1, i2, i3, i4 = self._inv_m
        return (
            c * u - s * v,
            s * u + c * v,
            w,
            r,
            (tau[0] - (l1 + q1 * abs(ur)) * ur) * i1,
            (tau[1] - (l2 + q2 * abs(vr)) * vr) * i2,
            (tau[2] - (l3 + q3 * abs(wr)) * wr - self.g_z) * i3,
            (tau[3] - (l4 + q4 * abs(r)) * r) * i4,
        )

    def step_tuple(self, x: Sequence[float], tau: Sequence[float], dt: float) -> tuple[float, ...]:
        """One RK4 step (τ constant over it) on plain floats: fast path for closed loops.

        ``x``: 8 floats, ``tau``: 4 floats (no shape checks beyond unpacking); returns a tuple
        of 8 floats. A non-finite result (NaN/inf in x, τ or dt) raises ValueError.
        """
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0, got {dt!r}")
        X, Y, Z, Nm = tau
        n0, e0, d0, p0, u0, v0, w0, r0 = x
        vn, ve, vd = self._vc
        l1, l2, l3, l4 = self.linear_damping
        q1, q2, q3, q4 = self.quadratic_damping
        i1, i2, i3, i4 = self._inv_m
        Zg = Z - self.g_z
        cos, sin = math.cos, math.sin
        h = 0.5 * dt
        # Yaw rate is independent of the rest (no current in r): its 4 stages first.
        a1 = (Nm - (l4 + q4 * abs(r0)) * r0) * i4
        r1 = r0 + h * a1
        a2 = (Nm - (l4 + q4 * abs(r1)) * r1) * i4
        r2 = r0 + h * a2
        a3 = (Nm - (l4 + q4 * abs(r2)) * r2) * i4
        r3 = r0 + dt * a3
        a4 = (Nm - (l4 + q4 * abs(r3)) * r3) * i4
        # Stage 1
        c, s = cos(p0), sin(p0)
        ur = u0 - (c * vn + s * ve)
        vr = v0 - (c * ve - s * vn)
        wr = w0 - vd
        kn1 = c * u0 - s * v0
        ke1 = s * u0 + c * v0
        ku1 = (X - (l1 + q1 * abs(ur)) * ur) * i1
        kv1 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
        kw1 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
        # Stage 2
        p = p0 + h * r0
        u = u0 + h * ku1
        v = v0 + h * kv1
        w = w0 + h * kw1
        c, s = cos(p), sin(p)
        ur = u - (c * vn + s * ve)
        vr = v - (c * ve - s * vn)
        wr = w - vd
        kn2 = c * u - s * v
        ke2 = s * u + c * v
        kd2 = w
        ku2 = (X - (l1 + q1 * abs(ur)) * ur) * i1
        kv2 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
        kw2 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
        # Stage 3
        p = p0 + h * r1
        u = u0 + h * ku2
        v = v0 + h * kv2
        w = w0 + h * kw2
        c, s = cos(p), sin(p)
        ur = u - (c * vn + s * ve)
        vr = v - (c * ve - s * vn)
        wr = w - vd
        kn3 = c * u - s * v
        ke3 = s * u + c * v
        kd3 = w
        ku3 = (X - (l1 + q1 * abs(ur)) * ur) * i1
        kv3 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
        kw3 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
        # Stage 4
        p = p0 + dt * r2
        u = u0 + dt * ku3
        v = v0 + dt * kv3
        w = w0 + dt * kw3
        c, s = cos(p), sin(p)
        ur = u - (c * vn + s * ve)
        vr = v - (c * ve - s * vn)
        wr = w - vd
        kn4 = c * u - s * v
        ke4 = s * u + c * v
        kd4 = w
        ku4 = (X - (l1 + q1 * abs(ur)) * ur) * i1
        kv4 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
        kw4 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
        g = dt / 6.0
        out = (
            n0 + g * (kn1 + 2.0 * (kn2 + kn3) + kn4),
            e0 + g * (ke1 + 2.0 * (ke2 + ke3) + ke4),
            d0 + g * (w0 + 2.0 * (kd2 + kd3) + kd4),
            p0 + g * (r0 + 2.0 * (r1 + r2) + r3),
            u0 + g * (ku1 + 2.0 * (ku2 + ku3) + ku4),
            v0 + g * (kv1 + 2.0 * (kv2 + kv3) + kv4),
            w0 + g * (kw1 + 2.0 * (kw2 + kw3) + kw4),
            r0 + g * (a1 + 2.0 * (a2 + a3) + a4),
        )
        if not math.isfinite(out[0] + out[1] + out[2] + out[3] + out[4] + out[5] + out[6] + out[7]):
            raise ValueError(f"non-finite state after step (x={list(x)}, tau={list(tau)}, dt={dt})")
        if out[2] < 0.0 and self.surface:
            # The sea surface: a buoyant vehicle floats there (D = 0, no upward heave).
            out = (out[0], out[1], 0.0, out[3], out[4], out[5], max(out[6], 0.0), out[7])
        return out

    def step(self, x: ArrayLike, tau: ArrayLike, dt: float = DEFAULT_DT) -> np.ndarray:
        """One fixed-step RK4 step of length dt [s] with τ held constant; returns the new x (8)."""
        return np.array(self.step_tuple(_floats("x", x, 8), _floats("tau", tau, 4), float(dt)))

    def advance(self, x: ArrayLike, tau: ArrayLike, duration: float, dt: float = DEFAULT_DT) -> np.ndarray:
        """Integrate ``duration`` [s] with τ constant, in RK4 steps of at most dt (last one shorter)."""
        xs: tuple[float, ...] = tuple(_floats("x", x, 8))
        ts = _floats("tau", tau, 4)
        n, last = self._split(duration, dt)
        step = self.step_tuple
        for _ in range(n):
            xs = step(xs, ts, dt)
        if last > 0.0:
            xs = step(xs, ts, last)
        return np.array(xs)

    @staticmethod
    def _split(duration: float, dt: float) -> tuple[int, float]:
        duration, dt = float(duration), float(dt)
        if not (math.isfinite(duration) and duration >= 0.0):
            raise ValueError(f"duration must be finite and >= 0, got {duration!r}")
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"dt must be finite and > 0, got {dt!r}")
        n = int(math.floor(duration / dt + 1e-9))
        last = duration - n * dt
        if last < 1e-9 * max(1.0, duration):
            last = 0.0
        return n, last

    def simulate(self, x0: ArrayLike, tau_fn: Callable[[float, np.ndarray], ArrayLike],
                 duration: float, dt: float = DEFAULT_DT) -> tuple[np.ndarray, np.ndarray]:
        """Open-loop run: τ = tau_fn(t, x) evaluated at the start of each step (zero-order hold).

        Returns ``(t, X)``: times (n+1,) from 0 to ``duration`` and states (n+1, 8). ``tau_fn``
        gets ``x`` as a read-only numpy array of 8 floats.
        """
        xs: tuple[float, ...] = tuple(_floats("x0", x0, 8))
        _check_finite("x0", xs)
        n, last = self._split(duration, dt)
        steps = [dt] * n + ([last] if last > 0.0 else [])
        times = [0.0]
        states = [xs]
        t = 0.0
        step = self.step_tuple
        for k, h in enumerate(steps):
            xa = np.array(xs)
            xa.setflags(write=False)
            tau = _floats("tau_fn(t, x)", tau_fn(t, xa), 4)
            xs = step(xs, tau, h)
            t = (k + 1) * dt if h == dt else float(duration)
            times.append(t)
            states.append(xs)
        return np.array(times), np.array(states)

    # ------------------------------------------------------------------ analytic
    def steady_state_speed(self, dof: str, force: float) -> float:
        """Steady speed through the water in one DOF under a constant τ component.

        Root of d_lin s + d_quad |s| s = F (Eq. 10-11) with F = τ for u, v, r and
        F = τ − g_z = τ + (W − B) for w (buoyancy included: F < 0 means rising). ``dof`` in
        'u', 'v', 'w', 'r'; ``force`` [N] or [N m] for r. Without current this is also the
        speed over ground.
        """
        if dof not in DOFS:
            raise ValueError(f"dof must be one of {', '.join(DOFS)}, got {dof!r}")
        f = float(force)
        if not math.isfinite(f):
            raise ValueError(f"force must be finite, got {force!r}")
        i = DOFS.index(dof)
        F = f - self.g_z if dof == "w" else f
        d1, d2 = self.linear_damping[i], self.quadratic_damping[i]
        a = abs(F)
        if a == 0.0:
            return 0.0
        if d2 > 0.0:
            speed = 2.0 * a / (d1 + math.sqrt(d1 * d1 + 4.0 * d2 * a))   # stable form of the root
        elif d1 > 0.0:
            speed = a / d1
        else:
            raise ValueError(f"no damping in {dof}: no steady state under a non-zero force")
        return math.copysign(speed, F)

    def damping_force(self, dof: str, speed: float) -> float:
        """(d_lin + d_quad |s|) s: the damping force [N] (or moment) at relative speed s (Eq. 9-11)."""
        if dof not in DOFS:
            raise ValueError(f"dof must be one of {', '.join(DOFS)}, got {dof!r}")
        i = DOFS.index(dof)
        s = float(speed)
        return (self.linear_damping[i] + self.quadratic_damping[i] * abs(s)) * s

    def time_constant(self, dof: str, speed: float = 0.0) -> float:
        """Local time constant M / (d_lin + 2 d_quad |s|) [s] of one DOF around speed s."""
        i = DOFS.index(dof)
        d = self.linear_damping[i] + 2.0 * self.quadratic_damping[i] * abs(float(speed))
        return math.inf if d <= 0.0 else self.mass_terms[i] / d


# ---------------------------------------------------------------------- verification

def _test_manoeuvre(t: float, x: np.ndarray) -> tuple[float, float, float, float]:
    """A demanding 60 s input: full surge, yaw moment reversing every 10 s, sway and heave steps."""
    k = int(math.floor(t / 10.0 + 1e-6))   # robust to t = 9.999999999 vs 10.0
    yaw = 40.0 if k % 2 == 0 else -40.0
    return (200.0, 60.0 if k % 3 == 0 else -30.0, 150.0 if k < 3 else -120.0, yaw)


def convergence_error(params: VehicleParams, dt: float = DEFAULT_DT, duration: float = 60.0,
                      current_ned: Sequence[float] = (0.1, 0.17320508, 0.0)) -> float:
    """Largest position difference [m] between runs at dt and dt/2 over a 60 s manoeuvre.

    The manoeuvre (:func:`_test_manoeuvre`) switches inputs at multiples of 10 s, which are
    step boundaries for both dt and dt/2, so the difference is the integrator's error only.
    """
    model = Girona500Model(params, current_ned)
    x0 = np.zeros(8)
    t1, X1 = model.simulate(x0, _test_manoeuvre, duration, dt)
    t2, X2 = model.simulate(x0, _test_manoeuvre, duration, dt / 2.0)
    X2c = X2[::2]
    if X2c.shape != X1.shape or not np.allclose(t2[::2], t1):
        raise RuntimeError("dt does not divide the duration")
    return float(np.max(np.linalg.norm(X1[:, :3] - X2c[:, :3], axis=1)))
