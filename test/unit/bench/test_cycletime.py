"""bench/cycletime.py: ControlCycle.step timed inside a block, and restored after it."""
from __future__ import annotations

import pytest

from g500_onshore.bench.cycletime import timed_steps
from g500_onshore.gnc.cycle import ControlCycle
from g500_onshore.params import parse_mission, parse_scenario
from g500_onshore.sim.loop import simulate_mission


def _fly(seconds: float) -> None:
    simulate_mission(parse_mission({"waypoints": [[0.0, 0.0, 1.0], [10.0, 0.0, 1.0]]}, "short"),
                     parse_scenario({"name": "short", "max_time": seconds}))


def test_every_step_is_timed_within_the_block_and_the_step_restored_after() -> None:
    orig = ControlCycle.step
    seen: list[float] = []
    with timed_steps(seen.append):
        _fly(2.0)
    assert ControlCycle.step is orig
    assert 15 <= len(seen) <= 25 and all(0.0 <= s < 1.0 for s in seen)   # 10 Hz for 2 s
    _fly(1.0)
    assert len(seen) <= 25                                               # not timed any more


def test_the_step_is_restored_when_the_block_fails() -> None:
    orig = ControlCycle.step
    with pytest.raises(RuntimeError):
        with timed_steps(lambda s: None):
            raise RuntimeError("boom")
    assert ControlCycle.step is orig
