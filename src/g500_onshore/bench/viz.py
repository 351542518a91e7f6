"""Benchmark figures of the operator's view (:mod:`g500_onshore.ros.viz`): the track message.

The bridge re-publishes its whole track (``nav_msgs/Path``, up to ``viz.track_max_points`` =
2000 poses) at most once a simulated second. Built as 2000 ``PoseStamped`` objects and
serialized by genpy (:func:`~g500_onshore.ros.viz.track_path`) it cost 13 ms a message and
raised the p99 of the control cycles around it by about 40 %; the bridge sends
:func:`~g500_onshore.ros.viz.track_path_serialized` (the same bytes, numpy). Figures: both
builders' time per message, and the control cycle's p99 CPU time on the harbour mission
(headless, ``ControlCycle.step`` on the thread's CPU clock) without a track and with each
builder run every tenth cycle, as the bridge's thread does.
"""
from __future__ import annotations

import io
import time
from typing import Callable, Sequence

from .cycletime import timed_steps
from .figure import Bar, Figure, percentile

__all__ = ["figures", "message_ms", "cycle_p99_us"]

N_POINTS = 2000


def _points(n: int = N_POINTS) -> list[tuple[float, float, float, float]]:
    return [(0.5 * i, 0.1 * i, 0.05 * i, 4.0) for i in range(n)]


def _send(build: Callable, points: Sequence) -> None:
    """What rospy does with the message: serialize it into a buffer."""
    build(points, 1.0, "world_ned").serialize(io.BytesIO())


def message_ms(build: Callable, n: int = N_POINTS, repeat: int = 20) -> float:
    """Median wall time [ms] to build and serialize one track message of ``n`` poses."""
    pts = _points(n)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        _send(build, pts)
        times.append((time.perf_counter() - t0) * 1e3)
    return percentile(times, 50)


def cycle_p99_us(build: Callable | None, n: int = N_POINTS) -> float:
    """p99 CPU time [us] of ``ControlCycle.step`` over the harbour mission (harsh scenario),
    with ``build``'s track message sent after every tenth cycle (None: no track)."""
    from g500_onshore.params import load_mission, load_scenario
    from g500_onshore.sim.loop import simulate_mission

    pts = _points(n)
    times: list[float] = []

    def after(seconds: float) -> None:
        times.append(seconds * 1e6)
        if build is not None and len(times) % 10 == 0:
            _send(build, pts)

    with timed_steps(after):
        simulate_mission(load_mission(), load_scenario("harsh"))
    return percentile(times, 99)


def figures() -> list[Figure]:
    from g500_onshore.ros.viz import track_path, track_path_serialized

    readable, fast = message_ms(track_path), message_ms(track_path_serialized)
    none_p99, readable_p99, fast_p99 = cycle_p99_us(None), cycle_p99_us(track_path), cycle_p99_us(track_path_serialized)
    note = f"{N_POINTS} poses, median of 20"
    return [
        Figure("track message, readable builder (genpy objects)", round(readable, 3), "ms", None, note=note),
        Figure("track message, numpy (what the bridge sends)", round(fast, 3), "ms", None, note=note),
        Figure("track message: readable / numpy", round(readable / fast, 1), "x", Bar(">=", 5.0),
               note="the same bytes (test/unit/ros/test_viz.py)"),
        Figure("control cycle p99 CPU, no track", round(none_p99, 1), "us", None, note="harbour mission, harsh"),
        Figure("control cycle p99 CPU, readable track every 10th cycle", round(readable_p99, 1), "us", None),
        Figure("control cycle p99 CPU, numpy track every 10th cycle", round(fast_p99, 1), "us", None),
    ]
