"""Parameter estimation of the 12 hydrodynamic coefficients (article Section 2.3, Eq. 12).

Each identification run (one bag) excites one or two degrees of freedom; which ones is
found from the thrusters that act (surge pair common mode -> X, surge pair differential ->
N, heave pair -> Z, sway thruster -> Y): the body wrench tau = T f (Eq. 5-6) of every
recorded setpoint message is computed through COLA2's thruster polynomials, and a DOF
whose wrench component changes during the run is *excited*.

Per DOF the decoupled 1-DOF model of Eq. 3-4 and 9-11 (diagonal M and D, no Coriolis),

    m_a * y' = tau(t) + b + d_1 y + d_2 |y| y,        m_a = m - X_udot (or I_z - N_rdot),

with ``b = W - B`` in heave (the restoring term -g_3 of Eq. 8) and 0 elsewhere, is
simulated from the recorded setpoints (zero-order hold, RK4 with forward sensitivities)
and fitted to the measured velocity (u, v, w from the DVL, r from the AHRS) by bounded
nonlinear least squares (Eq. 12, ``scipy.optimize.least_squares``, method ``"trf"``). The
parameters are the apparent mass m_a, the damping d_1, d_2 (Table 2: X_u, X_|u|u, ...) and
one free initial velocity per run, so that the noise of the first sample does not leak into
the coefficients. Runs that excite the same DOF are fitted together.

Standard errors come from the Jacobian at the solution: the larger of the classical
sigma^2 (J^T J)^-1 and a Newey-West (Bartlett kernel) sandwich that accounts for residual
autocorrelation. A coefficient whose standard error is large beside its value (or that sits
on a bound) is reported as *poorly determined* rather than with false precision.

Nothing here imports rospy.
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
from scipy.optimize import least_squares

from ..records import json_safe
from ..vehicle.cola2 import SETPOINT_TIMEOUT
from ..params import CONFIG_DIR, HydroCoefficients, VehicleParams, load_coefficients, load_vehicle

__all__ = [
    "DOFS",
    "DofSpec",
    "DofRecord",
    "DofEstimate",
    "IdentificationResult",
    "IdentificationError",
    "excited_dofs",
    "records_from_arrays",
    "simulate_dof",
    "fit_dof",
    "identify_records",
    "identify_bags",
    "damping_curve_error",
    "coefficients_yaml",
    "write_outputs",
    "benchmarks",
]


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


# --------------------------------------------------------------------------- data

@dataclass
class DofRecord:
    """One run's data for one DOF, ready to fit.

    ``t``/``y`` the measured velocity samples (strictly increasing times); ``h`` the
    integration step; ``force`` the wrench component tau_i held over each step
    ``[t[0] + k h, t[0] + (k+1) h)``, ``k = 0 .. len(force) - 1``.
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

    @property
    def grid(self) -> np.ndarray:
        return self.t[0] + self.h * np.arange(len(self.force) + 1)


def excited_dofs(wrench: np.ndarray) -> list[str]:
    """DOFs whose commanded wrench component changes during a run (``wrench``: (n, 4)).

    A constant component (zero, or a constant hover thrust) carries no dynamic information
    and does not count.
    """
    w = np.asarray(wrench, dtype=float)
    if w.ndim != 2 or w.shape[1] != 4 or len(w) == 0:
        return []
    out = []
    for key, spec in DOFS.items():
        col = w[:, spec.row]
        if float(np.ptp(col)) >= spec.threshold:
            out.append(key)
    return out


def _hold(t_cmd: np.ndarray, tau: np.ndarray, times: np.ndarray, timeout: float) -> np.ndarray:
    """Zero-order hold of (t_cmd, tau) sampled at ``times`` (0 before the first / after timeout)."""
    idx = np.searchsorted(t_cmd, times, side="right") - 1
    valid = idx >= 0
    out = np.zeros(len(times))
    ii = np.clip(idx, 0, max(len(t_cmd) - 1, 0))
    if len(t_cmd):
        fresh = valid & ((times - t_cmd[ii]) <= timeout)
        out[fresh] = tau[ii[fresh]]
    return out


def records_from_arrays(run: str, t_nav: np.ndarray, velocities: Mapping[str, np.ndarray],
                        t_cmd: np.ndarray, wrench: np.ndarray, dofs: Iterable[str] | None = None,
                        h: float | None = None, timeout: float = SETPOINT_TIMEOUT,
                        setpoints: np.ndarray | None = None, T: np.ndarray | None = None) -> list[DofRecord]:
    """Build the :class:`DofRecord` of each excited DOF of one run.

    ``velocities`` maps ``"u", "v", "w", "r"`` to arrays aligned with ``t_nav``; ``wrench`` is
    (len(t_cmd), 4), tau = T f of each setpoint message. Non-finite samples are dropped.
    """
    t_nav = np.asarray(t_nav, dtype=float)
    t_cmd = np.asarray(t_cmd, dtype=float)
    wrench = np.asarray(wrench, dtype=float)
    if wrench.shape != (len(t_cmd), 4):
        raise IdentificationError(f"{run}: wrench must be ({len(t_cmd)}, 4), got {wrench.shape}")
    sp = None if setpoints is None else np.asarray(setpoints, dtype=float).reshape(len(t_cmd), -1)
    if len(t_cmd) and np.any(np.diff(t_cmd) < 0):
        order = np.argsort(t_cmd, kind="stable")
        t_cmd, wrench = t_cmd[order], wrench[order]
        sp = None if sp is None else sp[order]
    keys = list(dofs) if dofs is not None else excited_dofs(wrench)
    out: list[DofRecord] = []
    for key in keys:
        spec = DOFS[key]
        y = np.asarray(velocities.get(spec.velocity, np.full(len(t_nav), np.nan)), dtype=float)
        ok = np.isfinite(t_nav) & np.isfinite(y)
        t, yy = t_nav[ok], y[ok]
        if len(t) > 1:
            order = np.argsort(t, kind="stable")
            t, yy = t[order], yy[order]
            keep = np.concatenate(([True], np.diff(t) > 1e-9))
            t, yy = t[keep], yy[keep]
        if len(t) < 20:
            raise IdentificationError(f"{run}: too few {spec.velocity} samples ({len(t)}) to identify "
                                      f"{spec.label}")
        step = float(h) if h is not None else float(min(0.05, np.median(np.diff(t))))
        n = int(math.ceil((t[-1] - t[0]) / step - 1e-9))
        mids = t[0] + step * (np.arange(n) + 0.5)
        force = _hold(t_cmd, wrench[:, spec.row], mids, timeout)
        spc = None
        if sp is not None and T is not None:
            cols = np.flatnonzero(np.abs(np.asarray(T)[spec.row]) > 0)
            if len(cols):
                spc = sp[:, cols[0]]
        out.append(DofRecord(run, key, t, yy, step, force, t_cmd, wrench[:, spec.row], spc))
    return out


# --------------------------------------------------------------------------- model

def _rk4(y0: float, force: Sequence[float], h: float, m: float, d1: float, d2: float,
         sens: bool) -> tuple[list[float], list[tuple[float, float, float, float]] | None]:
    """RK4 of m y' = F + d1 y + d2 |y| y over the held forces, with forward sensitivities.

    Sensitivities w.r.t. (m, d1, d2, y0) are integrated with the same RK4 stages (so they
    are the exact derivatives of the discrete solution).
    """
    im = 1.0 / m
    y = float(y0)
    ys = [y]
    if not sens:
        hh = 0.5 * h
        for F in force:
            k1 = (F + d1 * y + d2 * abs(y) * y) * im
            a = y + hh * k1
            k2 = (F + d1 * a + d2 * abs(a) * a) * im
            a = y + hh * k2
            k3 = (F + d1 * a + d2 * abs(a) * a) * im
            a = y + h * k3
            k4 = (F + d1 * a + d2 * abs(a) * a) * im
            y += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
            ys.append(y)
        return ys, None
    sm = s1 = s2 = 0.0
    s0 = 1.0
    ss = [(sm, s1, s2, s0)]
    hh = 0.5 * h
    h6 = h / 6.0

    def rhs(F: float, y: float, sm: float, s1: float, s2: float, s0: float):
        ay = abs(y)
        f = (F + d1 * y + d2 * ay * y) * im
        J = (d1 + 2.0 * d2 * ay) * im
        return f, J * sm - f * im, J * s1 + y * im, J * s2 + ay * y * im, J * s0

    for F in force:
        a = rhs(F, y, sm, s1, s2, s0)
        b = rhs(F, y + hh * a[0], sm + hh * a[1], s1 + hh * a[2], s2 + hh * a[3], s0 + hh * a[4])
        c = rhs(F, y + hh * b[0], sm + hh * b[1], s1 + hh * b[2], s2 + hh * b[3], s0 + hh * b[4])
        d = rhs(F, y + h * c[0], sm + h * c[1], s1 + h * c[2], s2 + h * c[3], s0 + h * c[4])
        y += h6 * (a[0] + 2.0 * b[0] + 2.0 * c[0] + d[0])
        sm += h6 * (a[1] + 2.0 * b[1] + 2.0 * c[1] + d[1])
        s1 += h6 * (a[2] + 2.0 * b[2] + 2.0 * c[2] + d[2])
        s2 += h6 * (a[3] + 2.0 * b[3] + 2.0 * c[3] + d[3])
        s0 += h6 * (a[4] + 2.0 * b[4] + 2.0 * c[4] + d[4])
        if not math.isfinite(y) or abs(y) > 1e6:
            y = math.copysign(1e6, y) if math.isfinite(y) else 1e6
        ys.append(y)
        ss.append((sm, s1, s2, s0))
    return ys, ss


def simulate_dof(record: DofRecord, m_a: float, d1: float, d2: float, bias: float = 0.0,
                 y0: float | None = None, times: np.ndarray | None = None) -> np.ndarray:
    """Simulated velocity of the 1-DOF model at ``times`` (default the record's samples)."""
    y_start = float(record.y[0]) if y0 is None else float(y0)
    forces = (record.force + bias).tolist()
    ys, _ = _rk4(y_start, forces, record.h, m_a, d1, d2, sens=False)
    tt = record.t if times is None else np.asarray(times, dtype=float)
    return np.interp(tt, record.grid, np.asarray(ys))


def _sim_sens(record: DofRecord, theta: tuple[float, float, float], bias: float,
              y0: float) -> tuple[np.ndarray, np.ndarray]:
    ys, ss = _rk4(y0, (record.force + bias).tolist(), record.h, *theta, sens=True)
    g = record.grid
    y = np.interp(record.t, g, np.asarray(ys))
    S = np.asarray(ss)
    J = np.column_stack([np.interp(record.t, g, S[:, k]) for k in range(4)])
    return y, J


# --------------------------------------------------------------------------- fit

@dataclass(frozen=True)
class DofEstimate:
    """The result of one DOF's fit."""

    dof: str
    runs: tuple[str, ...]
    coefficients: dict[str, float]       # Table 2 names -> value
    standard_errors: dict[str, float]
    mass: float                          # m_a = m - X_udot [kg or kg m^2]
    initial: dict[str, float]            # run -> fitted initial velocity
    fit_percent: dict[str, float]        # run -> NRMSE fit %
    residual_sigma: float
    samples: int
    at_bound: tuple[str, ...]
    poorly_determined: tuple[str, ...]
    speed_range: tuple[float, float]     # min, max |velocity| reached
    cost: float
    nfev: int
    correlation: list[list[float]]


def nrmse_fit(measured: np.ndarray, simulated: np.ndarray) -> float:
    """MATLAB-style NRMSE fit [%]: 100 (1 - ||y - y_sim|| / ||y - mean(y)||)."""
    y = np.asarray(measured, dtype=float)
    den = float(np.linalg.norm(y - y.mean()))
    if den == 0.0:
        return float("nan")
    return 100.0 * (1.0 - float(np.linalg.norm(y - np.asarray(simulated))) / den)


def _hac_meat(G_blocks: list[np.ndarray], lag: int) -> np.ndarray:
    """Newey-West sum of score autocovariances (Bartlett weights), per record block."""
    p = G_blocks[0].shape[1]
    S = np.zeros((p, p))
    for G in G_blocks:
        S += G.T @ G
        for l in range(1, min(lag, len(G) - 1) + 1):
            w = 1.0 - l / (lag + 1.0)
            C = G[l:].T @ G[:-l]
            S += w * (C + C.T)
    return S


def fit_dof(records: Sequence[DofRecord], rigid: float, bias: float = 0.0,
            x0: tuple[float, float, float] | None = None) -> DofEstimate:
    """Fit (m_a, d1, d2) and one initial velocity per record by Eq. 12 (bounded TRF).

    Bounds: rigid <= m_a <= 20 rigid (added mass <= 0), d1, d2 <= 0.
    """
    if not records:
        raise IdentificationError("no data to fit")
    dof = records[0].dof
    spec = DOFS[dof]
    nrec = len(records)
    n = sum(len(r.t) for r in records)
    if n <= 3 + nrec:
        raise IdentificationError(f"{spec.label}: too few samples ({n})")

    # Start: a plausible apparent mass and damping from the steady speeds reached.
    vmax = max(float(np.max(np.abs(r.y))) for r in records)
    fmax = max(float(np.max(np.abs(r.force + bias))) if len(r.force) else 0.0 for r in records)
    if x0 is None:
        vref = max(vmax, 1e-3)
        d2_0 = -0.8 * fmax / vref ** 2 if fmax > 0 else -10.0
        d1_0 = -0.2 * fmax / vref if fmax > 0 else -1.0
        x0 = (2.0 * rigid, d1_0, d2_0)
    m_hi = 20.0 * rigid
    lo = np.array([rigid, -1e5, -1e5] + [-10.0] * nrec)
    hi = np.array([m_hi, 0.0, 0.0] + [10.0] * nrec)
    start = np.array([min(max(x0[0], rigid * 1.001), m_hi * 0.999),
                      min(x0[1], -1e-6), min(x0[2], -1e-6)] + [float(r.y[0]) for r in records])
    start = np.clip(start, lo + 1e-9 * (hi - lo), hi - 1e-9 * (hi - lo))

    cache: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def evaluate(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            res, jac = [], []
            for k, rec in enumerate(records):
                y, J = _sim_sens(rec, (x[0], x[1], x[2]), bias, x[3 + k])
                res.append(y - rec.y)
                Jf = np.zeros((len(rec.t), 3 + nrec))
                Jf[:, :3] = J[:, :3]
                Jf[:, 3 + k] = J[:, 3]
                jac.append(Jf)
            cache[key] = (np.concatenate(res), np.vstack(jac))
        return cache[key]

    sol = least_squares(lambda x: evaluate(x)[0], start, jac=lambda x: evaluate(x)[1],
                        bounds=(lo, hi), method="trf", x_scale="jac", xtol=1e-12, ftol=1e-12,
                        gtol=1e-12, max_nfev=200)
    x = sol.x
    r, J = evaluate(x)
    p = len(x)
    dof_res = max(n - p, 1)
    sigma2 = float(r @ r) / dof_res
    JtJ = J.T @ J
    try:
        inv = np.linalg.inv(JtJ)
    except np.linalg.LinAlgError:
        inv = np.linalg.pinv(JtJ)
    cov_iid = sigma2 * inv
    # Newey-West sandwich over each record's scores g_t = J_t r_t.
    offs = np.cumsum([0] + [len(rr.t) for rr in records])
    blocks = [J[offs[k]:offs[k + 1]] * r[offs[k]:offs[k + 1], None] for k in range(nrec)]
    lag = int(math.ceil(4.0 * (n / 100.0) ** (2.0 / 9.0)))
    cov_hac = inv @ _hac_meat(blocks, lag) @ inv * (n / dof_res)
    var = np.maximum(np.diag(cov_iid), np.diag(cov_hac))
    se = np.sqrt(np.maximum(var, 0.0))
    dsd = np.sqrt(np.maximum(np.diag(cov_iid), 1e-300))
    corr = (cov_iid / np.outer(dsd, dsd))[:3, :3]

    m_a, d1, d2 = float(x[0]), float(x[1]), float(x[2])
    coeffs = {spec.added: rigid - m_a, spec.linear: d1, spec.quadratic: d2}
    ses = {spec.added: float(se[0]), spec.linear: float(se[1]), spec.quadratic: float(se[2])}
    tol = 1e-6
    at_bound = []
    if abs(m_a - rigid) <= tol * rigid + 1e-9 or abs(m_a - m_hi) <= tol * m_hi:
        at_bound.append(spec.added)
    if d1 >= -1e-6:
        at_bound.append(spec.linear)
    if d2 >= -1e-6:
        at_bound.append(spec.quadratic)
    poor = tuple(k for k in (spec.linear, spec.added, spec.quadratic)
                 if k in at_bound or ses[k] > POOR_RELATIVE_SE * max(abs(coeffs[k]), 1e-12))
    fits, init = {}, {}
    for k, rec in enumerate(records):
        ysim = r[offs[k]:offs[k + 1]] + rec.y
        fits[rec.run] = nrmse_fit(rec.y, ysim)
        init[rec.run] = float(x[3 + k])
    speeds = np.concatenate([np.abs(rec.y) for rec in records])
    return DofEstimate(dof, tuple(rec.run for rec in records), coeffs, ses, m_a, init, fits,
                       math.sqrt(sigma2), n, tuple(at_bound), poor,
                       (float(np.percentile(speeds, 1)), float(np.percentile(speeds, 99))),
                       float(sol.cost), int(sol.nfev), corr.tolist())


def damping_curve_error(estimated: Mapping[str, float], truth: Mapping[str, float], dof: str,
                        speed_range: tuple[float, float], points: int = 200) -> float:
    """RMS relative error of the damping force -(d1 y + d2 |y| y) over |y| in ``speed_range``.

    (SPEC 8: each DOF's linear + quadratic damping curve within 3 % RMS.)
    """
    spec = DOFS[dof]
    lo, hi = speed_range
    y = np.linspace(max(lo, 0.0), max(hi, lo + 1e-6), points)
    fe = estimated[spec.linear] * y + estimated[spec.quadratic] * y * y
    ft = truth[spec.linear] * y + truth[spec.quadratic] * y * y
    den = float(np.sqrt(np.mean(ft ** 2)))
    return float(np.sqrt(np.mean((fe - ft) ** 2)) / den) if den > 0 else float("nan")


# --------------------------------------------------------------------------- runs -> result

@dataclass
class IdentificationResult:
    """All DOFs' estimates, the records they came from, and what could not be identified."""

    estimates: dict[str, DofEstimate]
    records: list[DofRecord]
    missing: dict[str, str]                 # dof -> reason
    runs: dict[str, list[str]]              # run -> excited DOFs
    elapsed: float = 0.0
    notes: list[str] = field(default_factory=list)   # per-bag messages (no excitation, ...)

    def coefficients(self) -> dict[str, float | None]:
        out: dict[str, float | None] = {k: None for k in HydroCoefficients.keys()}
        for est in self.estimates.values():
            out.update(est.coefficients)
        return out

    def standard_errors(self) -> dict[str, float | None]:
        out: dict[str, float | None] = {k: None for k in HydroCoefficients.keys()}
        for est in self.estimates.values():
            out.update(est.standard_errors)
        return out

    def missing_coefficients(self) -> list[str]:
        return [k for k, v in self.coefficients().items() if v is None]

    def poorly_determined(self) -> list[str]:
        return [k for est in self.estimates.values() for k in est.poorly_determined]


def identify_records(records: Sequence[DofRecord], vehicle: VehicleParams,
                     runs: Mapping[str, list[str]] | None = None) -> IdentificationResult:
    """Fit every DOF present in ``records`` (records of one DOF from several runs together)."""
    t0 = time.perf_counter()
    by_dof: dict[str, list[DofRecord]] = {}
    for rec in records:
        by_dof.setdefault(rec.dof, []).append(rec)
    estimates: dict[str, DofEstimate] = {}
    missing: dict[str, str] = {}
    for key, spec in DOFS.items():
        recs = by_dof.get(key)
        if not recs:
            missing[key] = f"{spec.label} ({key}) not excited in any run: no thruster moved it"
            continue
        estimates[key] = fit_dof(recs, rigid_inertia(vehicle, key), restoring_force(vehicle, key))
    return IdentificationResult(estimates, list(records), missing,
                                dict(runs or {}), time.perf_counter() - t0)


def _trial_arrays(trial: Any) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """(t_nav, velocities, t_cmd, setpoints (n, 5)) from a ``bags.read_trial`` TrialData."""
    nav = getattr(trial, "navigation", None)
    sp = getattr(trial, "setpoints", None)
    if nav is None or sp is None:
        raise IdentificationError("bag has no navigation or no thruster setpoints")

    def get(obj: Any, name: str) -> Any:
        if isinstance(obj, Mapping):
            return obj.get(name)
        return getattr(obj, name, None)

    def times(obj: Any) -> np.ndarray:
        st = get(obj, "stamp")
        t = get(obj, "t")
        a = np.asarray(st if st is not None and len(st) else t, dtype=float)
        return a

    t_nav = times(nav)
    vel = {k: np.asarray(get(nav, k), dtype=float) for k in ("u", "v", "w", "r") if get(nav, k) is not None}
    t_cmd = times(sp)
    values = get(sp, "values")
    if values is None:
        values = get(sp, "setpoints")
    values = np.asarray(values, dtype=float).reshape(len(t_cmd), -1) if len(t_cmd) else np.zeros((0, 5))
    return t_nav, vel, t_cmd, values


def load_bag_records(path: str | Path, vehicle: VehicleParams, thrusters: Any = None
                     ) -> tuple[list[DofRecord], list[str], str]:
    """Read one identification bag: its excited DOFs and their records."""
    from .bags import read_trial
    from ..vehicle.thrusters import ThrusterModel

    tm = thrusters if thrusters is not None else ThrusterModel(vehicle.thrusters)
    trial = read_trial(str(path), progress=False)
    t_nav, vel, t_cmd, values = _trial_arrays(trial)
    name = Path(path).stem
    if len(t_cmd) == 0:
        return [], [], f"{name}: no thruster setpoints recorded"
    if values.shape[1] != tm.T.shape[1]:
        raise IdentificationError(f"{name}: setpoints have {values.shape[1]} values, "
                                  f"the vehicle has {tm.T.shape[1]} thrusters")
    good = np.all(np.isfinite(values), axis=1)
    t_cmd, values = t_cmd[good], values[good]
    wrench = tm.setpoint_to_force(values) @ tm.T.T
    dofs = excited_dofs(wrench)
    if not dofs:
        return [], [], (f"{name}: no usable excitation (the thruster setpoints never change the "
                        f"wrench by more than the threshold)")
    recs = records_from_arrays(name, t_nav, vel, t_cmd, wrench, dofs, setpoints=values, T=tm.T)
    return recs, dofs, ""


def identify_bags(paths: Sequence[str | Path], vehicle: VehicleParams | None = None) -> IdentificationResult:
    """Identify from bags (one run each); raises IdentificationError if nothing is identifiable."""
    veh = vehicle if vehicle is not None else load_vehicle()
    from ..vehicle.thrusters import ThrusterModel

    tm = ThrusterModel(veh.thrusters)
    t0 = time.perf_counter()
    records: list[DofRecord] = []
    runs: dict[str, list[str]] = {}
    notes: list[str] = []
    for p in paths:
        recs, dofs, note = load_bag_records(p, veh, tm)
        runs[Path(p).stem] = dofs
        records.extend(recs)
        if note:
            notes.append(note)
    if not records:
        raise IdentificationError("nothing identifiable: " + "; ".join(notes or ["no data"]) +
                                  "; surge (X), sway (Y), heave (Z) and yaw (N) could not be identified")
    res = identify_records(records, veh, runs)
    res.notes = notes
    res.elapsed = time.perf_counter() - t0
    return res


def records_from_samples(run: str, nav: Sequence[Any], commands: Sequence[Any], thrusters: Any,
                         dofs: Iterable[str] | None = None) -> list[DofRecord]:
    """Records of one run from ``samples.NavSample`` and ``samples.Command`` lists (in memory)."""
    t_nav = np.array([s.stamp for s in nav], dtype=float)
    vel = {k: np.array([getattr(s, k) for s in nav], dtype=float) for k in ("u", "v", "w", "r")}
    t_cmd = np.array([c.stamp for c in commands], dtype=float)
    values = np.array([c.setpoints for c in commands], dtype=float).reshape(len(t_cmd), -1)
    wrench = thrusters.setpoint_to_force(values) @ thrusters.T.T if len(t_cmd) else np.zeros((0, 4))
    return records_from_arrays(run, t_nav, vel, t_cmd, wrench, dofs, setpoints=values, T=thrusters.T)


# --------------------------------------------------------------------------- outputs

def reference_sets() -> dict[str, dict[str, float]]:
    """Table 2's two columns, from ``config/coefficients_{previous,current}.yaml``."""
    return {"previous": load_coefficients(CONFIG_DIR / "coefficients_previous.yaml").as_dict(),
            "current": load_coefficients(CONFIG_DIR / "coefficients_current.yaml").as_dict()}


def _truth_from_manifest(paths: Sequence[str | Path]) -> dict[str, float] | None:
    """The truth coefficients of ``g500 ident-data`` bags (manifest.json beside them), if any."""
    for p in paths:
        m = Path(p).parent / "manifest.json"
        if m.is_file():
            try:
                data = json.loads(m.read_text(encoding="utf-8"))
                c = data.get("coefficients")
                if isinstance(c, dict) and set(HydroCoefficients.keys()) <= set(c):
                    return {k: float(c[k]) for k in HydroCoefficients.keys()}
            except (OSError, ValueError, TypeError):
                return None
    return None


def summary(result: IdentificationResult, truth: Mapping[str, float] | None = None) -> dict[str, Any]:
    """The ``--json`` object: coefficients (12 keys, null if not identified), standard errors,
    fit % per DOF and run, Table 2 columns, flags, and (with ``truth``) the errors."""
    ref = reference_sets()
    coeffs = result.coefficients()
    ses = result.standard_errors()
    fit = {f"{DOFS[d].label}/{run}": v for d, est in result.estimates.items() for run, v in est.fit_percent.items()}
    rel = {k: (ses[k] / abs(v) if v not in (None, 0.0) and ses[k] is not None else None) for k, v in coeffs.items()}
    out: dict[str, Any] = {
        "coefficients": coeffs,
        "standard_errors": ses,
        "relative_standard_errors": rel,
        "fit": fit,
        "poorly_determined": result.poorly_determined(),
        "at_bound": [k for est in result.estimates.values() for k in est.at_bound],
        "missing": result.missing_coefficients(),
        "not_identified": {DOFS[d].label: why for d, why in result.missing.items()},
        "runs": result.runs,
        "notes": list(result.notes),
        "table2": ref,
        "dofs": {DOFS[d].label: {"runs": list(est.runs), "samples": est.samples,
                                 "residual_sigma": est.residual_sigma, "apparent_inertia": est.mass,
                                 "speed_range": list(est.speed_range), "initial_velocity": est.initial,
                                 "correlation": est.correlation, "evaluations": est.nfev}
                 for d, est in result.estimates.items()},
        "elapsed": result.elapsed,
    }
    if truth is not None:
        out["truth"] = dict(truth)
        out["relative_error"] = {k: ((coeffs[k] - truth[k]) / abs(truth[k]) if coeffs[k] is not None
                                     and truth[k] != 0.0 else None) for k in coeffs}
        out["damping_curve_error"] = {DOFS[d].label: damping_curve_error(coeffs, truth, d, est.speed_range)
                                      for d, est in result.estimates.items()}
    return out


def format_table(result: IdentificationResult, truth: Mapping[str, float] | None = None) -> str:
    """The coefficient table beside Table 2's two columns (text)."""
    ref = reference_sets()
    coeffs, ses = result.coefficients(), result.standard_errors()
    poor = set(result.poorly_determined())
    hdr = f"{'coeff':8s} {'previous':>10s} {'current':>10s} {'estimated':>11s} {'std.err':>9s} {'se/|x|':>7s}"
    if truth is not None:
        hdr += f" {'truth':>10s} {'error':>8s}"
    lines = [hdr, "-" * len(hdr)]
    for k in HydroCoefficients.keys():
        c, s = coeffs[k], ses[k]
        if c is None:
            row = f"{k:8s} {ref['previous'][k]:10.3f} {ref['current'][k]:10.3f} {'--':>11s} {'--':>9s} {'':>7s}"
        else:
            rel = f"{100 * s / abs(c):6.1f}%" if c != 0 else "   inf"
            row = f"{k:8s} {ref['previous'][k]:10.3f} {ref['current'][k]:10.3f} {c:11.3f} {s:9.3f} {rel:>7s}"
        if truth is not None:
            err = (f"{100 * (c - truth[k]) / abs(truth[k]):+7.2f}%" if c is not None and truth[k] != 0
                   else f"{(c - truth[k]) if c is not None else float('nan'):+8.3f}")
            row += f" {truth[k]:10.3f} {err:>8s}"
        if k in poor:
            row += "  poorly determined"
        if c is None:
            row += "  NOT IDENTIFIED"
        lines.append(row)
    lines.append("")
    for d, est in result.estimates.items():
        fits = ", ".join(f"{run} {v:.1f} %" for run, v in est.fit_percent.items())
        lines.append(f"{DOFS[d].label:5s} fit (NRMSE): {fits}; residual sigma {est.residual_sigma:.4g} "
                     f"{DOFS[d].unit}; speeds {est.speed_range[0]:.3f}-{est.speed_range[1]:.3f} {DOFS[d].unit}")
    for d, why in result.missing.items():
        lines.append(f"{DOFS[d].label:5s} NOT IDENTIFIED: {why}; missing "
                     f"{DOFS[d].linear}, {DOFS[d].added}, {DOFS[d].quadratic}")
    for note in result.notes:
        lines.append(f"note: {note}")
    return "\n".join(lines)


def coefficients_yaml(result: IdentificationResult, prior: Mapping[str, float] | None = None,
                      name: str = "estimated") -> str:
    """A coefficients YAML of the same shape as ``config/coefficients_current.yaml``
    (``name``, ``coefficients``), plus ``standard_errors``. Coefficients not identified take
    the ``prior`` value (default current work) and are listed under ``not_identified``;
    ``params.load_coefficients`` loads the file."""
    import yaml

    prior = dict(prior) if prior is not None else reference_sets()["current"]
    coeffs, ses = result.coefficients(), result.standard_errors()
    table = {k: float(coeffs[k]) if coeffs[k] is not None else float(prior[k]) for k in HydroCoefficients.keys()}
    data: dict[str, Any] = {"name": name, "coefficients": table,
                            "standard_errors": {k: float(v) for k, v in ses.items() if v is not None}}
    missing = result.missing_coefficients()
    if missing:
        data["not_identified"] = missing
    poor = result.poorly_determined()
    if poor:
        data["poorly_determined"] = poor
    head = ("# Hydrodynamic coefficients estimated by `g500 identify` (Eq. 12, bounded NLS).\n"
            "# Units as config/coefficients_current.yaml. standard_errors: 1 sigma.\n")
    if missing:
        head += "# not_identified: no run excited these DOFs; the values are the prior (current work).\n"
    return head + yaml.safe_dump(data, sort_keys=False)


def _segments(t: np.ndarray, vals: np.ndarray) -> list[tuple[float, float, float]]:
    """Runs of equal consecutive values: (t_start, t_end, value)."""
    if len(t) == 0:
        return []
    out = []
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or abs(vals[i] - vals[start]) > 1e-9:
            end = t[i] if i < len(t) else t[-1]
            out.append((float(t[start]), float(end), float(vals[start])))
            start = i
    return out


def _window(rec: DofRecord, pick: str, rank: int = 0) -> tuple[float, float, float] | None:
    """A plotting window around the ``rank``-th strongest positive/negative constant segment
    (plus the zero-thrust coast that follows)."""
    segs = _segments(rec.t_cmd, rec.tau_cmd)
    cand = [s for s in segs if (s[2] > 0 if pick == "pos" else s[2] < 0)]
    levels = sorted({round(abs(s[2]), 6) for s in cand}, reverse=True)
    if rank >= len(levels):
        return None
    lvl = levels[rank]
    for i, s in enumerate(segs):
        if s in cand and round(abs(s[2]), 6) == lvl:
            end = s[1]
            if i + 1 < len(segs) and abs(segs[i + 1][2] - (segs[i - 1][2] if i else 0.0)) < 1e-9:
                end = segs[i + 1][1]
            sp = s[2]
            if rec.setpoint_cmd is not None:
                j = int(np.searchsorted(rec.t_cmd, s[0], side="left"))
                sp = float(rec.setpoint_cmd[min(j, len(rec.t_cmd) - 1)])
            return (s[0] - 3.0, end, sp)
    return None


def _model_sets(result: IdentificationResult) -> dict[str, dict[str, float]]:
    ref = reference_sets()
    est = {k: (v if v is not None else ref["current"][k]) for k, v in result.coefficients().items()}
    return {"previous work": ref["previous"], "current work": ref["current"], "estimated": est}


def _sim_with(rec: DofRecord, coeffs: Mapping[str, float], vehicle: VehicleParams, y0: float) -> np.ndarray:
    spec = DOFS[rec.dof]
    return simulate_dof(rec, rigid_inertia(vehicle, rec.dof) - coeffs[spec.added], coeffs[spec.linear],
                        coeffs[spec.quadratic], restoring_force(vehicle, rec.dof), y0)


_STYLES = {"previous work": dict(color="tab:red", ls="--", lw=1.2),
           "current work": dict(color="tab:green", ls="-.", lw=1.2),
           "estimated": dict(color="tab:blue", ls="-", lw=1.4)}


def write_figures(result: IdentificationResult, out: str | Path, vehicle: VehicleParams) -> list[str]:
    """Validation figures (Figs. 4-6): measured vs simulated with previous-work, current-work
    and estimated coefficients. Returns the files written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir = Path(out)
    sets = _model_sets(result)
    written: list[str] = []

    def init(rec: DofRecord) -> float:
        est = result.estimates.get(rec.dof)
        return est.initial.get(rec.run, float(rec.y[0])) if est else float(rec.y[0])

    def panel(ax, rec: DofRecord, window: tuple[float, float] | None, ylabel: str, title: str) -> None:
        m = np.ones(len(rec.t), bool) if window is None else (rec.t >= window[0]) & (rec.t <= window[1])
        t0 = rec.t[0]
        ax.plot(rec.t[m] - t0, rec.y[m], ".", color="0.4", ms=2, label="measured")
        for name, c in sets.items():
            ax.plot(rec.t[m] - t0, _sim_with(rec, c, vehicle, init(rec))[m], label=name, **_STYLES[name])
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3)

    recs = result.records
    runs_xn = [r for r in {rr.run for rr in recs} if {"X", "N"} <= {rr.dof for rr in recs if rr.run == r}]
    # Fig. 4: the zig-zag (surge + yaw) and its thruster setpoints.
    if runs_xn:
        run = sorted(runs_xn)[0]
        rx = next(r for r in recs if r.run == run and r.dof == "X")
        rn = next(r for r in recs if r.run == run and r.dof == "N")
        fig, axs = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
        panel(axs[0], rx, None, "u [m/s]", f"(a) Surge, {run}")
        panel(axs[1], rn, None, "r [rad/s]", "(b) Yaw rate")
        axs[1].legend(loc="best", fontsize=8)
        tc = rx.t_cmd - rx.t[0]
        axs[2].step(tc, rx.tau_cmd, where="post", label="tau_X [N]")
        axs[2].step(tc, rn.tau_cmd * 10.0, where="post", label="10 x tau_N [N m]")
        axs[2].set_ylabel("thrust")
        axs[2].set_xlabel("t [s]")
        axs[2].set_title("(c) Commanded wrench from the thruster setpoints", fontsize=10)
        axs[2].legend(fontsize=8)
        axs[2].grid(True, alpha=0.3)
        fig.tight_layout()
        f = outdir / "fig4_zigzag.png"
        fig.savefig(f, dpi=110)
        plt.close(fig)
        written.append(str(f))
    for dof, fname, picks, ylab, titles in (
            ("Y", "fig5_sway.png", (("pos", 0), ("neg", 0)), "v [m/s]", ("(a) Sway, right side", "(b) Sway, left side")),
            ("Z", "fig6_heave.png", (("pos", 1), ("pos", 0)), "w [m/s]", ("(a) Heave, down", "(b) Heave, down"))):
        rec = next((r for r in recs if r.dof == dof), None)
        if rec is None:
            continue
        fig, axs = plt.subplots(len(picks), 1, figsize=(9, 7))
        for ax, (pick, rank), title in zip(axs, picks, titles):
            w = _window(rec, pick, rank)
            if w is None:
                w = _window(rec, pick, 0)
            label = "" if not w else (f" (thruster setpoints {w[2]:+.2f})" if rec.setpoint_cmd is not None
                                      else f" (tau = {w[2]:.1f} N)")
            panel(ax, rec, (w[0], w[1]) if w else None, ylab, title + label)
            ax.set_xlabel("t [s]")
        axs[0].legend(loc="best", fontsize=8)
        fig.tight_layout()
        f = outdir / fname
        fig.savefig(f, dpi=110)
        plt.close(fig)
        written.append(str(f))
    return written


def write_outputs(result: IdentificationResult, out: str | Path, vehicle: VehicleParams,
                  truth: Mapping[str, float] | None = None, figures: bool = True) -> list[str]:
    """coefficients.yaml, identification.json, table.txt and the figures in ``out``."""
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    files = []
    (outdir / "coefficients.yaml").write_text(coefficients_yaml(result), encoding="utf-8")
    files.append(str(outdir / "coefficients.yaml"))
    summ = summary(result, truth)
    (outdir / "identification.json").write_text(json.dumps(json_safe(summ), indent=1), encoding="utf-8")
    files.append(str(outdir / "identification.json"))
    (outdir / "table.txt").write_text(format_table(result, truth) + "\n", encoding="utf-8")
    files.append(str(outdir / "table.txt"))
    if figures:
        files += write_figures(result, outdir, vehicle)
    return files


# --------------------------------------------------------------------------- benchmarks

def benchmarks(calibration_seeds: int = 20) -> list[dict]:
    """Identification speed (all four runs, from bags), accuracy (SPEC 8) and calibration.

    * time of ``identify_bags`` on the four full-length ``ident-data`` bags (bag reading
      included): bar <= 30 s (SPEC 8, 2 cores);
    * for the current-work, previous-work and a perturbed set with realistic noise: the worst
      added-mass error (bar 10 %), quadratic-damping error (5 %) and damping-curve RMS (3 %);
    * coverage of +-2 standard errors over ``calibration_seeds`` seeds x 12 coefficients
      (shorter runs): bar 0.90-0.99 around the nominal 95 %.
    """
    import tempfile

    from ..vehicle.thrusters import ThrusterModel
    from . import identruns as R

    out: list[dict] = []
    with tempfile.TemporaryDirectory() as d:
        R.write_ident_data(d, None, "realistic", seed=1)
        t0 = time.perf_counter()
        identify_bags(sorted(Path(d).glob("ident_*.bag")))
        el = time.perf_counter() - t0
    out.append({"name": "identify: all four runs from bags", "value": el, "unit": "s", "bar": 30.0,
                "holds": el <= 30.0})

    cur = load_coefficients(CONFIG_DIR / "coefficients_current.yaml")
    prev = load_coefficients(CONFIG_DIR / "coefficients_previous.yaml")
    factors = (1.5, 0.7, 1.2, 2.0, 0.8, 1.3, 0.6, 1.25, 0.8, 1.4, 0.6, 1.2)
    pert = HydroCoefficients(**{k: v * f for (k, v), f in zip(cur.as_dict().items(), factors)})
    added = ("X_udot", "Y_vdot", "Z_wdot", "N_rdot")
    quad = ("X_uu", "Y_vv", "Z_ww", "N_rr")

    def run_all(coeffs: HydroCoefficients, seed: int, **kw: Any) -> tuple[VehicleParams, IdentificationResult]:
        veh = load_vehicle(coefficients=coeffs)
        tm = ThrusterModel(veh.thrusters)
        recs: list[DofRecord] = []
        for i, run in enumerate(R.ident_runs(veh, **kw)):
            fl = R.fly_run(run, veh, R.REALISTIC_NOISE, seed=seed * 1000 + i + 1)
            recs += records_from_samples(run.name, fl.nav, fl.commands, tm)
        return veh, identify_records(recs, veh)

    for label, coeffs in (("current", cur), ("previous", prev), ("perturbed", pert)):
        veh, res = run_all(coeffs, seed=11)
        est, truth = res.coefficients(), coeffs.as_dict()
        am = max(abs(est[k] - truth[k]) / (abs(truth[k]) if truth[k] else veh.inertia_z) for k in added)
        qd = max(abs(est[k] - truth[k]) / abs(truth[k]) for k in quad)
        cv = max(damping_curve_error(est, truth, dd, e.speed_range) for dd, e in res.estimates.items())
        out += [
            {"name": f"identify {label}: worst added-mass error", "value": 100 * am, "unit": "%",
             "bar": 10.0, "holds": am <= 0.10},
            {"name": f"identify {label}: worst quadratic-damping error", "value": 100 * qd, "unit": "%",
             "bar": 5.0, "holds": qd <= 0.05},
            {"name": f"identify {label}: worst damping-curve RMS error", "value": 100 * cv, "unit": "%",
             "bar": 3.0, "holds": cv <= 0.03},
        ]
        lin = max(abs(est[k] - truth[k]) / abs(truth[k]) for k in ("X_u", "Y_v", "Z_w", "N_r"))
        out.append({"name": f"identify {label}: worst linear-damping error (informative)",
                    "value": 100 * lin, "unit": "%", "bar": None, "holds": True})

    z: list[float] = []
    truth = cur.as_dict()
    for seed in range(calibration_seeds):
        _, res = run_all(cur, seed=500 + seed, hold=15.0, coast=8.0, zigzag_hold=10.0)
        c, s = res.coefficients(), res.standard_errors()
        z += [abs((c[k] - truth[k]) / s[k]) for k in truth if s[k]]
    cov = float(np.mean(np.array(z) <= 2.0))
    out.append({"name": f"identify: +-2 se coverage ({calibration_seeds} seeds x 12 coefficients)",
                "value": cov, "unit": "fraction", "bar": "0.90-0.99 (nominal 0.95)",
                "holds": 0.90 <= cov <= 0.99})
    return out
