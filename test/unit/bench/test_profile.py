"""bench/profile.py: the per-component table of the headless loop (issue 23)."""
from __future__ import annotations

from g500_onshore.bench.profile import component_times


def test_every_component_is_counted_once_per_call() -> None:
    rows, wall, cycles, steps = component_times("paper")
    calls = {label: n for label, n, _ in rows}
    assert calls["plant step (thruster lag + RK4)"] == steps - 1       # the loop's last k measures only
    assert calls["navigator sample (noise, NavSample)"] == steps
    assert calls["bridge: cycle step"] == cycles
    assert calls["cycle: EKF estimate to now"] == cycles
    assert "cycle: predictor predict (rollout)" not in calls            # the paper mode predicts nothing
    assert wall > 0.0 and all(t == t for _, _, t in rows)
