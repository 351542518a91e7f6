"""Compiled kernels of the headless loop's three numeric hot spots (issue 23,
``docs/performance.md``): the plant's RK4 step, the predictor's rollout and the EKF's
predict + gate + update. numba (``requirements.txt``), cached to disk and compiled at
``make setup`` (:func:`compile_all`), imported only when a loop asks for it
(:func:`install`): ``import g500_onshore.sim.kernels`` itself does not import numba.

One implementation of each equation: every kernel is the readable function's arithmetic
statement by statement, in the same order (so the results are bit-identical, not merely
close), and ``test/unit/sim/test_kernels.py`` checks each against the readable one on
random inputs (equal to 1e-12) and whole missions (identical figures). The readable
functions stay the definition and what the bridge flies:

* :meth:`Girona500Model.step_tuple <g500_onshore.vehicle.model.Girona500Model.step_tuple>`
  -> ``rk4_step`` (Eq. 3-11, RK4);
* :meth:`LoopPredictor.rollout <g500_onshore.gnc.prediction.LoopPredictor.rollout>` ->
  ``rollout`` over the wrench history kept as arrays beside the predictor's lists;
* :meth:`NavigationFilter._fuse <g500_onshore.gnc.navigation.filter.NavigationFilter._fuse>`
  -> ``fuse`` (F P F^T + Q, the chi-square gates, ``spd6_inv``, the H = I update).

:func:`install` puts the kernels on one :class:`~g500_onshore.sim.loop.MissionLoop`'s own
objects (instance attributes over the bound methods: nothing shared is changed, the
bridge's cycle never sees numba). Nothing is compiled while a mission flies: with the disk
cache filled at ``make setup``, :func:`load` (called by :func:`install`, before the mission
starts) imports numba and loads the machine code, ~0.6 s once per process (a campaign's
workers inherit it from their parent); without the cache it compiles there, ~5 s.
"""
from __future__ import annotations

import math
from typing import Any

from ..gnc.navigation.gates import Reason

__all__ = ["available", "load", "install", "compile_all"]

_K: Any = None          # the compiled kernels (a namespace), once loaded


def available() -> bool:
    """Whether numba can be imported here (without importing it when it cannot)."""
    import importlib.util

    return importlib.util.find_spec("numba") is not None


def load() -> Any:
    """The compiled kernels (imports numba and loads or compiles them on the first call)."""
    global _K
    if _K is None:
        from . import _numba_kernels as k

        k.warm()
        _K = k
    return _K


def compile_all() -> None:
    """Compile every kernel into numba's disk cache (``make setup``): these three and the
    whole-mission kernel of :mod:`.fastloop` (recompiled: it is built from these three, whose
    changes numba's cache of it would not see)."""
    load()
    from . import fastloop

    fastloop.compile_all(recompile=True)


# --------------------------------------------------------------------------- installers

class _FastStep:
    """``Girona500Model.step_tuple`` of one model through the ``rk4_step`` kernel (the model's
    current is read at each call: its setter may change it between steps)."""

    __slots__ = ("kernel", "model", "consts")

    def __init__(self, kernel: Any, model: Any) -> None:
        self.kernel, self.model = kernel, model
        self.consts = (model.linear_damping, model.quadratic_damping, model._inv_m, model.g_z, model.surface)

    def __call__(self, x: Any, tau: Any, dt: float) -> tuple[float, ...]:
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0, got {dt!r}")
        lin, quad, inv_m, gz, surface = self.consts
        finite, out = self.kernel(x, tau, dt, self.model._vc, lin, quad, inv_m, gz, surface)
        if not finite:
            raise ValueError(f"non-finite state after step (x={list(x)}, tau={list(tau)}, dt={dt})")
        return out


class _FastPredictor:
    """The rollout and the wrench history of one :class:`LoopPredictor` as arrays."""

    CAPACITY = 1 << 12

    def __init__(self, k: Any, pr: Any) -> None:
        import numpy as np

        self.k, self.pr, self.np = k, pr, np
        self._record = pr.record
        self.ts = np.empty(self.CAPACITY)
        self.ws = np.empty((self.CAPACITY, 4))
        self.lo = self.hi = 0
        self.tv, self.wv = self.ts[:0], self.ws[:0]
        self._sync()
        pr.record = self.record
        pr.rollout = self.rollout

    def _sync(self) -> None:
        """Copy the predictor's lists into the arrays (at the start, after a reset)."""
        n = len(self.pr._t)
        self.lo, self.hi = 0, n
        if n:
            self.ts[:n] = self.pr._t
            self.ws[:n] = self.pr._w
        self._views()

    def _views(self) -> None:
        self.tv, self.wv = self.ts[self.lo:self.hi], self.ws[self.lo:self.hi]

    def record(self, t: float, wrench: Any) -> None:
        """The readable ``record`` (it keeps the lists and trims their front), mirrored."""
        pr = self.pr
        before = len(pr._t)
        self._record(t, wrench)
        if self.hi - self.lo != before:
            self._sync()             # the lists were emptied behind our back (reset): copy them
            return
        if self.hi >= self.CAPACITY:
            self.ts[:before] = self.ts[self.hi - before:self.hi]
            self.ws[:before] = self.ws[self.hi - before:self.hi]
            self.lo, self.hi = 0, before
        self.ts[self.hi] = t
        self.ws[self.hi] = wrench
        self.hi += 1
        self.lo = self.hi - len(pr._t)      # what the readable record trimmed from the front
        self._views()

    def rollout(self, t0: float, x: tuple[float, ...], t1: float) -> tuple[float, ...]:
        pr = self.pr
        st = pr.settings
        span = min(t1 - t0, st.max_horizon)
        if span <= 0.0:
            return x
        if self.hi - self.lo != len(pr._t):
            self._sync()
        n_steps = max(1, int(math.ceil(span / st.step - 1e-9)))
        h = span / n_steps
        d = pr.disturbance
        return self.k.rollout(self.tv, self.wv, t0, x if type(x) is tuple else tuple(x), n_steps, h,
                              pr._hinv(h), pr._lin, pr._quad, (d[0], d[1], d[2], d[3]), pr._gz, pr.delay)


def install(loop: Any) -> None:
    """Fly ``loop`` (a :class:`~g500_onshore.sim.loop.MissionLoop`) on the compiled kernels."""
    k = load()
    model = loop.vehicle.model
    model.step_tuple = _FastStep(k.rk4_step, model)
    pr = loop.cycle.predictor
    if pr is not None:
        _FastPredictor(k, pr)
    filt = loop.cycle.filter
    filt._fuse = _FastFuse(k, filt)


class _FastFuse:
    """``NavigationFilter._fuse`` of one filter through the compiled kernel: the arithmetic
    in numba, the bookkeeping (verdicts, counters, jump tracker) in the filter's own code."""

    __slots__ = ("k", "f", "qn", "gates")

    def __init__(self, k: Any, f: Any) -> None:
        self.k, self.f = k, f
        q = f._qn
        self.qn = (q.qa, q.qw, q.qr, q.qp, q.qy)
        s = f.settings
        self.gates = (float(s.gate_threshold), float(s.gate_threshold_component))

    def __call__(self, smp: Any, zl: list[float], t: float, dt: float) -> Any:
        f = self.f
        code, d2, d2r, aux, xs, pa, pb = self.k.fuse(tuple(f._xl), f._pa, f._pb, tuple(zl), dt, tuple(f._rl),
                                                     self.qn, self.gates[0], self.gates[1])
        f._d2_last = d2
        if code == 1:                     # the position gate
            return f._outlier(smp, zl, d2)
        if code == 3:                     # S not positive definite: re-initialised on the fix
            zl[3] = aux
            f._initialise(smp, zl)
            return f._verdict(True, Reason.REINIT_NUMERIC, d2)
        if code == 2:                     # the yaw / DVL / gyro gate
            return f._outlier(smp, zl, d2r)
        f._jumps.clear()
        f._yaw_innov_last = aux
        f._xl = list(xs)
        f._pa = pa
        f._pb = pb
        return f._accepted(t, d2)
