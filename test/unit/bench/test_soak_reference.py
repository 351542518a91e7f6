"""The soak's peer (bench/soak_reference.py): the control cycle's p99, printed as it flies."""
from __future__ import annotations

import io
import math

import pytest

from g500_onshore.bench.soak_reference import run
from g500_onshore.gnc.cycle import ControlCycle


def test_one_mission_prints_the_p99_of_the_newest_cycles_and_restores_the_cycle() -> None:
    out, slept = io.StringIO(), []
    orig = ControlCycle.step
    cycles = run(out, pause=0.003, window=200, every=50, missions=1, sleep=slept.append)
    assert ControlCycle.step is orig
    assert cycles > 1000                            # the harbour mission: ~180 s at 10 Hz
    assert slept == [0.003] * cycles                # a pause after every cycle
    lines = [float(v) for v in out.getvalue().split()]
    assert len(lines) == (cycles - 200) // 50 + 1   # from the first full window on
    assert all(math.isfinite(v) and 0.0 < v < 50.0 for v in lines)


def test_bad_arguments_are_refused_before_anything_flies() -> None:
    for bad in ({"window": 0}, {"every": 0}, {"pause": -1.0}):
        with pytest.raises(ValueError, match="window and every must be >= 1"):
            run(io.StringIO(), missions=1, **bad)
