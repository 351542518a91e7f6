"""bench/campaign.py: the pool's figures fly the readable loop (on the fast engine a harbour
mission takes ~10 ms and 40 of them would time the pool's start-up)."""
from __future__ import annotations

from pathlib import Path

import pytest

from g500_onshore.bench import campaign as bcamp


class _Pool:
    def __init__(self, workers, initializer=None) -> None:
        self.workers = workers

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        return None


class _Outcome:
    def ordered(self):
        return [{"wall_time": 0.5, "completed": True}] * bcamp.RUNS


def test_the_pool_figures_ask_for_the_readable_loop(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    seen = {}

    def run_campaign(spec, pool, out, **kw):
        seen.update(kw, seeds=len(bcamp.expand(spec)), workers=pool.workers)
        return _Outcome()

    monkeypatch.setattr(bcamp, "LocalPool", _Pool)
    monkeypatch.setattr(bcamp, "run_campaign", run_campaign)
    monkeypatch.setattr(bcamp, "warm_up", lambda **kw: None)
    wall, loop, done = bcamp._campaign(2, tmp_path)
    assert seen["engine"] == "readable" and seen["seeds"] == bcamp.RUNS and seen["workers"] == 2
    assert loop == 0.5 and done == bcamp.RUNS and wall >= 0.0
    flown = []
    monkeypatch.setattr(bcamp, "fly", lambda task: (flown.append(task.engine), {"wall_time": 0.1}))
    bcamp._in_process()
    assert flown == ["readable"] * bcamp.RUNS
