"""Reference implementations of the navigation EKF: the oracles the fast filter is tested against.

The product runs only :class:`g500_onshore.gnc.navigation.NavigationFilter`, the EKF written
out for the model's sparsity. These are the same EKF (same gates, same model, same noise)
written the readable way, each a subclass that replaces only the predict/update step
(``_fuse``), the initialisation of P and ``covariance``:

* :class:`DenseReference`: 8x8 numpy matrices and LAPACK's Cholesky solve (``dposv``);
* :class:`FilterpyReference` ``("kf")``: filterpy's ``KalmanFilter``: its predict()
  propagates P with the analytic Jacobian F, after which the state is replaced by the
  nonlinear kinematics f(x); its update() is exact here because the measurement model is
  linear (H = I; the yaw measurement is pre-wrapped next to the predicted yaw so that z - Hx
  is the wrapped residual);
* :class:`FilterpyReference` ``("ekf")``: filterpy's ``ExtendedKalmanFilter`` with
  ``predict_x`` overridden (filterpy's documented hook) and a wrapping ``residual``.

After every step the reference copies its P's blocks into the base class's storage, so that
:meth:`~NavigationFilter.estimate` (shared) predicts from the reference's own P.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter, KalmanFilter
from scipy.linalg.lapack import dposv

from g500_onshore.geometry import wrap_angle
from g500_onshore.gnc.navigation import NavigationFilter, Reason, Verdict
from g500_onshore.gnc.navigation.filter import BLOCK_A
from g500_onshore.gnc.navigation.gates import component_d2
from g500_onshore.gnc.navigation.model import fill_jacobian, propagate
from g500_onshore.params import NavFilterSettings
from g500_onshore.records import NavSample

__all__ = ["DenseReference", "FilterpyReference", "REFERENCES", "reference_filter", "position_d2"]

_I8 = np.eye(8)
_IA = np.ix_(BLOCK_A, BLOCK_A)
_IU6 = np.triu_indices(6)


def position_d2(P: np.ndarray, rl: list[float], zl: list[float], xp: list[float]) -> float:
    """d2 = y^T S^-1 y of the N, E, D innovation, S = P_pos + R_pos (a 3x3 solve); inf if S
    is not positive definite."""
    S = P[:3, :3] + np.diag(rl[:3])
    y = np.array(zl[:3]) - np.array(xp[:3])
    try:
        np.linalg.cholesky(S)
    except np.linalg.LinAlgError:
        return math.inf
    return float(y @ np.linalg.solve(S, y))


def _spd_inv(S: np.ndarray) -> np.ndarray:
    """S^-1 of a symmetric positive definite S by LAPACK dposv (filterpy ``KalmanFilter.inv``)."""
    _, inv, info = dposv(S, _I8)
    return np.linalg.inv(S) if info != 0 else inv


def _yaw_residual(z: np.ndarray, hx: np.ndarray) -> np.ndarray:
    """filterpy residual hook: z - h(x) with the yaw component wrapped to [-pi, pi)."""
    y = z - hx
    y[3, 0] = wrap_angle(y[3, 0])
    return y


class _CvEkf(ExtendedKalmanFilter):
    """filterpy's EKF with the nonlinear state prediction (filterpy's documented override)."""

    def __init__(self) -> None:
        super().__init__(dim_x=8, dim_z=8)
        self.dt = 0.0

    def predict_x(self, u: Any = 0) -> None:
        xs, *_ = propagate(self.x[:, 0].tolist(), self.dt)
        self.x = np.array(xs).reshape(8, 1)


class _MatrixReference(NavigationFilter):
    """What the references share: a full 8x8 P, F and Q, and the copy of P's blocks."""

    def __init__(self, settings: NavFilterSettings | None = None) -> None:
        super().__init__(settings)
        self.F = np.eye(8)
        self.Q = np.zeros((8, 8))

    @property
    def P(self) -> np.ndarray:
        raise NotImplementedError

    @property
    def covariance(self) -> np.ndarray:
        return np.array(self.P, copy=True)

    def _sync_blocks(self) -> None:
        P = self.P
        self._pa = tuple(P[_IA][_IU6].tolist())
        self._pb = (float(P[2, 2]), float(P[2, 6]), float(P[6, 6]))

    def _model(self, dt: float) -> list[float]:
        """F and Q at the current state, and x predicted over dt."""
        x0 = self._xl
        fill_jacobian(self.F, x0, dt)
        self._qn.fill(self.Q, x0[3], dt)
        return propagate(x0, dt)[0]


class DenseReference(_MatrixReference):
    """The EKF with 8x8 numpy matrices: P = F P F^T + Q; S = P + R; K^T = S^-1 P (``dposv``);
    x += K y; P = (I - K) P = K R (H = I), symmetrised."""

    def __init__(self, settings: NavFilterSettings | None = None) -> None:
        self._P = np.eye(8)
        super().__init__(settings)

    @property
    def P(self) -> np.ndarray:
        return self._P

    def _initialise(self, smp: NavSample, zl: list[float]) -> None:
        super()._initialise(smp, zl)
        self._P = np.diag(self._rl)

    def _fuse(self, smp: NavSample, zl: list[float], t: float, dt: float) -> Verdict:
        xp = self._model(dt)
        u, v, w, r = self._xl[4:]
        F = self.F
        Pp = F @ self._P @ F.T + self.Q
        d2 = position_d2(Pp, self._rl, zl, xp)
        self._d2_last = d2
        if not d2 <= self.settings.gate_threshold:
            return self._outlier(smp, zl, d2)
        dyaw = wrap_angle(zl[3] - xp[3])
        y = np.array((zl[0] - xp[0], zl[1] - xp[1], zl[2] - xp[2], dyaw, zl[4] - u, zl[5] - v, zl[6] - w,
                      zl[7] - r))
        R = np.diag(self._rl)
        _, kt, info = dposv(Pp + R, Pp, overwrite_a=0)      # S^-1 P = K^T
        if info != 0:
            zl[3] = xp[3] + dyaw
            self._initialise(smp, zl)
            return self._verdict(True, Reason.REINIT_NUMERIC, d2)
        sd = (Pp.diagonal() + np.asarray(self._rl)).tolist()
        d2r = component_d2(dyaw, y[4], y[5], y[6], y[7], sd[3], sd[4], sd[5], sd[6], sd[7])
        if not d2r <= self.settings.gate_threshold_component:
            return self._outlier(smp, zl, d2r)
        self._jumps.clear()
        self._yaw_innov_last = dyaw
        dx = (y @ kt).tolist()
        self._xl = [xp[0] + dx[0], xp[1] + dx[1], xp[2] + dx[2], wrap_angle(xp[3] + dx[3]),
                    u + dx[4], v + dx[5], w + dx[6], r + dx[7]]
        KR = kt.T @ R
        self._P = 0.5 * (KR + KR.T)
        self._sync_blocks()
        return self._accepted(t, d2)


class FilterpyReference(_MatrixReference):
    """The EKF through filterpy: ``kind`` "kf" (``KalmanFilter``) or "ekf"
    (``ExtendedKalmanFilter``), see the module docstring."""

    def __init__(self, settings: NavFilterSettings | None = None, kind: str = "ekf") -> None:
        if kind not in ("kf", "ekf"):
            raise ValueError(f"kind must be kf or ekf, got {kind!r}")
        self.kind = kind
        if kind == "kf":
            self.kf: Any = KalmanFilter(dim_x=8, dim_z=8)
            self.kf.H = np.eye(8)
            self.kf.inv = _spd_inv
        else:
            self.kf = _CvEkf()
        super().__init__(settings)
        self.kf.F, self.kf.Q = self.F, self.Q

    @property
    def P(self) -> np.ndarray:
        return self.kf.P

    def _initialise(self, smp: NavSample, zl: list[float]) -> None:
        super()._initialise(smp, zl)
        self.kf.x = np.array(zl, dtype=float).reshape(8, 1)
        self.kf.P = np.diag(self._rl)

    def _fuse(self, smp: NavSample, zl: list[float], t: float, dt: float) -> Verdict:
        kf = self.kf
        x_old, P_old = kf.x, kf.P        # filterpy replaces (never mutates) x and P
        xp = self._model(dt)
        if self.kind == "ekf":
            kf.dt = dt
            kf.predict()                   # predict_x() = f(x), P = F P F^T + Q
        else:
            kf.predict(F=self.F, Q=self.Q)   # P = F P F^T + Q (and a linear x, replaced:)
            kf.x = np.array(xp).reshape(8, 1)
        d2 = position_d2(kf.P, self._rl, zl, xp)
        self._d2_last = d2
        if not d2 <= self.settings.gate_threshold:
            kf.x, kf.P = x_old, P_old
            return self._outlier(smp, zl, d2)
        dyaw = wrap_angle(zl[3] - xp[3])
        sd = (kf.P.diagonal() + np.asarray(self._rl)).tolist()
        d2r = component_d2(dyaw, zl[4] - xp[4], zl[5] - xp[5], zl[6] - xp[6], zl[7] - xp[7],
                           sd[3], sd[4], sd[5], sd[6], sd[7])
        if not d2r <= self.settings.gate_threshold_component:
            kf.x, kf.P = x_old, P_old
            return self._outlier(smp, zl, d2r)
        self._jumps.clear()
        self._yaw_innov_last = dyaw
        R = np.diag(self._rl)
        if self.kind == "ekf":
            kf.update(np.array(zl).reshape(8, 1), lambda x: _I8, lambda x: x, R=R, residual=_yaw_residual)
        else:
            zl[3] = xp[3] + dyaw           # so that z - H x is the wrapped residual
            kf.update(np.array(zl).reshape(8, 1), R=R)
        xl = kf.x[:, 0].tolist()
        if not -math.pi <= xl[3] < math.pi:
            xl[3] = wrap_angle(xl[3])
            kf.x = np.array(xl).reshape(8, 1)
        self._xl = xl
        self._sync_blocks()
        return self._accepted(t, d2)


REFERENCES = ("dense", "kf", "ekf")


def reference_filter(name: str, settings: NavFilterSettings | None = None) -> NavigationFilter:
    """One of :data:`REFERENCES` by name."""
    return DenseReference(settings) if name == "dense" else FilterpyReference(settings, name)
