"""The one-DOF models simulated in the fit: the simulator's model (vehicle/model.py, article
Eq. 3-11) restricted to one DOF, with the thrusters' first-order lag and a constant current.

Per DOF (diagonal M and D, no Coriolis, as in the article and in the simulator)::

    m_a y' = f(t) + b + d_1 y_r + d_2 |y_r| y_r,     y_r = y - c(t),     m_a = m - X_udot (or I_z - N_rdot)

* ``y`` the velocity *over ground* (what the DVL measures in bottom lock; r from the AHRS),
  ``y_r`` the velocity through the water: the damping (Eq. 9-11) acts on it, the added mass
  on y' (vehicle/model.py);
* ``c(t)`` the body-frame component of a constant NED current (V_N, V_E) at the measured
  heading psi(t): u_c = V_N cos psi + V_E sin psi, v_c = -V_N sin psi + V_E cos psi, and 0 in
  heave and yaw (the current is horizontal and has no angular part);
* ``b = W - B`` in heave (the restoring term -g_3 of Eq. 8), 0 elsewhere;
* ``f(t)`` the DOF's wrench component (tau = T f, Eq. 5-6) of the recorded setpoints (zero-order
  hold) through a first-order lag t_th f' = f_cmd - f, integrated exactly over each step and
  held at its mean over the step (the simulator's plant does the same, see
  :func:`lagged_force`). The lag is linear and the same for every thruster, so it acts on the
  wrench as on the five forces.

Integration: RK4 with f and c held over each step, with forward sensitivities with respect to
(m_a, d_1, d_2, y_0, t_th, V_N, V_E), integrated with the same stages, so that they are the
exact derivatives of the discrete solution.

Nothing here imports rospy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...params import VehicleParams

__all__ = ["IdentificationError", "DofSpec", "DOFS", "DofRecord", "rigid_inertia", "restoring_force",
           "lagged_force", "current_projection", "simulate_dof", "simulate_with_sensitivities", "SENSITIVITIES"]

class IdentificationError(ValueError):
    """The data cannot identify what was asked (no excitation, missing DOF, bad arrays)."""


@dataclass(frozen=True)
class DofSpec:
    """One degree of freedom of Eq. 2: the wrench row, the measured velocity, Table 2 names."""

    key: str            # "X", "Y", "Z", "N"
    row: int            # row of T / index of the wrench
    velocity: str       # "u", "v", "w", "r"
    linear: str         # Table 2 names
    added: str
    quadratic: str
    label: str          # human name
    unit: str           # velocity unit
    threshold: float    # wrench change [N or N m] that counts as excitation


DOFS: dict[str, DofSpec] = {
    "X": DofSpec("X", 0, "u", "X_u", "X_udot", "X_uu", "surge", "m/s", 2.0),
    "Y": DofSpec("Y", 1, "v", "Y_v", "Y_vdot", "Y_vv", "sway", "m/s", 2.0),
    "Z": DofSpec("Z", 2, "w", "Z_w", "Z_wdot", "Z_ww", "heave", "m/s", 2.0),
    "N": DofSpec("N", 3, "r", "N_r", "N_rdot", "N_rr", "yaw", "rad/s", 0.5),
}

#: se/|value| above this marks a coefficient "poorly determined".
POOR_RELATIVE_SE = 0.25
# Setpoints older than SETPOINT_TIMEOUT (COLA2's 0.3 s) are treated as stopped thrusters,
# as the vehicle's controller does (vehicle/cola2.py).


def rigid_inertia(vehicle: VehicleParams, dof: str) -> float:
    """m (Table 1) for X, Y, Z; I_z for N."""
    return float(vehicle.inertia_z if dof == "N" else vehicle.mass)


def restoring_force(vehicle: VehicleParams, dof: str) -> float:
    """The constant term b of the 1-DOF model: -g_i of Eq. 8, i.e. W - B in heave, else 0."""
    return float(vehicle.weight - vehicle.buoyancy) if dof == "Z" else 0.0


@dataclass
class DofRecord:
    """One run's data for one DOF, ready to fit.

    ``t``/``y`` the measured velocity samples (strictly increasing times); ``h`` the
    integration step; ``force`` the commanded wrench component held over each step
    ``[t[0] + k h, t[0] + (k+1) h)``, ``k = 0 .. len(force) - 1`` (before the thruster lag);
    ``yaw`` the measured heading at each step's middle (for the current's projection; None:
    heading 0); ``excited``: the run's thrusters move this DOF (False: a horizontal DOF
    recorded only for the current it drifts with).
    """

    run: str
    dof: str
    t: np.ndarray
    y: np.ndarray
    h: float
    force: np.ndarray
    t_cmd: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tau_cmd: np.ndarray = field(default_factory=lambda: np.zeros(0))
    setpoint_cmd: np.ndarray | None = None   # setpoint of the DOF's (first) thruster per message
    yaw: np.ndarray | None = None
    excited: bool = True

    @property
    def grid(self) -> np.ndarray:
        return self.t[0] + self.h * np.arange(len(self.force) + 1)


#: the parameters whose sensitivities :func:`_rk4_sens` integrates, in its column order
SENSITIVITIES = ("m_a", "d1", "d2", "y0", "time_constant", "current_north", "current_east")


def lagged_force(command: np.ndarray, h: float, time_constant: float,
                 initial: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The mean force over each step of a first-order lag t_th f' = f_cmd - f of the held
    ``command`` (one value per step), and its derivative with respect to t_th.

    Exact for a command held over each step: f_{k+1} = c_k + (f_k - c_k) a, a = exp(-h / t_th),
    and the step's mean is c_k + (f_k - c_k) beta, beta = (t_th / h)(1 - a). The lag starts in
    equilibrium with the first command (``initial`` overrides). ``time_constant`` 0: no lag.
    """
    c = np.asarray(command, dtype=float)
    if len(c) == 0:
        return c.copy(), np.zeros(0)
    tc = float(time_constant)
    if not (math.isfinite(tc) and tc >= 0.0):
        raise ValueError(f"thruster time constant must be finite and >= 0, got {time_constant!r}")
    f0 = float(c[0]) if initial is None else float(initial)
    if tc <= 1e-9:
        # the limit t_th -> 0: no lag; d mean / d t_th = (f_k - c_k) / h ... with f_k = c_{k-1}
        prev = np.concatenate(([f0], c[:-1]))
        return c.copy(), (prev - c) / h
    a = math.exp(-h / tc)
    beta = tc / h * (1.0 - a)
    da = a * h / (tc * tc)
    dbeta = (1.0 - a) / h - tc / h * da
    from scipy.signal import lfilter    # here: importing scipy.signal costs ~1 s, paid only by a fit

    # f_{k+1} = a f_k + (1 - a) c_k with f_0 = f0: a first-order IIR filter of c
    zi = np.array([a * f0])
    f_next, _ = lfilter([1.0 - a], [1.0, -a], c, zi=zi)
    f = np.concatenate(([f0], f_next[:-1]))          # lag state at the start of each step
    e = f - c
    # d f_{k+1} / d t_th = a d f_k + da (f_k - c_k), d f_0 = 0
    df_next, _ = lfilter([1.0], [1.0, -a], da * e, zi=np.zeros(1))
    df = np.concatenate(([0.0], df_next[:-1]))
    return c + beta * e, dbeta * e + beta * df


def current_projection(dof: str, yaw: np.ndarray | None, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(p_N, p_E) per step: the body component of a NED current (V_N, V_E) along the DOF is
    p_N V_N + p_E V_E (yaw-only rotation R(psi)^T, as vehicle/model.py); zero in heave and yaw."""
    psi = np.zeros(n) if yaw is None else np.asarray(yaw, dtype=float)
    if dof == "X":
        return np.cos(psi), np.sin(psi)
    if dof == "Y":
        return -np.sin(psi), np.cos(psi)
    return np.zeros(n), np.zeros(n)


def _rk4(y0: float, force: list[float], cur: list[float], h: float, m: float, d1: float,
         d2: float) -> list[float]:
    """RK4 of m y' = F + d1 y_r + d2 |y_r| y_r, y_r = y - c, F and c held over each step."""
    im = 1.0 / m
    y = float(y0)
    ys = [y]
    hh = 0.5 * h
    h6 = h / 6.0
    for F, c in zip(force, cur):
        r = y - c
        k1 = (F + d1 * r + d2 * abs(r) * r) * im
        r = y + hh * k1 - c
        k2 = (F + d1 * r + d2 * abs(r) * r) * im
        r = y + hh * k2 - c
        k3 = (F + d1 * r + d2 * abs(r) * r) * im
        r = y + h * k3 - c
        k4 = (F + d1 * r + d2 * abs(r) * r) * im
        y += h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not math.isfinite(y) or abs(y) > 1e6:
            y = math.copysign(1e6, y) if math.isfinite(y) else 1e6
        ys.append(y)
    return ys


def _rk4_sens(y0: float, force: list[float], dforce: list[float], pn: list[float], pe: list[float],
              vn: float, ve: float, h: float, m: float, d1: float, d2: float
              ) -> tuple[list[float], list[tuple[float, ...]]]:
    """:func:`_rk4` with the sensitivities of y to :data:`SENSITIVITIES` (same stages).

    ``dforce`` d F / d t_th per step; ``pn``, ``pe`` the current's projection per step
    (c = pn V_N + pe V_E). Sensitivity equations, J = (d1 + 2 d2 |y_r|) / m::

        s_m' = J s_m - y'/m,  s_d1' = J s_d1 + y_r/m,  s_d2' = J s_d2 + |y_r| y_r/m,
        s_y0' = J s_y0,  s_t' = J s_t + (dF/dt_th)/m,  s_N' = J (s_N - p_N),  s_E' = J (s_E - p_E)
    """
    im = 1.0 / m
    y = float(y0)
    a0 = a1 = a2 = a4 = a5 = a6 = 0.0
    a3 = 1.0
    ys = [y]
    ss = [(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)]
    hh = 0.5 * h
    h6 = h / 6.0
    dd2 = 2.0 * d2
    for F, G, p, q in zip(force, dforce, pn, pe):
        c = p * vn + q * ve
        g = G * im
        # stage 1 (state y, a0..a6)
        r = y - c
        ar = abs(r)
        f1 = (F + d1 * r + d2 * ar * r) * im
        J = (d1 + dd2 * ar) * im
        m1 = J * a0 - f1 * im
        b1 = J * a1 + r * im
        c1 = J * a2 + ar * r * im
        z1 = J * a3
        t1 = J * a4 + g
        n1 = J * (a5 - p)
        e1 = J * (a6 - q)
        # stage 2
        r = y + hh * f1 - c
        ar = abs(r)
        f2 = (F + d1 * r + d2 * ar * r) * im
        J = (d1 + dd2 * ar) * im
        m2 = J * (a0 + hh * m1) - f2 * im
        b2 = J * (a1 + hh * b1) + r * im
        c2 = J * (a2 + hh * c1) + ar * r * im
        z2 = J * (a3 + hh * z1)
        t2 = J * (a4 + hh * t1) + g
        n2 = J * (a5 + hh * n1 - p)
        e2 = J * (a6 + hh * e1 - q)
        # stage 3
        r = y + hh * f2 - c
        ar = abs(r)
        f3 = (F + d1 * r + d2 * ar * r) * im
        J = (d1 + dd2 * ar) * im
        m3 = J * (a0 + hh * m2) - f3 * im
        b3 = J * (a1 + hh * b2) + r * im
        c3 = J * (a2 + hh * c2) + ar * r * im
        z3 = J * (a3 + hh * z2)
        t3 = J * (a4 + hh * t2) + g
        n3 = J * (a5 + hh * n2 - p)
        e3 = J * (a6 + hh * e2 - q)
        # stage 4
        r = y + h * f3 - c
        ar = abs(r)
        f4 = (F + d1 * r + d2 * ar * r) * im
        J = (d1 + dd2 * ar) * im
        m4 = J * (a0 + h * m3) - f4 * im
        b4 = J * (a1 + h * b3) + r * im
        c4 = J * (a2 + h * c3) + ar * r * im
        z4 = J * (a3 + h * z3)
        t4 = J * (a4 + h * t3) + g
        n4 = J * (a5 + h * n3 - p)
        e4 = J * (a6 + h * e3 - q)
        y += h6 * (f1 + 2.0 * (f2 + f3) + f4)
        a0 += h6 * (m1 + 2.0 * (m2 + m3) + m4)
        a1 += h6 * (b1 + 2.0 * (b2 + b3) + b4)
        a2 += h6 * (c1 + 2.0 * (c2 + c3) + c4)
        a3 += h6 * (z1 + 2.0 * (z2 + z3) + z4)
        a4 += h6 * (t1 + 2.0 * (t2 + t3) + t4)
        a5 += h6 * (n1 + 2.0 * (n2 + n3) + n4)
        a6 += h6 * (e1 + 2.0 * (e2 + e3) + e4)
        if not math.isfinite(y) or abs(y) > 1e6:
            y = math.copysign(1e6, y) if math.isfinite(y) else 1e6
        ys.append(y)
        ss.append((a0, a1, a2, a3, a4, a5, a6))
    return ys, ss


def simulate_dof(record: DofRecord, m_a: float, d1: float, d2: float, bias: float = 0.0,
                 y0: float | None = None, times: np.ndarray | None = None, time_constant: float = 0.0,
                 current: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Simulated velocity over ground of the 1-DOF model at ``times`` (default the record's
    samples); ``current`` the NED (V_N, V_E) [m/s], ``time_constant`` the thruster lag [s]."""
    y_start = float(record.y[0]) if y0 is None else float(y0)
    F, _ = lagged_force(record.force, record.h, time_constant)
    pn, pe = current_projection(record.dof, record.yaw, len(record.force))
    cur = pn * float(current[0]) + pe * float(current[1])
    ys = _rk4(y_start, (F + bias).tolist(), cur.tolist(), record.h, m_a, d1, d2)
    tt = record.t if times is None else np.asarray(times, dtype=float)
    return np.interp(tt, record.grid, np.asarray(ys))


def _rk4_stages(y0: float, force: list[float], cur: list[float], h: float, m: float, d1: float,
                d2: float) -> tuple[list[float], list[list[float]]]:
    """:func:`_rk4`, also returning the four stage values of y_r of every step (4 lists)."""
    im = 1.0 / m
    y = float(y0)
    ys = [y]
    s1: list[float] = []
    s2: list[float] = []
    s3: list[float] = []
    s4: list[float] = []
    hh = 0.5 * h
    h6 = h / 6.0
    # four lists of floats, not a list of tuples: floats are not tracked by the cyclic garbage
    # collector, whose passes over a growing list of tuples cost more than the loop itself
    for F, c in zip(force, cur):
        r1 = y - c
        k1 = (F + d1 * r1 + d2 * abs(r1) * r1) * im
        r2 = y + hh * k1 - c
        k2 = (F + d1 * r2 + d2 * abs(r2) * r2) * im
        r3 = y + hh * k2 - c
        k3 = (F + d1 * r3 + d2 * abs(r3) * r3) * im
        r4 = y + h * k3 - c
        k4 = (F + d1 * r4 + d2 * abs(r4) * r4) * im
        y += h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not math.isfinite(y) or abs(y) > 1e6:
            y = math.copysign(1e6, y) if math.isfinite(y) else 1e6
        ys.append(y)
        s1.append(r1)
        s2.append(r2)
        s3.append(r3)
        s4.append(r4)
    return ys, [s1, s2, s3, s4]


def _sensitivities(stages: np.ndarray, F: np.ndarray, dF: np.ndarray, pn: np.ndarray, pe: np.ndarray,
                   h: float, m: float, d1: float, d2: float) -> np.ndarray:
    """The sensitivities of :func:`_rk4_sens` from the stage values of y_r, vectorized.

    The sensitivity equations are linear, s' = J(t) s + b(t), with the same J for every
    parameter, so each RK4 step is affine, s_{k+1} = A_k s_k + B_k (A_k scalar, B_k one per
    parameter), with A_k, B_k computed for all steps at once from the stages. The recursion is
    solved in blocks with cumulative products (0 < A_k <= 1 for any step of a damped model at
    the integrator's step; a record where it is not falls back to a plain loop)."""
    n = len(F)
    R = stages                                                        # (n, 4)
    aR = np.abs(R)
    im = 1.0 / m
    Jst = (d1 + 2.0 * d2 * aR) * im
    hh = 0.5 * h
    c2, c3, c4 = Jst[:, 1] * hh, Jst[:, 2] * hh, Jst[:, 3] * h
    # each RK4 step: A = 1 + h/6 (a1 + 2 a2 + 2 a3 + a4), B = h/6 sum_i w_i b_i, where b_i is
    # the stage-i forcing of the sensitivity equation and w_i collects how stage i feeds the later ones
    a1 = Jst[:, 0]
    a2 = Jst[:, 1] * (1.0 + hh * a1)
    a3 = Jst[:, 2] * (1.0 + hh * a2)
    a4 = Jst[:, 3] * (1.0 + h * a3)
    A = 1.0 + h / 6.0 * (a1 + 2.0 * (a2 + a3) + a4)
    W = np.empty((n, 4))
    W[:, 0] = 1.0 + 2.0 * c2 + 2.0 * c3 * c2 + c4 * c3 * c2
    W[:, 1] = 2.0 + 2.0 * c3 + c4 * c3
    W[:, 2] = 2.0 + c4
    W[:, 3] = 1.0
    W *= h / 6.0
    WR = W * R
    B = np.empty((n, 7))
    B[:, 0] = -((W * F[:, None]).sum(axis=1) + d1 * WR.sum(axis=1) + d2 * (WR * aR).sum(axis=1)) * im * im
    B[:, 1] = WR.sum(axis=1) * im
    B[:, 2] = (WR * aR).sum(axis=1) * im
    B[:, 3] = 0.0
    B[:, 4] = dF * im * W.sum(axis=1)
    WJ = (W * Jst).sum(axis=1)
    B[:, 5] = -WJ * pn
    B[:, 6] = -WJ * pe
    S = np.empty((n + 1, 7))
    s = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    S[0] = s
    amin = float(A.min()) if n else 1.0
    if n and amin > 0.05 and float(A.max()) < 1.5:
        # blocks short enough that the cumulative product stays above 1e-100
        block = int(min(max(-100.0 / math.log10(min(amin, 0.999)), 16), 4096))
        for k0 in range(0, n, block):
            k1 = min(k0 + block, n)
            P = np.cumprod(A[k0:k1])
            blk = P[:, None] * (s[None, :] + np.cumsum(B[k0:k1] / P[:, None], axis=0))
            S[k0 + 1:k1 + 1] = blk
            s = blk[-1]
    else:
        Al, Bl = A.tolist(), B.tolist()
        cur = s.tolist()
        for k in range(n):
            a, bk = Al[k], Bl[k]
            cur = [a * v + w for v, w in zip(cur, bk)]
            S[k + 1] = cur
    return S


def simulate_with_sensitivities(record: DofRecord, m_a: float, d1: float, d2: float, bias: float,
                                y0: float, time_constant: float, current: tuple[float, float]
                                ) -> tuple[np.ndarray, np.ndarray]:
    """The simulated samples (n,) and their sensitivities (n, 7) to :data:`SENSITIVITIES`."""
    F, dF = lagged_force(record.force, record.h, time_constant)
    F = F + bias
    pn, pe = current_projection(record.dof, record.yaw, len(record.force))
    cur = pn * float(current[0]) + pe * float(current[1])
    ys, st = _rk4_stages(y0, F.tolist(), cur.tolist(), record.h, m_a, d1, d2)
    S = _sensitivities(np.array(st, dtype=float).T, F, dF, pn, pe, record.h, m_a, d1, d2)
    return _at_samples(record, np.asarray(ys), S)


def _at_samples(record: DofRecord, ys: np.ndarray, S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Grid values -> the record's sample times (linear interpolation; exact on the grid)."""
    g = record.grid
    if len(g) == len(record.t) and np.allclose(g, record.t, rtol=0.0, atol=1e-9):
        return ys, S
    idx = np.clip(np.searchsorted(g, record.t, side="right") - 1, 0, len(g) - 2)
    w = np.clip((record.t - g[idx]) / (g[idx + 1] - g[idx]), 0.0, 1.0)
    y = ys[idx] * (1.0 - w) + ys[idx + 1] * w
    J = S[idx] * (1.0 - w)[:, None] + S[idx + 1] * w[:, None]
    return y, J
