"""The fast navigation EKF: the only filter the product runs (SPEC section 6).

The EKF of :mod:`.model` (constant velocity over the 4-DOF state of Eq. 2) behind the gate
chain of :mod:`.gates`. The measurement model is linear, H = I: NavSts gives N, E, D, psi
directly and (u, v, w) from the DVL and r from the AHRS. The yaw residual is wrapped to
[-pi, pi), so crossing +-pi never makes a 2 pi innovation.

Measurement noise per channel: ``max(reported variance, sigma_floor**2)`` (NavSts
``position_variance`` and ``orientation_variance.yaw``; the velocities have no variance
field and use the floor). Process noise: :class:`.model.ProcessNoiseModel`.

Structure (what this implementation exploits; exact, not an approximation): F couples N, E
to (psi, u, v, r), psi to r and D to w; Q couples N, E with u, v, D with w and psi with r; H = I
and R is diagonal. Starting from P = R, P therefore stays block diagonal, with block
A = [N, E, psi, u, v, r] (6x6) and block B = [D, w] (2x2): the cross terms are exactly zero.
The filter keeps the 21 + 3 distinct entries of the two blocks as Python floats, forms
F P F^T over F's few non-zero entries, inverts S = P + R of block A by an unrolled Cholesky
factorisation (:func:`spd6_inv`) and updates with the H = I identities
K y = y - R S^-1 y and P = (I - K) P = R - R S^-1 R (symmetric by construction).

The test oracle: filterpy. The SPEC asks for "an EKF (filterpy)"; this filter is NOT filterpy
but the same EKF written out for the model's structure, because it is about 4x cheaper per
sample (``bench/navigation.py`` times it against filterpy's ``ExtendedKalmanFilter`` on the
same model in the same run). filterpy's ``KalmanFilter`` and ``ExtendedKalmanFilter``, and a
dense 8x8 numpy form, are kept in the tests (``test/unit/gnc/navigation/reference.py``) as
the oracles this filter must agree with: same verdicts, estimates within 1e-9, covariances
within a relative 1e-8, on the harsh-scenario stream.

Timing: a sample is fused at its own ``stamp`` (``header.stamp``), not at its arrival time,
so delayed WiFi messages are placed correctly; :meth:`NavigationFilter.estimate` predicts
the state to the control instant without touching the filter. After ``reinit_gap`` s
without an accepted fix the next valid fix re-initialises the filter.

One concept (the fast EKF step, its estimate and its bookkeeping); it is longer than most
modules because the step and the 6x6 inverse are written out entry by entry.
"""
from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from g500_onshore.geometry import wrap_angle as _wrap
from g500_onshore.records import NavSample

from ...params import NavFilterSettings, load_bridge
from .gates import FrozenCheck, JumpTracker, Reason, Verdict, component_d2, input_gate, sequence_gate
from .model import ProcessNoiseModel

__all__ = ["Estimate", "NavigationFilter", "spd6_inv"]

_PI = math.pi
_isfinite = math.isfinite
_cos, _sin = math.cos, math.sin
_sqrt = math.sqrt


class Estimate(NamedTuple):
    """The state predicted to ``stamp`` (the control instant).

    ``covariance`` is the diagonal of P in state order [N, E, D, psi, u, v, w, r];
    ``velocity_ned`` is J(psi) nu; ``age`` [s] is ``stamp`` minus the newest accepted
    sample's stamp; ``healthy`` is False when the newest fix is older than max_age, the stream
    is frozen, or the estimate is too uncertain; ``status`` says which.
    """

    stamp: float
    north: float
    east: float
    depth: float
    yaw: float
    u: float
    v: float
    w: float
    r: float
    velocity_ned: tuple[float, float, float]
    covariance: tuple[float, ...]
    age: float
    healthy: bool
    status: str

    @property
    def position(self) -> tuple[float, float, float]:
        return (self.north, self.east, self.depth)

    @property
    def body_velocity(self) -> tuple[float, float, float, float]:
        return (self.u, self.v, self.w, self.r)


_ACCEPTED = Reason.ACCEPTED
_verdict_of = Verdict._make     # tuple.__new__: a Verdict without the keyword-argument machinery
_estimate_of = Estimate._make

#: block A's state indices [N, E, psi, u, v, r] (block B is [D, w])
BLOCK_A = (0, 1, 3, 4, 5, 7)



def spd6_inv(s: tuple[float, ...]) -> tuple[float, ...] | None:
    """The upper triangle (row by row, 21 values) of S^-1 for a symmetric positive definite
    6x6 S given by its upper triangle: Cholesky S = L L^T, M = L^-1, S^-1 = M^T M, written
    out (no loops). None if S is not positive definite (a pivot <= 0, or NaN)."""
    (s00, s01, s02, s03, s04, s05, s11, s12, s13, s14, s15, s22, s23, s24, s25, s33, s34, s35, s44, s45, s55,) = s
    d = s00
    if not d > 0.0:
        return None
    l00 = _sqrt(d)
    i0 = 1.0 / l00
    l10 = (s01) * i0
    l20 = (s02) * i0
    l30 = (s03) * i0
    l40 = (s04) * i0
    l50 = (s05) * i0
    d = s11 - l10 * l10
    if not d > 0.0:
        return None
    l11 = _sqrt(d)
    i1 = 1.0 / l11
    l21 = (s12 - l20 * l10) * i1
    l31 = (s13 - l30 * l10) * i1
    l41 = (s14 - l40 * l10) * i1
    l51 = (s15 - l50 * l10) * i1
    d = s22 - l20 * l20 - l21 * l21
    if not d > 0.0:
        return None
    l22 = _sqrt(d)
    i2 = 1.0 / l22
    l32 = (s23 - l30 * l20 - l31 * l21) * i2
    l42 = (s24 - l40 * l20 - l41 * l21) * i2
    l52 = (s25 - l50 * l20 - l51 * l21) * i2
    d = s33 - l30 * l30 - l31 * l31 - l32 * l32
    if not d > 0.0:
        return None
    l33 = _sqrt(d)
    i3 = 1.0 / l33
    l43 = (s34 - l40 * l30 - l41 * l31 - l42 * l32) * i3
    l53 = (s35 - l50 * l30 - l51 * l31 - l52 * l32) * i3
    d = s44 - l40 * l40 - l41 * l41 - l42 * l42 - l43 * l43
    if not d > 0.0:
        return None
    l44 = _sqrt(d)
    i4 = 1.0 / l44
    l54 = (s45 - l50 * l40 - l51 * l41 - l52 * l42 - l53 * l43) * i4
    d = s55 - l50 * l50 - l51 * l51 - l52 * l52 - l53 * l53 - l54 * l54
    if not d > 0.0:
        return None
    l55 = _sqrt(d)
    i5 = 1.0 / l55
    m10 = -(l10 * i0) * i1
    m20 = -(l20 * i0 + l21 * m10) * i2
    m30 = -(l30 * i0 + l31 * m10 + l32 * m20) * i3
    m40 = -(l40 * i0 + l41 * m10 + l42 * m20 + l43 * m30) * i4
    m50 = -(l50 * i0 + l51 * m10 + l52 * m20 + l53 * m30 + l54 * m40) * i5
    m21 = -(l21 * i1) * i2
    m31 = -(l31 * i1 + l32 * m21) * i3
    m41 = -(l41 * i1 + l42 * m21 + l43 * m31) * i4
    m51 = -(l51 * i1 + l52 * m21 + l53 * m31 + l54 * m41) * i5
    m32 = -(l32 * i2) * i3
    m42 = -(l42 * i2 + l43 * m32) * i4
    m52 = -(l52 * i2 + l53 * m32 + l54 * m42) * i5
    m43 = -(l43 * i3) * i4
    m53 = -(l53 * i3 + l54 * m43) * i5
    m54 = -(l54 * i4) * i5
    return ((i0 * i0 + m10 * m10 + m20 * m20 + m30 * m30 + m40 * m40 + m50 * m50),
            (m10 * i1 + m20 * m21 + m30 * m31 + m40 * m41 + m50 * m51),
            (m20 * i2 + m30 * m32 + m40 * m42 + m50 * m52),
            (m30 * i3 + m40 * m43 + m50 * m53),
            (m40 * i4 + m50 * m54),
            (m50 * i5),
            (i1 * i1 + m21 * m21 + m31 * m31 + m41 * m41 + m51 * m51),
            (m21 * i2 + m31 * m32 + m41 * m42 + m51 * m52),
            (m31 * i3 + m41 * m43 + m51 * m53),
            (m41 * i4 + m51 * m54),
            (m51 * i5),
            (i2 * i2 + m32 * m32 + m42 * m42 + m52 * m52),
            (m32 * i3 + m42 * m43 + m52 * m53),
            (m42 * i4 + m52 * m54),
            (m52 * i5),
            (i3 * i3 + m43 * m43 + m53 * m53),
            (m43 * i4 + m53 * m54),
            (m53 * i5),
            (i4 * i4 + m54 * m54),
            (m54 * i5),
            (i5 * i5))



class NavigationFilter:
    """Gated EKF over :class:`~g500_onshore.records.NavSample` (module docstring)."""

    def __init__(self, settings: NavFilterSettings | None = None) -> None:
        self.settings = settings if settings is not None else load_bridge().navigation
        f = self.settings.sigma_floor
        # Python floats throughout (a numpy scalar from the settings would make every per-sample
        # operation several times slower)
        self._floor2 = tuple(float(x) ** 2 for x in (f.north, f.east, f.depth, f.yaw, f.velocity, f.velocity,
                                                     f.velocity, f.yaw_rate))
        self._qn = ProcessNoiseModel.of(self.settings.process_noise)
        self._rl: list[float] = []   # diagonal of R (Python floats)
        self._pv_seen: Any = None    # variance tuples R was last built from (identity cache)
        self._ov_seen: Any = None
        self._ignored_seen = 0
        self.reset()

    # ------------------------------------------------------------------ state

    def reset(self) -> None:
        """Forget everything: the next valid sample initialises the filter."""
        s = self.settings
        self._init = False
        self._t = math.nan             # filter time = stamp of the newest accepted sample
        self._xl: list[float] = [0.0] * 8   # the filter state as Python floats
        # P: upper triangles of block A = [N, E, psi, u, v, r] (21) and block B = [D, w] (3),
        # row by row
        self._pa: tuple[float, ...] = (0.0,) * 21
        self._pb: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._frozen = FrozenCheck(math.inf if s.frozen_after is None else s.frozen_after)
        self._jumps = JumpTracker(s.reinit_after, s.reinit_consistency)
        self._counts = {r: 0 for r in Reason.ACCEPTANCES + Reason.REJECTIONS}
        self._last_reason: str | None = None
        self._d2_sum = 0.0
        self._d2_n = 0
        self._d2_max = 0.0
        self._d2_last = math.nan
        self._yaw_innov_last = math.nan
        self._variance_ignored = 0

    @property
    def initialised(self) -> bool:
        return self._init

    @property
    def last_stamp(self) -> float:
        """Stamp of the newest accepted sample (NaN before the first)."""
        return self._t

    @property
    def state(self) -> tuple[float, ...]:
        """x at :attr:`last_stamp` (state order [N, E, D, psi, u, v, w, r])."""
        return tuple(self._xl)

    @property
    def covariance(self) -> np.ndarray:
        """A copy of P at :attr:`last_stamp` (8x8, state order), from its blocks
        A = [N, E, psi, u, v, r] and B = [D, w] (module docstring, "Structure")."""
        P = np.zeros((8, 8))
        k = 0
        pa = self._pa
        for i in range(6):
            for j in range(i, 6):
                P[BLOCK_A[i], BLOCK_A[j]] = P[BLOCK_A[j], BLOCK_A[i]] = pa[k]
                k += 1
        P[2, 2], P[2, 6], P[6, 6] = self._pb
        P[6, 2] = P[2, 6]
        return P

    def health(self) -> dict[str, Any]:
        """Counters and innovation statistics (for diagnostics and EKF-health topics)."""
        c = self._counts
        rejected = {r: c[r] for r in Reason.REJECTIONS}
        accepted = sum(c[r] for r in Reason.ACCEPTANCES)
        return {
            "initialised": self._init,
            "accepted": accepted,
            "rejected": rejected,
            "rejected_total": sum(rejected.values()),
            "initialisations": c[Reason.INITIALISED],
            "reinit_jump": c[Reason.REINIT_JUMP],
            "reinit_gap": c[Reason.REINIT_GAP],
            "reinit_numeric": c[Reason.REINIT_NUMERIC],
            "last_stamp": self._t,
            "last_reason": self._last_reason,
            "frozen": self._frozen.frozen,
            "pending_jump": self._jumps.count,
            "variance_ignored": self._variance_ignored,
            "innovation": {
                "count": self._d2_n,
                "mean_d2": self._d2_sum / self._d2_n if self._d2_n else math.nan,
                "max_d2": self._d2_max,
                "last_d2": self._d2_last,
                "last_yaw": self._yaw_innov_last,
                "gate_d2": self.settings.gate_threshold,
            },
        }

    # ------------------------------------------------------------------ update

    def _verdict(self, accepted: bool, reason: str, d2: float = math.nan) -> Verdict:
        self._counts[reason] += 1
        self._last_reason = reason
        return Verdict(accepted, reason, d2)

    def _set_noise(self, smp: NavSample) -> None:
        """R (diagonal) from ``smp``'s variances: ``max(reported, floor**2)``; an infinite or
        NaN variance is ignored (the floor is used) and counted. The tuples are remembered: a
        simulator or a converter hands over the same tuple objects sample after sample, and
        then R and the count of ignored variances per sample are those of the previous one
        (tuples only: they cannot change in place)."""
        pv = smp.position_variance
        ov = smp.orientation_variance
        fl = self._floor2
        rl = list(fl)
        ignored = 0
        for i, rv in enumerate((pv[0], pv[1], pv[2], ov[2])):
            if rv > fl[i]:
                if rv == math.inf:
                    ignored += 1
                else:
                    rl[i] = float(rv)
            elif rv != rv:   # NaN
                ignored += 1
        if type(pv) is tuple and type(ov) is tuple:     # immutable: safe to remember by identity
            self._pv_seen, self._ov_seen = pv, ov
        else:
            self._pv_seen = self._ov_seen = None
        self._ignored_seen = ignored
        self._rl = rl

    def _initialise(self, smp: NavSample, zl: list[float]) -> None:
        """x = z, P = R at the sample's stamp."""
        rn, re, rd, ry, ru, rv, rw, rr = self._rl
        self._pa = (rn, 0.0, 0.0, 0.0, 0.0, 0.0, re, 0.0, 0.0, 0.0, 0.0, ry, 0.0, 0.0, 0.0, ru, 0.0, 0.0, rv, 0.0, rr)
        self._pb = (rd, 0.0, rw)
        self._xl = [float(v) for v in zl]
        self._t = smp.stamp
        self._init = True
        self._jumps.clear()

    def update(self, sample: NavSample, now: float) -> Verdict:
        """Gate ``sample`` (received at ``now``) and fuse it at ``sample.stamp``."""
        s = self.settings
        smp = sample
        reason = input_gate(smp, now, s)
        if reason is not None:
            return self._verdict(False, reason)
        t = smp.stamp
        init = self._init
        if init:
            t_last = self._t
            reason = sequence_gate(t, t_last, s)
            if reason is not None:
                return self._verdict(False, reason)
        if s.frozen_after is not None and self._frozen.update(smp):
            return self._verdict(False, Reason.FROZEN)
        if smp.position_variance is not self._pv_seen or smp.orientation_variance is not self._ov_seen:
            self._set_noise(smp)
        self._variance_ignored += self._ignored_seen
        zl = [smp.north, smp.east, smp.depth, _wrap(smp.yaw), smp.u, smp.v, smp.w, smp.r]     # z, yaw wrapped
        if not init:
            self._initialise(smp, zl)
            return self._verdict(True, Reason.INITIALISED)
        dt = t - t_last
        if dt > s.reinit_gap:
            self._initialise(smp, zl)
            return self._verdict(True, Reason.REINIT_GAP)
        return self._fuse(smp, zl, t, dt)

    def _outlier(self, smp: NavSample, zl: list[float], d2: float) -> Verdict:
        if self._jumps.outlier(smp):
            self._initialise(smp, zl)
            return self._verdict(True, Reason.REINIT_JUMP, d2)
        return self._verdict(False, Reason.OUTLIER, d2)

    def _accepted(self, t: float, d2: float) -> Verdict:
        self._t = t
        self._d2_sum += d2
        self._d2_n += 1
        if d2 > self._d2_max:
            self._d2_max = d2
        self._counts[_ACCEPTED] += 1
        self._last_reason = _ACCEPTED
        return _verdict_of((True, _ACCEPTED, d2))

    def _fuse(self, smp: NavSample, zl: list[float], t: float, dt: float) -> Verdict:
        """Predict to ``t`` and update: the full EKF written out for this
        model's sparsity (module docstring, "Structure"): the blocks A = [N, E, psi, u, v, r]
        and B = [D, w] of P, F P F^T over F's few non-zero entries, S^-1 of block A by
        :func:`spd6_inv`, x = z - R S^-1 y and P = R - R S^-1 R (= (I - K) P for H = I)."""
        n, e, d, psi, u, v, w, r = self._xl
        # ---- predict to the sample's own stamp: x = f(x) (mid-point kinematics), P = F P F^T + Q
        pm = psi + 0.5 * r * dt
        c, sn = _cos(pm), _sin(pm)
        ndot = u * c - v * sn
        edot = u * sn + v * c
        xp0 = n + dt * ndot
        xp1 = e + dt * edot
        xp2 = d + dt * w
        xp3 = _wrap(psi + dt * r)
        dt2 = dt * dt * 0.5
        # F's non-zero off-diagonal entries (model.fill_jacobian): rows N, E over (psi, u, v, r)
        ay, au, av, ar = -dt * edot, dt * c, -dt * sn, -dt2 * edot
        by, bu, bv, br = dt * ndot, dt * sn, dt * c, dt2 * ndot
        (nn, ne, ny, nu, nv, nr, ee, ey, eu, ev, er, yy, yu, yv, yr, uu, uv, ur, vv, vr, rr) = self._pa
        # M = F P (rows N, E, psi; the others are P's)
        mnn = nn + ay * ny + au * nu + av * nv + ar * nr
        mne = ne + ay * ey + au * eu + av * ev + ar * er
        mny = ny + ay * yy + au * yu + av * yv + ar * yr
        mnu = nu + ay * yu + au * uu + av * uv + ar * ur
        mnv = nv + ay * yv + au * uv + av * vv + ar * vr
        mnr = nr + ay * yr + au * ur + av * vr + ar * rr
        mee = ee + by * ey + bu * eu + bv * ev + br * er
        mey = ey + by * yy + bu * yu + bv * yv + br * yr
        meu = eu + by * yu + bu * uu + bv * uv + br * ur
        mev = ev + by * yv + bu * uv + bv * vv + br * vr
        mer = er + by * yr + bu * ur + bv * vr + br * rr
        myy = yy + dt * yr
        myr = yr + dt * rr
        # process noise (ProcessNoiseModel.fill)
        qn = self._qn
        qa, qw, qr, qp = qn.qa, qn.qw, qn.qr, qn.qp
        dt3 = dt * dt * dt / 3.0
        a = qa * dt2
        ca, sa = _cos(psi) * a, _sin(psi) * a
        pp = qa * dt3 + qp * dt
        # P' = M F^T + Q, block A
        nn = mnn + ay * mny + au * mnu + av * mnv + ar * mnr + pp
        ne = mne + by * mny + bu * mnu + bv * mnv + br * mnr
        ee = mee + by * mey + bu * meu + bv * mev + br * mer + pp
        ny = mny + dt * mnr
        ey = mey + dt * mer
        yy = myy + dt * myr + qr * dt3 + qn.qy * dt
        nu, nv, nr = mnu + ca, mnv - sa, mnr
        eu, ev, er = meu + sa, mev + ca, mer
        yu, yv, yr = yu + dt * ur, yv + dt * vr, myr + qr * dt2
        adt = qa * dt
        uu += adt
        vv += adt
        rr += qr * dt
        # block B = [D, w]
        dd, dw, ww = self._pb
        dd += dt * (2.0 * dw + dt * ww) + qw * dt3 + qp * dt
        dw += dt * ww + qw * dt2
        ww += qw * dt

        # ---- chi-square gate on the N, E, D innovation: d2 = y^T S^-1 y, S = P_pos + R_pos
        # (N, E and D are uncorrelated: block A and block B)
        rn, re, rd, ry, ru, rv, rw, rrr = self._rl
        y0, y1, y2 = zl[0] - xp0, zl[1] - xp1, zl[2] - xp2
        sa_, sb_, sd_ = nn + rn, ne, ee + re
        det = sa_ * sd_ - sb_ * sb_
        sdd = dd + rd
        if det > 0.0 and sdd > 0.0:
            d2 = (y0 * (sd_ * y0 - sb_ * y1) + y1 * (sa_ * y1 - sb_ * y0)) / det + y2 * y2 / sdd
        else:
            d2 = math.inf
        self._d2_last = d2
        if not d2 <= self.settings.gate_threshold:      # also catches NaN; nothing changed yet
            return self._outlier(smp, zl, d2)

        # ---- update (yaw residual wrapped)
        dyaw = _wrap(zl[3] - xp3)
        si = spd6_inv((nn + rn, ne, ny, nu, nv, nr, ee + re, ey, eu, ev, er, yy + ry, yu, yv, yr,
                        uu + ru, uv, ur, vv + rv, vr, rr + rrr))
        sww = ww + rw
        detb = sdd * sww - dw * dw
        if si is None or not detb > 0.0:          # S not positive definite: numerically lost
            zl[3] = xp3 + dyaw
            self._initialise(smp, zl)
            return self._verdict(True, Reason.REINIT_NUMERIC, d2)
        (i00, i01, i02, i03, i04, i05, i11, i12, i13, i14, i15, i22, i23, i24, i25, i33, i34, i35, i44, i45,
         i55) = si
        y3, y4, y5, y6, y7 = dyaw, zl[4] - u, zl[5] - v, zl[6] - w, zl[7] - r
        # q = S^-1 y (block A in the order N, E, psi, u, v, r)
        q0 = i00 * y0 + i01 * y1 + i02 * y3 + i03 * y4 + i04 * y5 + i05 * y7
        q1 = i01 * y0 + i11 * y1 + i12 * y3 + i13 * y4 + i14 * y5 + i15 * y7
        q2 = i02 * y0 + i12 * y1 + i22 * y3 + i23 * y4 + i24 * y5 + i25 * y7
        q3 = i03 * y0 + i13 * y1 + i23 * y3 + i33 * y4 + i34 * y5 + i35 * y7
        q4 = i04 * y0 + i14 * y1 + i24 * y3 + i34 * y4 + i44 * y5 + i45 * y7
        q5 = i05 * y0 + i15 * y1 + i25 * y3 + i35 * y4 + i45 * y5 + i55 * y7
        ib = 1.0 / detb
        jdd, jdw, jww = sww * ib, -dw * ib, sdd * ib      # S_B^-1
        qd = jdd * y2 + jdw * y6
        qw_ = jdw * y2 + jww * y6
        # ---- gate on yaw, DVL velocities and yaw rate, one by one: a spike whose position looks
        # right is an outlier too (nothing has changed yet)
        d2r = component_d2(dyaw, y4, y5, y6, y7, yy + ry, uu + ru, vv + rv, ww + rw, rr + rrr)
        if not d2r <= self.settings.gate_threshold_component:
            return self._outlier(smp, zl, d2r)
        self._jumps.clear()
        self._yaw_innov_last = dyaw
        # x = x' + K y = x' + y - R S^-1 y
        yaw = xp3 + y3 - ry * q2
        if not -_PI <= yaw < _PI:
            yaw = _wrap(yaw)
        self._xl = [xp0 + y0 - rn * q0, xp1 + y1 - re * q1, xp2 + y2 - rd * qd, yaw,
                    u + y4 - ru * q3, v + y5 - rv * q4, w + y6 - rw * qw_, r + y7 - rrr * q5]
        # P = R - R S^-1 R
        self._pa = (rn - rn * rn * i00, -rn * re * i01, -rn * ry * i02, -rn * ru * i03, -rn * rv * i04,
                    -rn * rrr * i05, re - re * re * i11, -re * ry * i12, -re * ru * i13, -re * rv * i14,
                    -re * rrr * i15, ry - ry * ry * i22, -ry * ru * i23, -ry * rv * i24, -ry * rrr * i25,
                    ru - ru * ru * i33, -ru * rv * i34, -ru * rrr * i35, rv - rv * rv * i44, -rv * rrr * i45,
                    rrr - rrr * rrr * i55)
        self._pb = (rd - rd * rd * jdd, -rd * rw * jdw, rw - rw * rw * jww)
        return self._accepted(t, d2)

    # ------------------------------------------------------------------ estimate

    def estimate(self, now: float) -> Estimate | None:
        """The state predicted to ``now`` (the filter is not modified); None before the first fix.

        ``now`` before the newest fix (a stamp slightly ahead of the clock, within
        ``future_tolerance``) predicts backwards; the covariance then grows with |dt| too.
        The covariance is the diagonal of F P F^T + Q(|dt|), written out for the sparse F of
        :func:`.model.fill_jacobian` (no 8x8 products).
        """
        if not self._init:
            return None
        s = self.settings
        finite_now = _isfinite(now)
        dt = now - self._t if finite_now else 0.0
        n, e, d, psi, u, v, w, r = self._xl
        pm = psi + 0.5 * r * dt
        c, sn = _cos(pm), _sin(pm)
        ndot = u * c - v * sn
        edot = u * sn + v * c
        psi1 = _wrap(psi + dt * r)
        c1, s1 = _cos(psi1), _sin(psi1)
        xs = (n + dt * ndot, e + dt * edot, d + dt * w, psi1)
        # diag(F P F^T): rows N, E have F = 1 on the diagonal and (psi, u, v, r) entries; D, psi
        # one dt each; u, v, w, r the identity.
        (p00, p01, p03, p04, p05, p07, p11, p13, p14, p15, p17, p33, p34, p35, p37, p44, p45, p47, p55, p57,
         p77) = self._pa
        p22, p26, p66 = self._pb
        h = 0.5 * dt * dt
        a3, a4, a5, a7 = -dt * edot, dt * c, -dt * sn, -h * edot      # dN'/d(psi, u, v, r)
        b3, b4, b5, b7 = dt * ndot, dt * sn, dt * c, h * ndot         # dE'/d(psi, u, v, r)
        cov0 = (p00 + a3 * a3 * p33 + a4 * a4 * p44 + a5 * a5 * p55 + a7 * a7 * p77
                + 2.0 * (a3 * p03 + a4 * p04 + a5 * p05 + a7 * p07 + a3 * a4 * p34 + a3 * a5 * p35
                         + a3 * a7 * p37 + a4 * a5 * p45 + a4 * a7 * p47 + a5 * a7 * p57))
        cov1 = (p11 + b3 * b3 * p33 + b4 * b4 * p44 + b5 * b5 * p55 + b7 * b7 * p77
                + 2.0 * (b3 * p13 + b4 * p14 + b5 * p15 + b7 * p17 + b3 * b4 * p34 + b3 * b5 * p35
                         + b3 * b7 * p37 + b4 * b5 * p45 + b4 * b7 * p47 + b5 * b7 * p57))
        cov2 = p22 + dt * (2.0 * p26 + dt * p66)
        cov3 = p33 + dt * (2.0 * p37 + dt * p77)
        # diagonal of the process noise over |dt| (ProcessNoiseModel.fill)
        adt = abs(dt)
        qn = self._qn
        qa, qw, qr = qn.qa, qn.qw, qn.qr
        dt3 = adt * adt * adt / 3.0
        qp = qn.qp * adt
        cov = (cov0 + qa * dt3 + qp, cov1 + qa * dt3 + qp, cov2 + qw * dt3 + qp,
               cov3 + qr * dt3 + qn.qy * adt, p44 + qa * adt, p55 + qa * adt,
               p66 + qw * adt, p77 + qr * adt)
        age = (dt if dt > 0.0 else 0.0) if finite_now else math.inf
        ch = cov[0] + cov[1]
        if self._frozen.frozen:
            healthy, status = False, "frozen stream"
        elif not age <= s.max_age:
            healthy, status = False, f"stale: newest fix {age:.2f} s old (> {s.max_age:g} s)"
        elif not _isfinite(xs[0] + xs[1] + xs[2] + xs[3] + u + v + w + r + ch + cov[2] + cov[3] + cov[4]
                           + cov[5] + cov[6] + cov[7]):
            healthy, status = False, "filter diverged (non-finite state)"
        else:
            sigma_h = math.sqrt(max(cov[0], 0.0) + max(cov[1], 0.0))
            if sigma_h > s.max_position_sigma:
                healthy, status = False, (f"uncertain: position sigma {sigma_h:.2f} m "
                                          f"(> {s.max_position_sigma:g} m)")
            else:
                healthy, status = True, "ok"
        return _estimate_of((now, xs[0], xs[1], xs[2], psi1, u, v, w, r,
                             (u * c1 - v * s1, u * s1 + v * c1, w), cov, age, healthy, status))


