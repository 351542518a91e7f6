"""Benchmark figures of the priority arbiter (:mod:`g500_onshore.gnc.arbiter`).

One arbiter cycle: running mission, fresh navigation, autonomy setpoints, a new joystick
message every other cycle. Bar: p99 <= 100 us, a small share of the 1 ms control-cycle bar of
SPEC section 8.
"""
from __future__ import annotations

import time

from g500_onshore.gnc.arbiter import NavStatus, PriorityArbiter
from g500_onshore.params import load_bridge
from g500_onshore.records import JoySample

from .figure import Bar, Figure, percentile

__all__ = ["figures"]


def step_times(n: int = 5000) -> list[float]:
    """Wall time [us] of each of ``n`` arbiter cycles."""
    a = PriorityArbiter(load_bridge().arbiter, lambda w: (0.0,) * 5)
    a.start()
    nav = NavStatus(True, 0.1, "ok")
    cmd = (0.1, 0.1, -0.2, -0.2, 0.0)
    pc = time.perf_counter_ns
    times = []
    for k in range(n):
        now = 0.1 * k
        joy = JoySample(now, (0.0,) * 6, (0, 0)) if k % 2 == 0 else None
        t0 = pc()
        a.step(now, joy=joy, nav=nav, autonomy=cmd)
        times.append((pc() - t0) / 1e3)
    return times


def figures() -> list[Figure]:
    us = step_times()
    return [
        Figure("arbiter.step mean", round(sum(us) / len(us), 2), "us", None, area="arbiter"),
        Figure("arbiter.step p99", round(percentile(us, 99), 2), "us", Bar("<=", 100.0), area="arbiter"),
    ]
