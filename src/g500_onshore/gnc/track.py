"""The estimated track flown, decimated and bounded, for the operator's view (SPEC section 11).

The bridge keeps the filter's position every cycle (10 Hz, hours on end); the operator needs
the shape of the track, not every sample. :class:`TrackRecorder` keeps a point when the
vehicle has moved at least ``min_spacing`` metres from the last kept one (or ``max_interval``
seconds have passed, so that a vehicle holding station still shows), and never holds more
than ``max_points``: when full, every second point of the older half is dropped, so that the
whole track stays visible at a coarser spacing and memory stays bounded.

Time is passed in; nothing here reads a clock.

>>> tr = TrackRecorder(min_spacing=1.0, max_points=100, max_interval=10.0)
>>> [tr.add(t, 0.4 * t, 0.0, 4.0) for t in range(8)]
[True, False, False, True, False, False, True, False]
>>> [round(p[1], 3) for p in tr.points]
[0.0, 1.2, 2.4]
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["TrackRecorder"]

Point = tuple[float, float, float, float]   # (t, N, E, D)


@dataclass
class TrackRecorder:
    """Decimated, bounded track of (t, N, E, D) points; see the module docstring."""

    min_spacing: float
    max_points: int
    max_interval: float = 10.0
    points: list[Point] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.min_spacing) and self.min_spacing > 0.0):
            raise ValueError(f"min_spacing must be a positive finite distance, got {self.min_spacing!r}")
        if self.max_points < 4:
            raise ValueError(f"max_points must be at least 4, got {self.max_points!r}")
        if not (self.max_interval > 0.0):
            raise ValueError(f"max_interval must be > 0, got {self.max_interval!r}")

    def add(self, t: float, north: float, east: float, depth: float) -> bool:
        """Offer a position; True when it was kept. Non-finite input is ignored (False)."""
        if not all(math.isfinite(v) for v in (t, north, east, depth)):
            return False
        if self.points:
            t0, n0, e0, d0 = self.points[-1]
            moved = math.sqrt((north - n0) ** 2 + (east - e0) ** 2 + (depth - d0) ** 2)
            if moved < self.min_spacing and t - t0 < self.max_interval and t >= t0:
                return False
        self.points.append((t, north, east, depth))
        if len(self.points) > self.max_points:
            half = len(self.points) // 2
            self.points = self.points[:half:2] + self.points[half:]
        return True

    def clear(self) -> None:
        self.points.clear()
