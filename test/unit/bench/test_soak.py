"""The soak's figures from synthetic samples (bench/soak.py)."""
from __future__ import annotations

import pytest

from g500_onshore.bench.soak import SoakSamples, soak_figures


def _by_name(figs):
    return {f.name.split(": ", 1)[1]: f for f in figs}


def test_flat_memory_and_latency_meet_the_bars() -> None:
    s = SoakSamples(t_start=0.0, t_end=7200.0, completed=True, bag_bytes=int(200e6), markers=80, marker_bytes=9000)
    s.rss = [(t, 60.0 + (5.0 if t < 300 else 0.0) + 0.0001 * t) for t in range(0, 7201, 60)]   # warm-up bump
    s.cpu_p99 = [(t, 0.5 + (0.01 if t % 120 else 0.0)) for t in range(0, 7201, 10)]
    s.reference_p99 = [(t, 0.2) for t in range(0, 7201, 10)]
    s.p99 = [(t, 0.5 + t / 3600.0) for t in range(0, 7201, 10)]     # wall: a busy machine, no bar
    s.track_points = [(7200.0, 1800)]
    f = _by_name(soak_figures(s))
    growth = f["bridge RSS growth per simulated hour (after the first tenth)"]
    assert growth.value == pytest.approx(0.36, abs=0.01) and growth.holds
    assert f["cycle p99 (CPU) last / first tenth, relative to the peer's"].holds
    assert f["cycle p99 (CPU) last / first tenth"].holds is None         # the machine's drift included
    assert f["peer's cycle p99 (CPU) last / first tenth"].value == pytest.approx(1.0)
    assert f["cycle p99 (wall) last / first tenth"].holds is None
    assert f["bag size per simulated hour"].value == pytest.approx(100.0)
    assert f["navigation rejected stale/future (lockstep)"].holds


def test_a_leak_and_a_slowdown_fail_and_an_unfinished_run_never_passes() -> None:
    s = SoakSamples(t_start=0.0, t_end=3600.0, completed=True)
    s.rss = [(t, 60.0 + 10.0 * t / 3600.0) for t in range(0, 3601, 60)]
    s.cpu_p99 = [(t, 0.5 + t / 3600.0) for t in range(0, 3601, 10)]
    s.reference_p99 = [(t, 0.2) for t in range(0, 3601, 10)]
    f = _by_name(soak_figures(s))
    assert f["bridge RSS growth per simulated hour (after the first tenth)"].holds is False
    assert f["cycle p99 (CPU) last / first tenth, relative to the peer's"].holds is False
    s.reference_p99 = []                                              # no peer: the bar cannot hold
    assert _by_name(soak_figures(s))["cycle p99 (CPU) last / first tenth, relative to the peer's"].holds is False
    s.rss = [(t, 60.0) for t in range(0, 3601, 60)]
    s.completed = False
    assert _by_name(soak_figures(s))["bridge RSS growth per simulated hour (after the first tenth)"].holds is False


def test_a_slower_machine_is_divided_out_and_only_the_bridges_own_growth_is_left() -> None:
    s = SoakSamples(t_start=0.0, t_end=7200.0, completed=True)
    machine = [(t, 1.0 + 0.5 * (t > 3600)) for t in range(0, 7201, 10)]     # 50 % slower later
    s.reference_p99 = [(t, 0.2 * m) for t, m in machine]
    s.cpu_p99 = [(t, 0.3 * m) for t, m in machine]
    f = _by_name(soak_figures(s))
    assert f["cycle p99 (CPU) last / first tenth"].value == pytest.approx(1.5)
    assert f["cycle p99 (CPU) last / first tenth, relative to the peer's"].value == pytest.approx(1.0)
    assert f["cycle p99 (CPU) last / first tenth, relative to the peer's"].holds
    s.cpu_p99 = [(t, 0.3 * m * (1.0 + 0.3 * (t > 6000))) for t, m in machine]   # and the bridge 30 %
    rel = _by_name(soak_figures(s))["cycle p99 (CPU) last / first tenth, relative to the peer's"]
    assert rel.value == pytest.approx(1.3) and rel.holds is False


def test_the_trend_uses_the_whole_run_and_an_outlying_tenth_barely_moves_it() -> None:
    s = SoakSamples(t_start=0.0, t_end=7200.0, completed=True)
    s.reference_p99 = [(t, 0.2) for t in range(0, 7201, 10)]
    s.cpu_p99 = [(t, 0.3 * (1.3 if t > 6480 else 1.0)) for t in range(0, 7201, 10)]   # only the last tenth
    f = _by_name(soak_figures(s))
    name = "cycle p99 (CPU) relative to the peer's, the trend's last / first tenth"
    assert f["cycle p99 (CPU) last / first tenth, relative to the peer's"].value == pytest.approx(1.3)
    assert 1.0 < f[name].value < 1.15 and f[name].holds is None        # reported beside, no bar
    s.cpu_p99 = [(t, 0.3 * (1.0 + 0.5 * t / 7200.0)) for t in range(0, 7201, 10)]   # steady growth
    assert _by_name(soak_figures(s))[name].value == pytest.approx(1.425 / 1.025, rel=0.05)
    s.reference_p99 = []
    assert _by_name(soak_figures(s))[name].value != _by_name(soak_figures(s))[name].value   # nan: no peer
