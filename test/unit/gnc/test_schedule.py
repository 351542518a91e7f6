"""gnc/schedule.py: the control cycle's ticks, at multiples of the period, a missed one skipped."""
from __future__ import annotations

import pytest

from g500_onshore.gnc.schedule import TickSchedule


def run(s: TickSchedule, times: list[float]) -> list[float]:
    """The times among ``times`` (the loop waking up) at which a tick runs."""
    out = []
    for now in times:
        if s.wait(now) == 0.0:
            s.ran(now)
            out.append(now)
    return out


def test_ticks_at_multiples_of_the_period() -> None:
    s = TickSchedule(0.1)
    assert s.wait(0.25) == pytest.approx(0.05)          # the first tick is the next multiple
    assert s.wait(0.29) == pytest.approx(0.01)
    assert run(s, [0.3, 0.3, 0.35, 0.4, 0.5]) == [0.3, 0.4, 0.5]   # once per tick, never twice
    assert s.next_t == pytest.approx(0.6)


def test_a_late_wake_up_skips_the_missed_ticks() -> None:
    s = TickSchedule(0.1)
    assert run(s, [1.0, 1.1, 1.47]) == [1.1, 1.47]      # 1.2 .. 1.4 missed: one tick, not four
    assert s.next_t == pytest.approx(1.5)
    assert s.wait(1.48) == pytest.approx(0.02)


def test_a_clock_that_jumps_back_realigns() -> None:
    s = TickSchedule(0.1)
    run(s, [10.0])
    assert s.wait(10.05) == pytest.approx(0.05)         # a small step back is only a wait
    assert s.wait(2.03) == pytest.approx(0.07) and s.next_t == pytest.approx(2.1)   # restarted simulation
    s.reset()
    assert s.wait(5.0) == pytest.approx(0.1)


@pytest.mark.parametrize("period", [0.0, -0.1, float("nan")])
def test_bad_period(period: float) -> None:
    with pytest.raises(ValueError, match="tick period"):
        TickSchedule(period)
