"""The long-mission soak's figures (issue 21, ``make soak``; not part of ``make bench``: it
takes as long as two simulated hours take on the machine). ``ros/soak.py`` flies the mission
through ROS and collects the samples; this module turns them into :class:`Figure` records.

* the bridge's resident memory: growth per simulated hour, the slope of a least-squares line
  through (simulated time, RSS) after the first tenth (warm-up: imports, caches, the first
  buffers filling) (bar: <= 5 MB per simulated hour);
* cycle latency p99 (the bridge's own ``cycle_cpu_ms_p99`` and ``cycle_ms_p99`` on
  ``/diagnostics``, over its newest 1000 cycles) in the first and the last tenth of the
  mission: the median of the values published there, and their ratio. The bar (last / first
  <= 1.2) is on the control thread's CPU time, which a long mission would stretch if anything
  grew with it, divided by the same ratio of a peer measured in the same run
  (:mod:`.soak_reference`: the same ``ControlCycle.step`` timed the same way in a fresh process
  beside the soak, flying short missions that leave nothing behind). A fixed workload's CPU
  time drifts by tens of percent over minutes on a shared machine; the peer's ratio is that
  drift, and the quotient is what grew in the bridge. The undivided ratio, the peer's and the
  wall-clock p99's (it follows the machine's load) are printed beside it;
* the bag's size per simulated hour; the track's points (the decimated ``nav_msgs/Path``,
  bounded) and the markers' count and serialised size, at the end.

Time is simulated seconds; nothing here reads a clock.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .figure import Bar, Figure

__all__ = ["SoakSamples", "soak_figures", "MEMORY_BAR_MB_PER_H", "P99_RATIO_BAR"]

MEMORY_BAR_MB_PER_H = 5.0
P99_RATIO_BAR = 1.2


@dataclass
class SoakSamples:
    """What the soak saw: (simulated time [s], bridge RSS [MB]), (simulated time, cycle p99
    [ms]), the mission's start and end [s], the bag size [bytes], the track's points and the
    markers' count and size at the end, and the navigation rejected stale/future."""

    rss: list[tuple[float, float]] = field(default_factory=list)
    p99: list[tuple[float, float]] = field(default_factory=list)
    cpu_p99: list[tuple[float, float]] = field(default_factory=list)
    reference_p99: list[tuple[float, float]] = field(default_factory=list)   # the peer's, by simulated time
    track_points: list[tuple[float, int]] = field(default_factory=list)
    t_start: float = math.nan
    t_end: float = math.nan
    completed: bool = False
    bag_bytes: int = 0
    markers: int = 0
    marker_bytes: int = 0
    track_bytes: int = 0
    rejected_stale_future: int = 0


def _tenth(series: Sequence[tuple[float, float]], lo: float, hi: float) -> list[float]:
    return [v for t, v in series if lo <= t <= hi and math.isfinite(v)]


def _relative_trend(bridge: Sequence[tuple[float, float]], peer: Sequence[tuple[float, float]],
                    t_start: float, span: float, parts: int = 20) -> float:
    """The bridge's p99 relative to the peer's, as a trend over the whole run: the ratio of the
    two medians in each of ``parts`` equal parts of the mission, a least-squares line through
    their logarithms, and that line's value at the last tenth's centre over the first's.

    Two tenths hold about eight independent 1000-cycle windows each, and the bridge / peer ratio
    of one twentieth scatters by about 15 % on this machine; the line uses every part.

    >>> flat = [(float(t), 0.1) for t in range(100)]
    >>> round(_relative_trend(flat, [(t, 0.05) for t, _ in flat], 0.0, 100.0), 6)
    1.0
    >>> grows = [(t, 0.1 * (1.0 + t / 100.0)) for t, _ in flat]
    >>> round(_relative_trend(grows, [(t, 0.05) for t, _ in flat], 0.0, 100.0), 2)
    1.85
    """
    if not (math.isfinite(span) and span > 0.0):
        return math.nan
    centres, logs = [], []
    for k in range(parts):
        lo, hi = t_start + k * span / parts, t_start + (k + 1) * span / parts
        a = [v for t, v in bridge if lo <= t < hi and math.isfinite(v) and v > 0.0]
        b = [v for t, v in peer if lo <= t < hi and math.isfinite(v) and v > 0.0]
        if a and b:
            centres.append((lo + hi) / 2.0 - t_start)
            logs.append(math.log(float(np.median(a)) / float(np.median(b))))
    if len(centres) < 4:
        return math.nan
    slope = float(np.polyfit(np.array(centres), np.array(logs), 1)[0])
    return math.exp(slope * 0.9 * span)


def soak_figures(s: SoakSamples) -> list[Figure]:
    hours = (s.t_end - s.t_start) / 3600.0 if math.isfinite(s.t_end - s.t_start) else math.nan
    span = s.t_end - s.t_start
    warm = s.t_start + 0.1 * span
    pts = [(t, m) for t, m in s.rss if t >= warm]
    slope = math.nan
    if len(pts) >= 3:
        t = np.array([p[0] for p in pts]) / 3600.0
        m = np.array([p[1] for p in pts])
        slope = float(np.polyfit(t, m, 1)[0])
    rss_all = [m for _, m in s.rss]
    def tenths(series: Sequence[tuple[float, float]]) -> tuple[float, float, float]:
        first = _tenth(series, s.t_start, s.t_start + 0.1 * span)
        last = _tenth(series, s.t_end - 0.1 * span, s.t_end)
        a = float(np.median(first)) if first else math.nan
        b = float(np.median(last)) if last else math.nan
        return a, b, (b / a if a > 0 else math.nan)

    p_first, p_last, ratio = tenths(s.cpu_p99)
    r_first, r_last, r_ratio = tenths(s.reference_p99)
    w_first, w_last, w_ratio = tenths(s.p99)
    relative = ratio / r_ratio if r_ratio > 0 else math.nan
    trend = _relative_trend(s.cpu_p99, s.reference_p99, s.t_start, span)
    track_max = max((n for _, n in s.track_points), default=0)
    ok = s.completed
    return [
        Figure("soak: simulated mission time", span / 60.0, "min", note="completed" if ok else "NOT completed"),
        Figure("soak: bridge RSS growth per simulated hour (after the first tenth)", slope, "MB/h",
               Bar("<=", MEMORY_BAR_MB_PER_H), ok,
               note=f"RSS {min(rss_all, default=math.nan):.1f}-{max(rss_all, default=math.nan):.1f} MB, "
                    f"{len(s.rss)} samples"),
        Figure("soak: cycle p99 (CPU), first tenth", p_first, "ms"),
        Figure("soak: cycle p99 (CPU), last tenth", p_last, "ms"),
        Figure("soak: cycle p99 (CPU) last / first tenth", ratio, "", note="the machine's drift included"),
        Figure("soak: peer's cycle p99 (CPU) last / first tenth", r_ratio, "",
               note=f"{r_first:.3f} / {r_last:.3f} ms: the same cycle in a fresh process beside (the machine's drift)"),
        Figure("soak: cycle p99 (CPU) last / first tenth, relative to the peer's", relative, "",
               Bar("<=", P99_RATIO_BAR), ok),
        Figure("soak: cycle p99 (CPU) relative to the peer's, the trend's last / first tenth", trend, "",
               note="a line through the twentieths' bridge / peer ratios: all the run, not two tenths"),
        Figure("soak: cycle p99 (wall) last / first tenth", w_ratio, "",
               note=f"{w_first:.3f} / {w_last:.3f} ms: follows the machine's load"),
        Figure("soak: bag size per simulated hour", s.bag_bytes / 1e6 / hours if hours > 0 else math.nan, "MB/h"),
        Figure("soak: track points at the end (most during the run)", float(s.track_points[-1][1])
               if s.track_points else math.nan, "", note=f"most {track_max}; {s.track_bytes} bytes"),
        Figure("soak: markers at the end", float(s.markers), "", note=f"{s.marker_bytes} bytes serialised"),
        Figure("soak: navigation rejected stale/future (lockstep)", float(s.rejected_stale_future), "",
               Bar("<=", 0.0), ok),
    ]
