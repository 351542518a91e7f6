"""Girona500 thrusters: configuration matrix, allocation, saturation, force <-> setpoint.

Article Section 2.2, Eq. 5-6: the body wrench tau = [X, Y, Z, N] is ``tau = T f`` with T the
4x5 thrust configuration matrix (rows X, Y, Z, N; columns surge port, surge starboard, heave
bow, heave stern, sway) and f the five thruster forces [N].

Conventions used throughout this module
---------------------------------------
* A thruster force f_i and its setpoint s_i have the same sign. T's -1 entries make a
  *negative* force (and so a negative setpoint) on the surge / heave thrusters push the
  vehicle forward / down, as on Girona500.
* ``max_positive`` (95.122 N) and ``max_negative`` (104.659 N) are *magnitudes*: thruster i
  can deliver ``-max_negative <= f_i <= max_positive``. ``lower`` / ``upper`` give the same
  bounds as signed numbers.
* Force -> setpoint is COLA2's Girona500 5th-order polynomial of |f| for each sign (SPEC 4),
  s = sign(f) (c0 + c1|f| + ... + c5|f|^5), with f = 0 -> s = 0 (|f| <= ``zero_force``, 1 uN,
  counts as zero, so round-off in the allocation never produces the polynomial's c0 ~ 0.047
  offset on an idle thruster), and |f| >= max -> |s| = 1.
* Setpoint -> force is the inverse: a dense monotonic table of the polynomial on [0, max]
  inverted with ``np.interp``. The polynomial's constant term c0 is a dead band: setpoints
  with |s| <= c0 give no force. The table's last point is pinned to (s = 1, f = max) so that
  +-1 gives exactly the documented maximum force (the polynomial reaches 1.00001 there).
  Setpoints outside [-1, 1] are clipped, as the vehicle does.

Saturation (allocation)
-----------------------
``allocate`` computes the minimum-norm forces f = pinv(T) tau (T has full row rank). When a
force exceeds its limit, the default mode ``"scale"`` multiplies the whole force vector by the
largest factor that brings every thruster within its limit: the achieved wrench is then
``scale * tau``, i.e. the commanded direction is kept and only its magnitude shrinks. The
optional mode ``"priority"`` keeps the heave and yaw part (Z, N) whole and scales the surge /
sway part (X, Y) first (if Z, N alone do not fit, they are scaled uniformly and X, Y get
nothing); it favours depth and heading holding over speed. Either way the result reports
``saturated`` and the factor used: a thruster is never silently clipped.
"""
from __future__ import annotations

import math
from bisect import bisect_left
from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..params import ParameterError, ThrusterParams, ThrusterPolynomial

__all__ = ["ThrusterModel", "Allocation", "SATURATION_MODES", "shared_thruster_model"]

#: Saturation handling modes of :meth:`ThrusterModel.allocate` (see the module docstring).
SATURATION_MODES = ("scale", "priority")

_TABLE_POINTS = 8001


@dataclass(frozen=True)
class Allocation:
    """Result of :meth:`ThrusterModel.allocate`.

    ``forces`` (5,) [N] and ``setpoints`` (5,) in [-1, 1] per thruster (Girona500 order);
    ``saturated`` True when the requested wrench did not fit the thruster limits;
    ``scale``: in mode ``"scale"`` the factor applied to the whole force vector (1.0 unless
    saturated), in mode ``"priority"`` the factor applied to the surge/sway part;
    ``priority_scale``: the factor applied to the heave/yaw part (always 1.0 in mode
    ``"scale"``, where ``scale`` covers everything);
    ``wrench_requested`` / ``wrench_achieved`` (4,) [X, Y, Z, N] = the input and T @ forces.
    """

    forces: np.ndarray
    setpoints: np.ndarray
    saturated: bool
    scale: float
    wrench_requested: np.ndarray
    wrench_achieved: np.ndarray
    priority_scale: float = 1.0
    mode: str = "scale"


def _as_vector(name: str, value: ArrayLike, n: int) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {value!r}") from exc
    if a.ndim == 0 and n == 1:
        a = a.reshape(1)
    if a.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {a.tolist()}")
    return a


def _as_array(name: str, value: ArrayLike) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {value!r}") from exc
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite (no NaN/inf)")
    return a


class ThrusterModel:
    """Girona500's five thrusters (Eq. 5-6) with COLA2's force <-> setpoint curves.

    ``params`` is ``params.load_vehicle().thrusters``. ``saturation`` selects the allocation's
    saturation handling (``"scale"``, the default, keeps the wrench direction; ``"priority"``
    keeps heave and yaw and scales surge/sway first).
    """

    #: |f| at or below this [N] is treated as zero force (setpoint 0).
    zero_force = 1e-6

    def __init__(self, params: ThrusterParams, *, saturation: str = "scale") -> None:
        if saturation not in SATURATION_MODES:
            raise ParameterError("thrusters.saturation",
                                 f"must be one of {', '.join(SATURATION_MODES)}, got {saturation!r}")
        self.params = params
        self.saturation = saturation
        self.names: tuple[str, ...] = tuple(params.names)
        T = np.array(params.matrix, dtype=float)
        if T.shape != (4, len(self.names)) or not np.all(np.isfinite(T)):
            raise ParameterError("vehicle.thrusters.configuration_matrix",
                                 f"must be a finite 4x{len(self.names)} matrix, got shape {T.shape}")
        if np.linalg.matrix_rank(T) != 4:
            raise ParameterError("vehicle.thrusters.configuration_matrix",
                                 "must have full row rank 4 (every DOF actuated)")
        self.T: np.ndarray = T
        T.setflags(write=False)
        P = np.linalg.pinv(T)
        P[np.abs(P) < 1e-12 * np.abs(P).max()] = 0.0   # exact zeros where T is block-structured
        self.T_pinv: np.ndarray = P
        P.setflags(write=False)
        self.max_positive: float = float(params.positive.max_force)
        self.max_negative: float = float(params.negative.max_force)
        n = len(self.names)
        self.upper = np.full(n, self.max_positive)
        self.lower = np.full(n, -self.max_negative)
        self.upper.setflags(write=False)
        self.lower.setflags(write=False)
        self._pos_c = self._check_poly("positive", params.positive)
        self._neg_c = self._check_poly("negative", params.negative)
        self._pos_s, self._pos_f = self._table(self._pos_c, self.max_positive)
        self._neg_s, self._neg_f = self._table(self._neg_c, self.max_negative)
        # Plain-Python copies for the per-cycle paths (5-element numpy ops cost ~us each).
        self._P_rows = tuple(tuple(row) for row in P.tolist())
        self._T_rows = tuple(tuple(row) for row in T.tolist())
        self._pos_cl = tuple(self._pos_c.tolist())
        self._neg_cl = tuple(self._neg_c.tolist())
        self._pos_sl, self._pos_fl = self._pos_s.tolist(), self._pos_f.tolist()
        self._neg_sl, self._neg_fl = self._neg_s.tolist(), self._neg_f.tolist()

    # ------------------------------------------------------------------ curves
    @staticmethod
    def _check_poly(key: str, poly: ThrusterPolynomial) -> np.ndarray:
        c = np.array(poly.coefficients, dtype=float)
        f = np.linspace(0.0, poly.max_force, _TABLE_POINTS)
        s = np.polynomial.polynomial.polyval(f, c)
        if c[0] < 0.0 or c[0] >= 1.0:
            raise ParameterError(f"vehicle.thrusters.{key}.coefficients",
                                 f"c0 (dead band) must be in [0, 1), got {c[0]}")
        if np.any(np.diff(s) <= 0.0):
            raise ParameterError(f"vehicle.thrusters.{key}.coefficients",
                                 f"setpoint polynomial must increase on [0, {poly.max_force}] N")
        if abs(s[-1] - 1.0) > 0.01:
            raise ParameterError(f"vehicle.thrusters.{key}.max_force",
                                 f"polynomial gives setpoint {s[-1]:.4f} at max_force, expected 1")
        return c

    @staticmethod
    def _table(c: np.ndarray, fmax: float) -> tuple[np.ndarray, np.ndarray]:
        f = np.linspace(0.0, fmax, _TABLE_POINTS)
        s = np.polynomial.polynomial.polyval(f, c)
        keep = (f > 0.0) & (f < fmax) & (s < 1.0)
        # (0, 0), the dead band edge (c0 at 0+ N), the curve, and (1, fmax) pinned.
        head_s, head_f = ([0.0, c[0]], [0.0, 0.0]) if c[0] > 0.0 else ([0.0], [0.0])
        s_tab = np.concatenate((head_s, s[keep], [1.0]))
        f_tab = np.concatenate((head_f, f[keep], [fmax]))
        return s_tab, f_tab

    def _f2s(self, f: float) -> float:
        """One force [N] -> setpoint (scalar path of :meth:`force_to_setpoint`)."""
        if f > self.zero_force:
            if f >= self.max_positive:
                return 1.0
            c = self._pos_cl
        elif f < -self.zero_force:
            if f <= -self.max_negative:
                return -1.0
            c = self._neg_cl
        else:
            return 0.0
        a = abs(f)
        s = c[0] + a * (c[1] + a * (c[2] + a * (c[3] + a * (c[4] + a * c[5]))))
        s = 1.0 if s > 1.0 else s
        return s if f > 0.0 else -s

    def _s2f(self, s: float) -> float:
        """One setpoint -> force [N] (scalar path of :meth:`setpoint_to_force`)."""
        if s > 0.0:
            xs, fs = self._pos_sl, self._pos_fl
        elif s < 0.0:
            xs, fs = self._neg_sl, self._neg_fl
        else:
            return 0.0
        a = abs(s)
        if a >= 1.0:
            f = fs[-1]
        else:
            i = bisect_left(xs, a)          # xs[i-1] < a <= xs[i], i >= 1 since a > 0 = xs[0]
            s0, s1 = xs[i - 1], xs[i]
            f = fs[i - 1] + (fs[i] - fs[i - 1]) * (a - s0) / (s1 - s0)
        return f if s > 0.0 else -f

    def force_to_setpoint(self, forces: ArrayLike) -> np.ndarray:
        """Thruster forces [N] -> setpoints in [-1, 1] (COLA2 polynomial by sign; 0 -> 0).

        Any shape; NaN/inf raise ValueError.
        """
        f = _as_array("forces", forces)
        a = np.abs(f)
        sp = np.polynomial.polynomial.polyval(np.minimum(a, self.max_positive), self._pos_c)
        sn = np.polynomial.polynomial.polyval(np.minimum(a, self.max_negative), self._neg_c)
        s = np.where(f > 0.0, sp, -sn)
        s = np.where(a <= self.zero_force, 0.0, s)
        s = np.where((f > 0.0) & (a >= self.max_positive), 1.0, s)
        s = np.where((f < 0.0) & (a >= self.max_negative), -1.0, s)
        return np.clip(s, -1.0, 1.0)

    def setpoint_to_force(self, setpoints: ArrayLike) -> np.ndarray:
        """Setpoints -> thruster forces [N] (inverse of :meth:`force_to_setpoint`).

        Monotonic; |s| <= c0 is the dead band (0 N); +-1 gives the maximum forces; values
        outside [-1, 1] are clipped. Any shape; NaN/inf raise ValueError.
        """
        s = np.clip(_as_array("setpoints", setpoints), -1.0, 1.0)
        a = np.abs(s)
        fp = np.interp(a, self._pos_s, self._pos_f)
        fn = np.interp(a, self._neg_s, self._neg_f)
        return np.where(s > 0.0, fp, np.where(s < 0.0, -fn, 0.0))

    # ------------------------------------------------------------------ wrench
    def wrench_from_forces(self, forces: ArrayLike) -> np.ndarray:
        """tau = T f (Eq. 5) [X, Y, Z, N]."""
        return self.T @ _as_vector("forces", forces, len(self.names))

    def wrench_from_setpoints(self, setpoints: ArrayLike) -> np.ndarray:
        """The body wrench [X, Y, Z, N] that five setpoints produce: T @ setpoint_to_force(s)."""
        s = _as_vector("setpoints", setpoints, len(self.names)).tolist()
        s2f = self._s2f
        f = [s2f(x) for x in s]
        return np.array([sum(t * fi for t, fi in zip(row, f)) for row in self._T_rows])

    def wrench_tuple_from_setpoints(self, setpoints: Sequence[float]) -> tuple[float, float, float, float]:
        """Fast path of :meth:`wrench_from_setpoints` for simulators: plain floats in and out.

        ``setpoints`` must hold 5 finite numbers (checked); values outside [-1, 1] are clipped.
        """
        if len(setpoints) != len(self.names):
            raise ValueError(f"setpoints must have {len(self.names)} values, got {len(setpoints)}")
        try:
            sl = [float(x) for x in setpoints]
        except (TypeError, ValueError) as exc:
            raise ValueError(f"setpoints must be numbers, got {setpoints!r}") from exc
        if not all(math.isfinite(x) for x in sl):
            raise ValueError(f"setpoints must be finite, got {sl}")
        return self.wrench_tuple_unchecked(sl)

    def wrench_tuple_unchecked(self, setpoints: Sequence[float]) -> tuple[float, float, float, float]:
        """:meth:`wrench_tuple_from_setpoints` for callers whose setpoints are already checked
        (5 finite floats, e.g. those a :class:`~g500_onshore.vehicle.cola2.SetpointWatchdog`
        accepted): no validation; T @ f written out for the 5 thrusters."""
        # _s2f of each setpoint, in one loop
        f = []
        ps, pf, ns, nf = self._pos_sl, self._pos_fl, self._neg_sl, self._neg_fl
        for s in setpoints:
            if s > 0.0:
                xs, fs, a = ps, pf, s
            elif s < 0.0:
                xs, fs, a = ns, nf, -s
            else:
                f.append(0.0)
                continue
            if a >= 1.0:
                fa = fs[-1]
            else:
                i = bisect_left(xs, a)          # xs[i-1] < a <= xs[i]
                s0 = xs[i - 1]
                fa = fs[i - 1] + (fs[i] - fs[i - 1]) * (a - s0) / (xs[i] - s0)
            f.append(fa if s > 0.0 else -fa)
        if len(f) != 5:
            return tuple(sum(t * fi for t, fi in zip(row, f)) for row in self._T_rows)  # type: ignore[return-value]
        f0, f1, f2, f3, f4 = f
        (a0, a1, a2, a3, a4), (b0, b1, b2, b3, b4), (c0, c1, c2, c3, c4), (d0, d1, d2, d3, d4) = self._T_rows
        # same summation order as sum(t * f for t, f in zip(row, f)) (0 + t0 f0 + t1 f1 + ...)
        return (a0 * f0 + a1 * f1 + a2 * f2 + a3 * f3 + a4 * f4,
                b0 * f0 + b1 * f1 + b2 * f2 + b3 * f3 + b4 * f4,
                c0 * f0 + c1 * f1 + c2 * f2 + c3 * f3 + c4 * f4,
                d0 * f0 + d1 * f1 + d2 * f2 + d3 * f3 + d4 * f4)

    def _uniform_scale(self, f: Sequence[float]) -> float:
        """Largest factor in (0, 1] that brings every force within [-max_negative, max_positive]."""
        scale = 1.0
        hi, lo = self.max_positive, -self.max_negative
        for fi in f:
            if fi > hi:
                scale = min(scale, hi / fi)
            elif fi < lo:
                scale = min(scale, lo / fi)
        return scale

    def allocate(self, wrench: ArrayLike, *, saturation: str | None = None) -> Allocation:
        """Body wrench [X, Y, Z, N] -> thruster forces and setpoints (Eq. 5-6).

        Minimum-norm f = pinv(T) tau, then saturation handling as in the module docstring
        (``saturation`` overrides the model's mode for this call). A non-finite or
        wrongly-shaped wrench raises ValueError. Plain-Python arithmetic inside (~10 us).
        """
        mode = self.saturation if saturation is None else saturation
        if mode not in SATURATION_MODES:
            raise ValueError(f"saturation must be one of {', '.join(SATURATION_MODES)}, got {mode!r}")
        if isinstance(wrench, np.ndarray) and wrench.shape == (4,) and wrench.dtype == float:
            wl = wrench.tolist()
        else:
            wl = _as_vector("wrench", wrench, 4).tolist()
        f, sp, saturated, scale, pscale = self._allocate(wl, mode)
        ach = [sum(t * fi for t, fi in zip(row, f)) for row in self._T_rows]
        return Allocation(
            forces=np.array(f),
            setpoints=np.array(sp),
            saturated=saturated,
            scale=float(scale),
            wrench_requested=np.array(wl),
            wrench_achieved=np.array(ach),
            priority_scale=float(pscale),
            mode=mode,
        )

    def allocate_setpoints(self, wrench: Sequence[float]) -> tuple[tuple[float, ...], bool]:
        """Fast path of :meth:`allocate` for the control cycle: (setpoints, saturated).

        ``wrench``: 4 floats [X, Y, Z, N] (a non-finite one raises ValueError); the model's
        saturation mode applies. No arrays are built (~5 us).
        """
        X, Y, Z, N = wrench
        _, sp, saturated, _, _ = self._allocate([float(X), float(Y), float(Z), float(N)], self.saturation)
        return tuple(sp), saturated

    def headroom(self, base: Sequence[float], direction: Sequence[float]) -> float:
        """The largest t >= 0 such that pinv(T) (``base`` + t ``direction``) keeps every
        thruster within its range (Eq. 6): how much of a wrench ``direction`` [X, Y, Z, N]
        the thrusters can add to ``base`` before the allocation saturates (0 when ``base``
        already exceeds a range that ``direction`` pushes further). Plain floats (~3 us)."""
        X, Y, Z, N = base
        dx, dy, dz, dn = direction
        hi, lo = self.max_positive, -self.max_negative
        t = math.inf
        for p0, p1, p2, p3 in self._P_rows:
            g = p0 * dx + p1 * dy + p2 * dz + p3 * dn
            if g > 1e-12:
                lim = (hi - (p0 * X + p1 * Y + p2 * Z + p3 * N)) / g
            elif g < -1e-12:
                lim = (lo - (p0 * X + p1 * Y + p2 * Z + p3 * N)) / g
            else:
                continue
            if lim < t:
                t = lim
        return t if t > 0.0 else 0.0

    def _allocate(self, wl: list[float], mode: str) -> tuple[list[float], list[float], bool, float, float]:
        """pinv(T) tau and saturation on plain floats: (forces, setpoints, saturated, scale, pscale)."""
        X, Y, Z, N = wl
        if not math.isfinite(X + Y + Z + N):
            raise ValueError(f"wrench must be finite, got {wl}")
        rows = self._P_rows
        f = [p0 * X + p1 * Y + p2 * Z + p3 * N for p0, p1, p2, p3 in rows]
        hi, lo = self.max_positive, -self.max_negative
        scale = 1.0
        pscale = 1.0
        saturated = False
        for fi in f:
            if fi > hi or fi < lo:
                saturated = True
                break
        if saturated:
            if mode == "scale":
                scale = self._uniform_scale(f)
                f = [fi * scale for fi in f]
            else:
                f_zn = [p2 * Z + p3 * N for _, _, p2, p3 in rows]
                f_xy = [p0 * X + p1 * Y for p0, p1, _, _ in rows]
                pscale = self._uniform_scale(f_zn)
                if pscale < 1.0:
                    scale = 0.0
                    f = [fz * pscale for fz in f_zn]
                else:
                    for fz, fx in zip(f_zn, f_xy):
                        if fx > 0.0:
                            scale = min(scale, (hi - fz) / fx)
                        elif fx < 0.0:
                            scale = min(scale, (lo - fz) / fx)
                    scale = max(0.0, scale)
                    f = [fz + scale * fx for fz, fx in zip(f_zn, f_xy)]
            # Guard round-off at the limits (a few ulp at most).
            f = [hi if fi > hi else lo if fi < lo else fi for fi in f]
        return f, self._setpoints(f), saturated, scale, pscale

    def _setpoints(self, forces: Sequence[float]) -> list[float]:
        """:meth:`_f2s` of each force, in one loop (the control cycle's path)."""
        zf, hi, lo = self.zero_force, self.max_positive, -self.max_negative
        p0, p1, p2, p3, p4, p5 = self._pos_cl
        n0, n1, n2, n3, n4, n5 = self._neg_cl
        out = []
        for f in forces:
            if f > zf:
                if f >= hi:
                    out.append(1.0)
                else:
                    s = p0 + f * (p1 + f * (p2 + f * (p3 + f * (p4 + f * p5))))
                    out.append(1.0 if s > 1.0 else s)
            elif f < -zf:
                if f <= lo:
                    out.append(-1.0)
                else:
                    a = -f
                    s = n0 + a * (n1 + a * (n2 + a * (n3 + a * (n4 + a * n5))))
                    out.append(-1.0 if s > 1.0 else -s)
            else:
                out.append(0.0)
        return out

    def max_wrench(self, direction: Sequence[float]) -> np.ndarray:
        """The largest wrench along ``direction`` that the thrusters deliver (mode "scale")."""
        d = _as_vector("direction", direction, 4)
        f = self.T_pinv @ d
        if not np.any(f):
            raise ValueError("direction must be non-zero")
        s = min((hi / fi if fi > 0 else lo / fi) for fi, lo, hi in
                zip(f.tolist(), self.lower.tolist(), self.upper.tolist()) if fi != 0.0)
        return d * s


@lru_cache(maxsize=16)
def shared_thruster_model(params: ThrusterParams, saturation: str = "scale") -> ThrusterModel:
    """One :class:`ThrusterModel` per (``params``, ``saturation``) in this process: the model
    holds no state after it is built (its arrays are read-only), so every cycle and plant of a
    campaign worker may share it instead of fitting the curves again for each mission."""
    return ThrusterModel(params, saturation=saturation)
