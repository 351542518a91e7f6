"""bench/viz.py: the track-message figures time what the bridge sends (no ROS master)."""
from __future__ import annotations

import math

from g500_onshore.bench import viz as bviz
from g500_onshore.ros.viz import track_path, track_path_serialized


def test_message_times_are_measured_for_both_builders() -> None:
    for build in (track_path, track_path_serialized):
        ms = bviz.message_ms(build, n=50, repeat=3)
        assert math.isfinite(ms) and ms > 0.0


def test_the_benchmarked_points_are_a_growing_track() -> None:
    pts = bviz._points(5)
    assert len(pts) == 5 and [p[0] for p in pts] == sorted(p[0] for p in pts)
