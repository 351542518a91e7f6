"""The decimated, bounded track of the operator's view (gnc/track.py)."""
from __future__ import annotations

import math

import pytest

from g500_onshore.gnc.track import TrackRecorder


def test_spacing_and_interval() -> None:
    tr = TrackRecorder(min_spacing=0.5, max_points=1000, max_interval=10.0)
    for k in range(600):                       # 60 s at 10 Hz, 0.2 m/s north
        tr.add(0.1 * k, 0.02 * k, 0.0, 4.0)
    gaps = [b[1] - a[1] for a, b in zip(tr.points, tr.points[1:])]
    assert min(gaps) >= 0.5 - 1e-9 and max(gaps) < 0.5 + 0.02 + 1e-9
    still = TrackRecorder(min_spacing=0.5, max_points=1000, max_interval=10.0)
    for k in range(600):                       # holding station: one point every 10 s
        still.add(0.1 * k, 1.0, 2.0, 4.0)
    assert [round(p[0], 6) for p in still.points] == [0.0, 10.0, 20.0, 30.0, 40.0, 50.0]


def test_bounded_and_keeps_the_whole_track() -> None:
    tr = TrackRecorder(min_spacing=1.0, max_points=50)
    for k in range(10_000):
        tr.add(float(k), float(k), 0.0, 0.0)
        assert len(tr.points) <= 50
    assert tr.points[0][1] == 0.0              # the start is kept
    assert tr.points[-1][1] == 9999.0          # and the newest point
    t = [p[0] for p in tr.points]
    assert t == sorted(t)


def test_non_finite_ignored_and_bad_settings() -> None:
    tr = TrackRecorder(min_spacing=1.0, max_points=10)
    assert not tr.add(0.0, math.nan, 0.0, 0.0)
    assert not tr.add(math.inf, 0.0, 0.0, 0.0)
    assert tr.points == []
    for kw in ({"min_spacing": 0.0, "max_points": 10}, {"min_spacing": math.nan, "max_points": 10},
               {"min_spacing": 1.0, "max_points": 2}, {"min_spacing": 1.0, "max_points": 10, "max_interval": 0.0}):
        with pytest.raises(ValueError):
            TrackRecorder(**kw)
