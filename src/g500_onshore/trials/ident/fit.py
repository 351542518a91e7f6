"""Bounded nonlinear least squares of the one-DOF models (article Eq. 12), standard errors.

The model of :mod:`.model` is simulated from the recorded setpoints and fitted to the
measured velocity (u, v, w from the DVL, r from the AHRS) by ``scipy.optimize.least_squares``
(method ``"trf"``). The parameters are the apparent mass m_a, the damping d_1, d_2 (Table 2:
X_u, X_|u|u, ...) and one free initial velocity per run, so that the noise of the first sample
does not leak into the coefficients. Runs that excite the same DOF are fitted together.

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

from ...params import HydroCoefficients, VehicleParams, load_vehicle
from .data import load_bag_records
from .model import (DOFS, POOR_RELATIVE_SE, DofRecord, IdentificationError, _sim_sens, restoring_force,
                    rigid_inertia)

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


def identify_bags(paths: Sequence[str | Path], vehicle: VehicleParams | None = None) -> IdentificationResult:
    """Identify from bags (one run each); raises IdentificationError if nothing is identifiable."""
    veh = vehicle if vehicle is not None else load_vehicle()
    from ...vehicle.thrusters import ThrusterModel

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
