"""The mission's own clock and ETA (gnc/eta.py, issue 21)."""
from __future__ import annotations

import math

import pytest

from g500_onshore.gnc.eta import MissionClock


def test_eta_counts_the_turns_to_come_at_the_mean_turn_time() -> None:
    c = MissionClock(n_waypoints=4, path_length=30.0)      # three legs of 10 m
    assert math.isnan(c.eta(30.0, 1, "tracking"))          # not started
    c.started(0.0)
    t = 0.0
    for _ in range(100):                                   # 10 s tracking at 1 m/s
        c.update(t, True, "tracking")
        t += 0.1
    for _ in range(50):                                    # a 5 s turn at waypoint 1
        c.update(t, True, "turning")
        t += 0.1
    c.update(t, True, "tracking")
    assert c.turns == 1 and c.turning == pytest.approx(5.0, abs=0.11)
    # 20 m left at 1 m/s, one more turn (at waypoint 2) of 5 s
    assert c.eta(20.0, 2, "tracking") == pytest.approx(25.0, rel=0.02)
    assert c.eta(0.0, 3, "done") == 0.0


def test_cycles_without_autonomy_do_not_count_and_the_clock_survives_a_snapshot() -> None:
    c = MissionClock(3, 20.0)
    c.started(5.0)
    c.update(5.0, True, "tracking")
    c.update(5.1, False, "tracking")                        # paused: not counted
    c.update(60.0, True, "tracking")                        # a long gap: not counted either
    c.update(60.1, True, "tracking")
    assert c.tracking == pytest.approx(0.1)
    d = MissionClock(3, 20.0)
    d.restore(c.snapshot())
    assert (d.start, d.tracking, d.turns) == (5.0, pytest.approx(0.1), 0)
    d.restore("junk")                                       # ignored
    assert d.start == 5.0
