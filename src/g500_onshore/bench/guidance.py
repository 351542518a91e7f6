"""Benchmark figures of the guidance (``gnc/guidance.py``): the cost of one update.

Bar reasoning: one bridge cycle (EKF + guidance + control + allocation) <= 1 ms at p99
(SPEC 8); the guidance gets a tenth of it, <= 100 us at p99.
"""
from __future__ import annotations

import time

from .. import params
from ..gnc.coverage import mission_tolerances, mission_waypoints
from ..gnc.guidance import PathGuidance
from ..params import PidGains
from .figure import Bar, Figure, percentile


def update_times(n: int = 20000) -> list[float]:
    """Wall time [s] of each of ``n`` :meth:`PathGuidance.update` calls along the default
    coverage mission's first leg (0.3 m / -0.2 m off the path)."""
    spec = params.load_mission()
    wps = mission_waypoints(spec)
    radii, tols = mission_tolerances(spec)
    g = PathGuidance(wps, PidGains(kp=0.0333, ki=0.001), radii, tols)
    g.start((wps[0][0] - 3.0, wps[0][1], 0.0), 0.0)
    samples = []
    a, b = wps[0], wps[1]
    clock = time.perf_counter
    for k in range(n):
        f = (k % 1000) / 1000.0
        north = a[0] + f * (b[0] - a[0]) + 0.3
        east = a[1] + f * (b[1] - a[1]) - 0.2
        t0 = clock()
        g.update(0.1 * k, north, east, 4.0, 0.4)
        samples.append(clock() - t0)
    return samples


def figures(n: int = 20000) -> list[Figure]:
    p99 = percentile(update_times(n), 99) * 1e6
    return [Figure("guidance.update_p99", p99, "us", Bar("<=", 100.0))]
