"""ros/latency_bench.analyse: the latency figures from raw times, on a hand-made timeline."""
from __future__ import annotations

import pytest

from g500_onshore.ros.latency_bench import analyse


def test_latencies_of_a_known_timeline() -> None:
    period = 0.1
    # setpoints stamped at each 0.1 s tick (+ 0.2 ms late), received 1 ms after their stamp
    setpoints = [(k * period + 0.0002, k * period + 0.0012) for k in range(1, 40)]
    # NavSts published at k * 0.1 + 0.03, arriving 0.5 ms later: each waits for the next tick
    navs = [(k * period + 0.03, 1000.0 + k) for k in range(1, 30)]
    echoes = {1000.0 + k: k * period + 0.0305 for k in range(1, 30)}
    out = analyse(navs, echoes, setpoints, period)
    assert out["matched"] == 29 and out["echoed"] == 29
    assert out["transport"]["median"] == pytest.approx(0.5, abs=1e-6)            # ms
    assert out["wait"]["median"] == pytest.approx(100.0 - 30.5 + 0.2, abs=1e-6)  # to the next tick
    assert out["e2e"]["median"] == pytest.approx(100.0 - 30.0 + 1.2, abs=1e-6)
    assert out["processing"]["p99"] == pytest.approx(1.0, abs=1e-6)
    assert out["lateness"]["max"] == pytest.approx(0.2, abs=1e-6)


def test_a_gap_in_the_setpoint_stream_is_not_the_next_cycle() -> None:
    period = 0.1
    setpoints = [(0.1, 0.101), (1.0, 1.001)]       # nothing between 0.1 s and 1.0 s
    navs = [(0.5, 1.0)]
    out = analyse(navs, {1.0: 0.5005}, setpoints, period)
    assert out["matched"] == 0
