"""Bounded nonlinear least squares of the one-DOF models (article Eq. 12), standard errors,
and validation on held-out runs.

The models of :mod:`.model` are simulated from the recorded setpoints and fitted to the
measured velocities (u, v, w from the DVL, r from the AHRS) by ``scipy.optimize.least_squares``
(method ``"trf"``), all runs and DOFs in one problem. The parameters are

* per identified DOF the apparent mass m_a and the damping d_1, d_2 (Table 2: X_u, X_|u|u, ...);
* per run a constant current (V_N, V_E) [m/s] (nuisance parameters: the DVL measures the
  velocity over ground, the damping acts on the velocity through the water). A run's surge
  and sway records both carry it, the unexcited one too (the vehicle drifts with the water);
  a weak prior (0 +- :data:`CURRENT_PRIOR` m/s) keeps a component that no record sees
  (e.g. across a straight surge run when sway is not identified) finite, with an honest
  standard error of that size;
* the thrusters' first-order time constant t_th [s], one for all runs (or fixed from
  ``config/identification.yaml``);
* one free initial velocity per record, so that the noise of the first sample does not leak
  into the coefficients.

Each record's residuals are weighted by the inverse of its DOF's measurement noise, estimated
from the data (second differences, robust scale), so that m/s and rad/s records are fitted
together on one scale.

Standard errors come from the Jacobian at the solution: the larger of the classical
sigma^2 (J^T J)^-1 and a Newey-West (Bartlett kernel) sandwich that accounts for residual
autocorrelation. A coefficient whose standard error is large beside its value (or that sits
on a bound) is reported as *poorly determined* rather than with false precision.

The runs -> result layer (:mod:`.identify`) calls the same problem for validation, with the
coefficients and the time constant fixed.

Nothing here imports rospy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from scipy.optimize import least_squares
from scipy.sparse import csr_matrix

from ...params import CONFIG_DIR, ParameterError, load_yaml
from ...params.core import boolean
from ...params.limits import within
from .model import (DOFS, DofRecord, IdentificationError, current_projection, restoring_force, rigid_inertia,
                    simulate_with_sensitivities)

__all__ = ["FitSettings", "load_settings", "DofEstimate", "nrmse_fit", "fit_dof", "damping_curve_error",
           "CURRENT_PRIOR", "noise_sigma", "joint_fit", "JointFit", "dof_estimate",
           "shared_parameters"]

#: standard deviation [m/s] of the weak prior on each current component (see the docstring)
CURRENT_PRIOR = 2.0
#: bounds of the estimated thruster time constant [s]
TIME_CONSTANT_BOUNDS = (0.0, 3.0)
#: bounds of an estimated current component [m/s]
CURRENT_BOUND = 3.0


@dataclass(frozen=True)
class FitSettings:
    """What the fit estimates beside the coefficients (``config/identification.yaml``)."""

    #: [s] the thrusters' time constant if known (fixed), None: estimated
    thruster_time_constant: float | None = None
    #: estimate a constant current per run (False: still water assumed)
    estimate_current: bool = True
    #: se / |value| above this marks a coefficient "poorly determined" (flagged)
    poor_relative_se: float = 0.25
    #: |correlation| of two coefficients of one DOF above this flags both
    max_correlation: float = 0.99
    #: the thruster lag is reported when its estimate exceeds lag_z standard errors (95 %: 1.96)
    lag_z: float = 1.96
    #: excitation check (:mod:`.excitation`): a hold lasts at least min_hold [s] ...
    min_hold: float = 3.0
    #: ... holds cover at least this fraction of a run ...
    min_hold_fraction: float = 0.5
    #: ... a DOF has at least this many distinct non-zero held levels ...
    min_levels: int = 2
    #: ... and a held thruster setpoint of at least this magnitude
    min_setpoint: float = 0.25


#: load_settings' checks: key -> (lowest allowed, exclusive?, highest allowed)
_NUMBERS = {"poor_relative_se": (0.0, True, None), "max_correlation": (0.0, True, 1.0), "lag_z": (0.0, True, None),
            "min_hold": (0.0, True, None), "min_hold_fraction": (0.0, False, 1.0), "min_levels": (1, False, None),
            "min_setpoint": (0.0, False, 1.0)}


def load_settings(path: str | Path | None = None) -> FitSettings:
    """``config/identification.yaml`` (or ``path``) as :class:`FitSettings` (ParameterError names
    the key that is wrong)."""
    p = Path(path) if path is not None else CONFIG_DIR / "identification.yaml"
    data = load_yaml(p, "identification")
    known = set(FitSettings.__dataclass_fields__)
    for k in data:
        if k not in known:
            raise ParameterError(f"identification.{k}", f"unknown key; expected {', '.join(sorted(known))}")
    tc = data.get("thruster_time_constant")
    if tc is not None and (isinstance(tc, bool) or not isinstance(tc, (int, float)) or not math.isfinite(tc)
                           or tc < 0):
        raise ParameterError("identification.thruster_time_constant",
                             f"must be null (estimated) or a number >= 0 [s], got {tc!r}")
    if tc is not None:
        within("identification.thruster_time_constant", float(tc), "max_thruster_time_constant", " s")
    cur = boolean("identification.estimate_current", data.get("estimate_current", True))
    vals: dict[str, Any] = {}
    d = FitSettings()
    for k, (lo, strict, hi) in _NUMBERS.items():
        v = data.get(k, getattr(d, k))
        integer = isinstance(getattr(d, k), int)
        ok = not isinstance(v, bool) and isinstance(v, int if integer else (int, float)) and math.isfinite(v)
        ok = ok and (v > lo if strict else v >= lo) and (hi is None or v <= hi)
        if not ok:
            rng = f"{'>' if strict else '>='} {lo}" + (f" and <= {hi}" if hi is not None else "")
            raise ParameterError(f"identification.{k}", f"must be {'an integer' if integer else 'a number'} {rng}, "
                                                        f"got {v!r}")
        vals[k] = int(v) if integer else float(v)
    return FitSettings(None if tc is None else float(tc), cur, **vals)


@dataclass(frozen=True)
class DofEstimate:
    """The result of one DOF's fit."""

    dof: str
    runs: tuple[str, ...]
    coefficients: dict[str, float]       # Table 2 names -> value
    standard_errors: dict[str, float]
    mass: float                          # m_a = m - X_udot [kg or kg m^2]
    initial: dict[str, float]            # run -> fitted initial velocity
    fit_percent: dict[str, float]        # run -> NRMSE fit % (fitted runs)
    residual_sigma: float
    samples: int
    at_bound: tuple[str, ...]
    poorly_determined: tuple[str, ...]
    speed_range: tuple[float, float]     # min, max |velocity through the water| reached
    cost: float
    nfev: int
    correlation: list[list[float]]
    #: the shared parameters of the fit this DOF came from
    time_constant: float = 0.0
    time_constant_se: float | None = None
    currents: dict[str, tuple[float, float]] = field(default_factory=dict)
    current_se: dict[str, tuple[float, float]] = field(default_factory=dict)


def nrmse_fit(measured: np.ndarray, simulated: np.ndarray) -> float:
    """MATLAB-style NRMSE fit [%]: 100 (1 - ||y - y_sim|| / ||y - mean(y)||)."""
    y = np.asarray(measured, dtype=float)
    den = float(np.linalg.norm(y - y.mean()))
    if den == 0.0:
        return float("nan")
    return 100.0 * (1.0 - float(np.linalg.norm(y - np.asarray(simulated))) / den)


def _hac_meat(G_blocks: list[np.ndarray], lag: int, columns: list[np.ndarray] | None = None,
              p: int | None = None) -> np.ndarray:
    """Newey-West sum of score autocovariances (Bartlett weights), per record block.

    ``columns``: the parameter indices of each block's columns (a record's scores are zero for
    the other parameters), ``p`` the number of parameters."""
    p = G_blocks[0].shape[1] if p is None else p
    S = np.zeros((p, p))
    for b, G in enumerate(G_blocks):
        Sb = G.T @ G
        for l in range(1, min(lag, len(G) - 1) + 1):
            w = 1.0 - l / (lag + 1.0)
            C = G[l:].T @ G[:-l]
            Sb += w * (C + C.T)
        if columns is None:
            S += Sb
        else:
            ix = columns[b]
            S[np.ix_(ix, ix)] += Sb
    return S


def noise_sigma(y: np.ndarray) -> float:
    """White measurement noise of a sampled signal: a robust scale of its second differences
    (1.4826 MAD / sqrt(6)); the smooth dynamics contribute little at 20 Hz."""
    d2 = np.diff(np.asarray(y, dtype=float), 2)
    if len(d2) == 0:
        return 0.0
    return float(1.4826 * np.median(np.abs(d2 - np.median(d2))) / math.sqrt(6.0))


# --------------------------------------------------------------------------- the joint problem

@dataclass
class JointFit:
    """The solution of one joint fit (internal)."""

    x: np.ndarray
    se: np.ndarray
    cov: np.ndarray
    sim: list[np.ndarray]                # per record: simulated samples
    layout: "_Layout"
    cost: float
    nfev: int
    weights: dict[str, float]


class _Layout:
    """Which entry of the parameter vector is what."""

    def __init__(self, records: Sequence[DofRecord], free_dofs: Sequence[str], estimate_current: bool,
                 estimate_tc: bool) -> None:
        self.records = list(records)
        self.coef: dict[str, int] = {}
        i = 0
        for d in free_dofs:
            self.coef[d] = i
            i += 3
        self.current: dict[str, int] = {}
        if estimate_current:
            for rec in self.records:
                if rec.dof in ("X", "Y") and rec.run not in self.current:
                    self.current[rec.run] = i
                    i += 2
        self.tc = i if estimate_tc else None
        i += 1 if estimate_tc else 0
        self.y0 = list(range(i, i + len(self.records)))
        self.size = i + len(self.records)


def joint_fit(records: Sequence[DofRecord], rigid: Mapping[str, float], bias: Mapping[str, float],
               settings: FitSettings, fixed: Mapping[str, tuple[float, float, float]] | None = None,
               time_constant: float | None = None, weights: Mapping[str, float] | None = None) -> JointFit:
    """Fit the coefficients of the DOFs not in ``fixed`` (m_a, d1, d2), the currents, the time
    constant (unless ``time_constant`` or the settings fix it) and the initial velocities."""
    fixed = dict(fixed or {})
    recs = list(records)
    if not recs:
        raise IdentificationError("no data to fit")
    free = [d for d in DOFS if d not in fixed and any(r.dof == d and r.excited for r in recs)]
    # a record of a DOF that is neither fitted nor fixed carries nothing
    recs = [r for r in recs if r.dof in free or r.dof in fixed]
    if not settings.estimate_current:
        recs = [r for r in recs if r.excited]
    tc_fixed = time_constant if time_constant is not None else settings.thruster_time_constant
    lay = _Layout(recs, free, settings.estimate_current, tc_fixed is None)
    n = sum(len(r.t) for r in recs)
    if n <= lay.size:
        raise IdentificationError(f"too few samples ({n}) for {lay.size} parameters")

    # noise weights per DOF (pooled over the DOF's records)
    if weights is None:
        sig: dict[str, float] = {}
        for d in {r.dof for r in recs}:
            vals = [noise_sigma(r.y) for r in recs if r.dof == d]
            scale = max(float(np.max(np.abs(r.y))) for r in recs if r.dof == d)
            sig[d] = max(float(np.median(vals)), 1e-5 * max(scale, 1e-3), 1e-9)
        weights = {d: 1.0 / s for d, s in sig.items()}

    # start values
    lo = np.full(lay.size, -np.inf)
    hi = np.full(lay.size, np.inf)
    x0 = np.zeros(lay.size)
    for d, i in lay.coef.items():
        exc = [r for r in recs if r.dof == d and r.excited]
        vmax = max(float(np.max(np.abs(r.y))) for r in exc)
        fmax = max(float(np.max(np.abs(r.force + bias.get(d, 0.0)))) if len(r.force) else 0.0 for r in exc)
        vref = max(vmax, 1e-3)
        m0 = rigid[d]
        x0[i:i + 3] = (2.0 * m0, -0.2 * fmax / vref if fmax > 0 else -1.0,
                       -0.8 * fmax / vref ** 2 if fmax > 0 else -10.0)
        lo[i:i + 3] = (m0, -1e5, -1e5)
        hi[i:i + 3] = (20.0 * m0, 0.0, 0.0)
    for run, i in lay.current.items():
        lo[i:i + 2], hi[i:i + 2] = -CURRENT_BOUND, CURRENT_BOUND
    if lay.tc is not None:
        x0[lay.tc] = 0.1
        lo[lay.tc], hi[lay.tc] = TIME_CONSTANT_BOUNDS
    for k, rec in enumerate(recs):
        x0[lay.y0[k]] = float(rec.y[0])
        lo[lay.y0[k]], hi[lay.y0[k]] = -10.0, 10.0
    span = np.where(np.isfinite(hi - lo), hi - lo, 1.0)
    x0 = np.clip(x0, lo + 1e-9 * span, hi - 1e-9 * span)

    def params(x: np.ndarray, rec: DofRecord, k: int) -> tuple[float, float, float, float, float, tuple[float, float]]:
        if rec.dof in lay.coef:
            i = lay.coef[rec.dof]
            m, d1, d2 = float(x[i]), float(x[i + 1]), float(x[i + 2])
        else:
            m, d1, d2 = fixed[rec.dof]
        tc = float(x[lay.tc]) if lay.tc is not None else float(tc_fixed)
        j = lay.current.get(rec.run)
        cur = (float(x[j]), float(x[j + 1])) if j is not None and rec.dof in ("X", "Y") else (0.0, 0.0)
        return m, d1, d2, float(x[lay.y0[k]]), tc, cur

    cur_idx = [i for j in lay.current.values() for i in (j, j + 1)]
    offs = np.cumsum([0] + [len(r.t) for r in recs])
    m_rows = n + len(cur_idx)

    def columns(rec: DofRecord, k: int) -> list[tuple[int, int]]:
        """(parameter index, sensitivity column) pairs of one record."""
        out = [(lay.y0[k], 3)]
        if rec.dof in lay.coef:
            i = lay.coef[rec.dof]
            out += [(i, 0), (i + 1, 1), (i + 2, 2)]
        if lay.tc is not None:
            out.append((lay.tc, 4))
        j = lay.current.get(rec.run)
        if j is not None and rec.dof in ("X", "Y"):
            out += [(j, 5), (j + 1, 6)]
        return out

    cols = [columns(rec, k) for k, rec in enumerate(recs)]
    rows_idx = np.concatenate([np.repeat(np.arange(offs[k], offs[k + 1]), len(c)) for k, c in enumerate(cols)]
                              + [n + np.arange(len(cur_idx))])
    cols_idx = np.concatenate([np.tile([pi for pi, _ in c], offs[k + 1] - offs[k]) for k, c in enumerate(cols)]
                              + [np.asarray(cur_idx, dtype=int)])
    cache: dict[bytes, tuple[np.ndarray, Any, np.ndarray, np.ndarray]] = {}

    def evaluate(x: np.ndarray) -> tuple[np.ndarray, Any, np.ndarray, np.ndarray]:
        """Residuals, sparse Jacobian, and their compressed form (see below) at ``x``."""
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            res = np.empty(m_rows)
            vals = []
            for k, rec in enumerate(recs):
                m, d1, d2, y0, tc, cur = params(x, rec, k)
                y, S = simulate_with_sensitivities(rec, m, d1, d2, bias.get(rec.dof, 0.0), y0, tc, cur)
                w = weights[rec.dof]
                res[offs[k]:offs[k + 1]] = w * (y - rec.y)
                vals.append((w * S[:, [sc for _, sc in cols[k]]]).ravel())
            res[n:] = x[cur_idx] / CURRENT_PRIOR
            vals.append(np.full(len(cur_idx), 1.0 / CURRENT_PRIOR))
            J = csr_matrix((np.concatenate(vals), (rows_idx, cols_idx)), shape=(m_rows, lay.size))
            cache[key] = (res, J, *_compress(J, res))
        return cache[key]

    # The trust-region solver sees the compressed problem [Q^T r; |r_perp|], [R; 0] with J = Q R:
    # the same cost, gradient and Gauss-Newton model as the full one (so the same steps), but
    # its SVD is of a (p+1) x p matrix instead of an n x p one.
    sol = least_squares(lambda x: evaluate(x)[2], x0, jac=lambda x: evaluate(x)[3], bounds=(lo, hi),
                        method="trf", x_scale="jac", xtol=1e-8, ftol=1e-9, gtol=1e-8, max_nfev=200)
    x = sol.x
    r, Js, _, _ = evaluate(x)
    J = Js.toarray()
    p = lay.size
    dof_res = max(n - p, 1)
    rm = r[:n]
    sigma2 = float(rm @ rm) / dof_res
    JtJ = J.T @ J
    try:
        inv = np.linalg.inv(JtJ)
    except np.linalg.LinAlgError:
        inv = np.linalg.pinv(JtJ)
    cov_iid = sigma2 * inv
    cix = [np.array([pi for pi, _ in c], dtype=int) for c in cols]
    blocks = [J[offs[k]:offs[k + 1]][:, cix[k]] * r[offs[k]:offs[k + 1], None] for k in range(len(recs))]
    lag = int(math.ceil(4.0 * (n / len(recs) / 100.0) ** (2.0 / 9.0)))
    meat = _hac_meat(blocks, lag, cix, lay.size) * (n / dof_res) + J[n:].T @ J[n:]
    cov_hac = inv @ meat @ inv
    cov = np.where(np.diag(cov_iid)[:, None] >= np.diag(cov_hac)[:, None], cov_iid, cov_hac)
    se = np.sqrt(np.maximum(np.maximum(np.diag(cov_iid), np.diag(cov_hac)), 0.0))
    sim = [r[offs[k]:offs[k + 1]] / weights[rec.dof] + rec.y for k, rec in enumerate(recs)]
    return JointFit(x, se, cov, sim, lay, float(sol.cost), int(sol.nfev), dict(weights))


def _compress(J: Any, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(f, R) with R^T R = J^T J and f = [R^-T J^T r; |r - Q Q^T r|]: ||f|| = ||r||, R^T f = J^T r.

    From the normal equations of the column-scaled J (an eigen-decomposition, so that a
    rank-deficient J still gives a valid square root)."""
    JtJ = np.asarray((J.T @ J).todense()) if hasattr(J, "todense") else J.T @ J
    g = np.asarray(J.T @ r).ravel()
    dsc = np.sqrt(np.maximum(np.diag(JtJ), 1e-300))
    A = JtJ / np.outer(dsc, dsc)
    lam, V = np.linalg.eigh(A)
    keep = lam > lam.max() * 1e-14
    sq = np.sqrt(np.where(keep, lam, 0.0))
    R = (sq[:, None] * V.T) * dsc[None, :]
    qtr = np.where(keep, (V.T @ (g / dsc)) / np.where(keep, sq, 1.0), 0.0)
    rest = max(float(r @ r) - float(qtr @ qtr), 0.0)
    return np.concatenate((qtr, [math.sqrt(rest)])), np.vstack((R, np.zeros((1, R.shape[1]))))


def shared_parameters(j: JointFit, tc_fixed: float | None) -> tuple[float, float | None, dict, dict]:
    lay = j.layout
    tc = float(j.x[lay.tc]) if lay.tc is not None else float(tc_fixed or 0.0)
    tc_se = float(j.se[lay.tc]) if lay.tc is not None else None
    cur = {run: (float(j.x[i]), float(j.x[i + 1])) for run, i in lay.current.items()}
    cur_se = {run: (float(j.se[i]), float(j.se[i + 1])) for run, i in lay.current.items()}
    return tc, tc_se, cur, cur_se


def dof_estimate(j: JointFit, d: str, rigid: float, settings: FitSettings) -> DofEstimate:
    spec = DOFS[d]
    lay = j.layout
    i = lay.coef[d]
    m_a, d1, d2 = (float(v) for v in j.x[i:i + 3])
    se = j.se[i:i + 3]
    coeffs = {spec.added: rigid - m_a, spec.linear: d1, spec.quadratic: d2}
    ses = {spec.added: float(se[0]), spec.linear: float(se[1]), spec.quadratic: float(se[2])}
    at_bound = []
    if abs(m_a - rigid) <= 1e-6 * rigid + 1e-9 or abs(m_a - 20.0 * rigid) <= 1e-6 * 20.0 * rigid:
        at_bound.append(spec.added)
    if d1 >= -1e-6:
        at_bound.append(spec.linear)
    if d2 >= -1e-6:
        at_bound.append(spec.quadratic)
    poor = tuple(k for k in (spec.linear, spec.added, spec.quadratic)
                 if k in at_bound or ses[k] > settings.poor_relative_se * max(abs(coeffs[k]), 1e-12))
    tc, tc_se, cur, cur_se = shared_parameters(j, settings.thruster_time_constant)
    fits, init, speeds, resid = {}, {}, [], []
    for k, rec in enumerate(lay.records):
        if rec.dof != d or not rec.excited:
            continue
        fits[rec.run] = nrmse_fit(rec.y, j.sim[k])
        init[rec.run] = float(j.x[lay.y0[k]])
        resid.append(j.sim[k] - rec.y)
        c = cur.get(rec.run, (0.0, 0.0))
        pn, pe = current_projection(d, rec.yaw, len(rec.force))
        cb = np.interp(rec.t, rec.grid[:-1] + 0.5 * rec.h, pn * c[0] + pe * c[1]) if len(rec.force) else 0.0
        speeds.append(np.abs(j.sim[k] - cb))
    res = np.concatenate(resid)
    sp = np.concatenate(speeds)
    dsd = np.sqrt(np.maximum(np.diag(j.cov)[i:i + 3], 1e-300))
    corr = j.cov[i:i + 3, i:i + 3] / np.outer(dsd, dsd)
    return DofEstimate(d, tuple(fits), coeffs, ses, m_a, init, fits, float(np.sqrt(np.mean(res ** 2))), len(res),
                       tuple(at_bound), poor, (float(np.percentile(sp, 1)), float(np.percentile(sp, 99))),
                       j.cost, j.nfev, corr.tolist(), tc, tc_se, cur, cur_se)


def fit_dof(records: Sequence[DofRecord], rigid: float, bias: float = 0.0,
            settings: FitSettings | None = None) -> DofEstimate:
    """Fit one DOF's (m_a, d1, d2) from its records (with the currents, the time constant and
    the initial velocities of :func:`identify_records`). Bounds: rigid <= m_a <= 20 rigid
    (added mass <= 0), d1, d2 <= 0."""
    st = settings if settings is not None else FitSettings()
    recs = [r for r in records if r.excited]
    if not recs:
        raise IdentificationError("no data to fit")
    d = recs[0].dof
    j = joint_fit(recs, {d: rigid}, {d: bias}, st)
    return dof_estimate(j, d, rigid, st)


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
