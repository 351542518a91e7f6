"""The navigation filter's process model: constant body velocity over the 4-DOF state of Eq. 2.

    x = [N, E, D, psi, u, v, w, r]       eta = [N, E, D, psi], nu = [u, v, w, r]

Body velocities nu are constant (driven by white acceleration noise); the pose is integrated
with the kinematics eta_dot = J(psi) nu of the model behind Eq. 3. J depends on psi, so the
model is nonlinear (hence an EKF). Over a step dt the pose is integrated with the mid-point
yaw psi_m = psi + r dt / 2 (exact for the heading change, second order for the position):

    N' = N + dt (u cos psi_m - v sin psi_m)      E' = E + dt (u sin psi_m + v cos psi_m)
    D' = D + dt w                                psi' = psi + dt r

:func:`propagate` is that step, :func:`fill_jacobian` its analytic Jacobian F and
:class:`ProcessNoiseModel` the discrete process noise Q. The fast filter
(:mod:`.filter`) writes the same F P F^T + Q out over F's and Q's few non-zero entries; these
8x8 forms are the readable statement it is tested against.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from g500_onshore.geometry import wrap_angle

from ...params import ProcessNoise

__all__ = ["propagate", "fill_jacobian", "ProcessNoiseModel", "F_INDEX", "Q_INDEX"]

#: flat indices of F's non-zero off-diagonal entries (in :func:`fill_jacobian`'s order)
F_INDEX = np.ravel_multi_index(([0, 0, 0, 0, 1, 1, 1, 1, 2, 3], [3, 4, 5, 7, 3, 4, 5, 7, 6, 7]), (8, 8))
#: flat indices of Q's non-zero entries (in :meth:`ProcessNoiseModel.fill`'s order)
Q_INDEX = np.ravel_multi_index(
    ([0, 1, 2, 3, 0, 4, 0, 5, 1, 4, 1, 5, 2, 6, 3, 7, 4, 5, 6, 7],
     [0, 1, 2, 3, 4, 0, 5, 0, 4, 1, 5, 1, 6, 2, 7, 3, 4, 5, 6, 7]), (8, 8))


def propagate(x: list[float], dt: float) -> tuple[list[float], float, float, float]:
    """The state after ``dt`` (mid-point kinematics, module docstring; yaw wrapped to
    [-pi, pi)) and the NED velocity J(psi') nu at the end."""
    n, e, d, psi, u, v, w, r = x
    pm = psi + 0.5 * r * dt
    c, s = math.cos(pm), math.sin(pm)
    n += dt * (u * c - v * s)
    e += dt * (u * s + v * c)
    d += dt * w
    psi = wrap_angle(psi + dt * r)
    c1, s1 = math.cos(psi), math.sin(psi)
    return [n, e, d, psi, u, v, w, r], u * c1 - v * s1, u * s1 + v * c1, w


def fill_jacobian(F: np.ndarray, x: list[float], dt: float) -> None:
    """F = d f / d x of :func:`propagate` at ``x``; F's constant entries (identity diagonal,
    zeros) must already be set. Non-zero off-diagonal entries: dN'/d(psi, u, v, r),
    dE'/d(psi, u, v, r), dD'/dw = dt, dpsi'/dr = dt."""
    psi, u, v, r = x[3], x[4], x[5], x[7]
    pm = psi + 0.5 * r * dt
    c, s = math.cos(pm), math.sin(pm)
    ndot = u * c - v * s
    edot = u * s + v * c
    h = 0.5 * dt * dt
    F.put(F_INDEX, (-dt * edot, dt * c, -dt * s, -h * edot, dt * ndot, dt * s, dt * c, h * ndot, dt, dt))


@dataclass(frozen=True)
class ProcessNoiseModel:
    """Spectral densities of the model as variances (Python floats: a numpy scalar would make
    every per-sample operation of the fast filter several times slower).

    ``qa`` on u, v; ``qw`` on w; ``qr`` on r (white accelerations); ``qp`` and ``qy`` small
    random walks on the position and on the yaw (model error).
    """

    qa: float
    qw: float
    qr: float
    qp: float
    qy: float

    @classmethod
    def of(cls, pn: ProcessNoise) -> "ProcessNoiseModel":
        return cls(float(pn.acceleration) ** 2, float(pn.vertical_acceleration) ** 2,
                   float(pn.yaw_acceleration) ** 2, float(pn.position) ** 2, float(pn.yaw) ** 2)

    def fill(self, Q: np.ndarray, psi: float, dt: float) -> None:
        """Discrete Q for white acceleration on nu with psi frozen over dt.

        With G = blockdiag(Rz(psi), 1, 1) mapping nu to eta_dot and Qc = diag(qa, qa, qw, qr):
        Q_eta = G Qc G^T dt^3/3 + Q_rw dt, Q_eta,nu = G Qc dt^2/2, Q_nu = Qc dt.
        (G Qc G^T is diagonal because u and v share qa.)
        """
        qa, qw, qr = self.qa, self.qw, self.qr
        dt2 = dt * dt * 0.5
        dt3 = dt * dt * dt / 3.0
        c, s = math.cos(psi), math.sin(psi)
        pp = qa * dt3 + self.qp * dt
        a = qa * dt2
        ca, sa, w2, r2, adt = c * a, s * a, qw * dt2, qr * dt2, qa * dt
        Q.put(Q_INDEX, (pp, pp, qw * dt3 + self.qp * dt, qr * dt3 + self.qy * dt,
                        ca, ca, -sa, -sa, sa, sa, ca, ca, w2, w2, r2, r2, adt, adt, qw * dt, qr * dt))
