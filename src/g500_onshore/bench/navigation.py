"""Benchmark figures of the navigation filter (:mod:`g500_onshore.gnc.navigation`).

The cost of one update + one estimate per navigation sample (the headless simulator's
per-sample cost), its accepted fraction on harsh-like noise, and, as the peer measured in the
same run, filterpy's ``ExtendedKalmanFilter`` doing the same EKF step on the same model
(predict + update only, no gates: the peer is favoured) with the largest difference of its
state from the fast filter's, the two run in lockstep on the samples the fast filter accepts.

Bars for the fast filter: mean <= 15 us (the headless default mission at the aimed >= 1150x
real time has ~150 ms of wall time for its 175 s: ~3500 samples at 20 Hz, half of them
followed by a cycle's estimate, may take at most a third of it) and the 99th percentile
<= 1000 us (SPEC section 8: one bridge cycle <= 1 ms at p99).
"""
from __future__ import annotations

import math
import time
import numpy as np

from g500_onshore.geometry import wrap_angle
from g500_onshore.gnc.navigation import NavigationFilter
from g500_onshore.gnc.navigation.model import fill_jacobian, propagate
from g500_onshore.records import NavSample

from .figure import Bar, Figure, percentile

__all__ = ["figures", "synthetic_samples"]


def synthetic_samples(n: int, rate: float = 20.0, seed: int = 1) -> list[NavSample]:
    """A lawnmower-like run at 0.5 m/s with harsh-scenario navigation noise."""
    rng = np.random.default_rng(seed)
    out = []
    n_, e_, psi = 0.0, 0.0, 0.3
    dt = 1.0 / rate
    for k in range(n):
        t = k * dt
        r = 0.05 * math.sin(0.05 * t)
        psi = wrap_angle(psi + r * dt)
        n_ += 0.5 * math.cos(psi) * dt
        e_ += 0.5 * math.sin(psi) * dt
        no = rng.normal(size=6).tolist()   # Python floats, as NavSts conversion gives
        out.append(NavSample(stamp=t, north=n_ + 0.1 * no[0], east=e_ + 0.1 * no[1], depth=4.0 + 0.02 * no[2],
                             yaw=wrap_angle(psi + math.radians(0.5) * no[3]), u=0.5 + 0.01 * no[4],
                             v=0.01 * no[5], w=0.0, r=r, latitude=41.98, longitude=3.21,
                             position_variance=(0.01, 0.01, 0.0004)))
    return out


class _FilterpyPeer:
    """filterpy's ExtendedKalmanFilter on the filter's model (:mod:`...navigation.model`):
    x = z and P = R at the first sample, then predict to each stamp and update (H = I, yaw
    residual wrapped)."""

    def __init__(self, nf: NavigationFilter, r_diag: list[float]) -> None:
        from filterpy.kalman import ExtendedKalmanFilter

        self.ekf = ExtendedKalmanFilter(dim_x=8, dim_z=8)
        self.qn = nf._qn
        self.R = np.diag(r_diag)
        self.t = math.nan
        self.started = False
        self._I = np.eye(8)

    @staticmethod
    def _residual(z: np.ndarray, hx: np.ndarray) -> np.ndarray:
        y = z - hx
        y[3, 0] = wrap_angle(y[3, 0])
        return y

    def step(self, smp: NavSample) -> None:
        z = np.array([smp.north, smp.east, smp.depth, wrap_angle(smp.yaw), smp.u, smp.v, smp.w, smp.r]).reshape(8, 1)
        k = self.ekf
        if not self.started:
            k.x, k.P, self.t, self.started = z, self.R.copy(), smp.stamp, True
            return
        dt = smp.stamp - self.t
        x0 = k.x[:, 0].tolist()
        F, Q = np.eye(8), np.zeros((8, 8))
        fill_jacobian(F, x0, dt)
        self.qn.fill(Q, x0[3], dt)
        k.F, k.Q = F, Q
        k.P = F @ k.P @ F.T + Q                       # filterpy's predict() with f(x) below
        k.x = np.array(propagate(x0, dt)[0]).reshape(8, 1)
        k.update(z, lambda x: self._I, lambda x: x, R=self.R, residual=self._residual)
        xl = k.x[:, 0].tolist()
        xl[3] = wrap_angle(xl[3])
        k.x = np.array(xl).reshape(8, 1)
        self.t = smp.stamp

    def state(self) -> list[float]:
        return self.ekf.x[:, 0].tolist()


def _time_fast(samples: list[NavSample], delay: float = 0.15) -> np.ndarray:
    """Per-sample time [us] of one update + one estimate (10 ms later)."""
    nf = NavigationFilter()
    pc = time.perf_counter_ns
    for smp in samples[:300]:   # warm-up
        nf.update(smp, smp.stamp + delay)
        nf.estimate(smp.stamp + delay + 0.01)
    nf.reset()
    times = []
    for smp in samples:
        now = smp.stamp + delay
        t0 = pc()
        nf.update(smp, now)
        nf.estimate(now + 0.01)
        times.append(pc() - t0)
    return np.asarray(times, dtype=float) / 1e3


def _r_diag(samples: list[NavSample]) -> list[float]:
    nf = NavigationFilter()
    nf.update(samples[0], samples[0].stamp)
    return list(nf._rl)


def _time_peer(samples: list[NavSample]) -> np.ndarray:
    peer = _FilterpyPeer(NavigationFilter(), _r_diag(samples))
    pc = time.perf_counter_ns
    times = []
    for smp in samples:
        t0 = pc()
        peer.step(smp)
        times.append(pc() - t0)
    return np.asarray(times[1:], dtype=float) / 1e3


def _lockstep_difference(samples: list[NavSample], delay: float = 0.15) -> tuple[float, float]:
    """(max |state difference| of the fast filter from the peer, fed only the samples the
    fast filter accepted as inliers; accepted fraction of the fast filter)."""
    nf = NavigationFilter()
    peer = _FilterpyPeer(nf, _r_diag(samples))
    worst = 0.0
    accepted = 0
    for smp in samples:
        v = nf.update(smp, smp.stamp + delay)
        accepted += v.accepted
        if v.reason in ("accepted", "initialised"):
            peer.step(smp)
            worst = max(worst, max(abs(a - b) for a, b in zip(nf.state, peer.state())))
    return worst, accepted / len(samples)


def figures() -> list[Figure]:
    samples = synthetic_samples(5000)
    area = "navigation"
    # best of three runs for the mean (the machine is shared: the least-disturbed run is the
    # cost of the code); the p99 over all three
    runs = [_time_fast(samples) for _ in range(3)]
    mean = min(float(r.mean()) for r in runs)
    p99 = percentile(np.concatenate(runs), 99)
    peer = min(float(_time_peer(samples[:2000]).mean()) for _ in range(3))
    worst, frac = _lockstep_difference(samples)
    return [
        Figure("navigation.update+estimate mean", round(mean, 2), "us", Bar("<=", 15.0), area=area),
        Figure("navigation.update+estimate p99", round(p99, 2), "us", Bar("<=", 1000.0), area=area),
        Figure("navigation.update+estimate mean (filterpy ekf)", round(peer, 2), "us", None,
               note="peer in the same run: filterpy ExtendedKalmanFilter predict+update, same model, no gates",
               area=area),
        Figure("navigation speed-up over filterpy ekf", round(peer / mean, 2) if mean > 0 else None, "x", None,
               area=area),
        Figure("navigation default vs filterpy ekf: max |state difference|", worst, "m, rad, m/s",
               Bar("<=", 1e-9), note="lockstep on the fast filter's inliers", area=area),
        Figure("navigation.accepted fraction (harsh-like noise)", round(frac, 4), "", Bar(">=", 0.999), area=area),
    ]

