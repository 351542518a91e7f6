"""The whole-mission kernel (sim/fastloop.py, issue 23) against the readable loop, run by
run: robustness-grid cells (every plant, both lags and thrust scales, every delay, both
losses, currents, seeds), outages that latch the bridge's safety, a start off the first
waypoint, a pure descent leg; the scope function and the fallback to the readable loop."""
from __future__ import annotations

import functools
import math
from dataclasses import replace

import pytest

pytest.importorskip("numba")

from g500_onshore.params import (LinkParams, load_bridge, load_controller, load_mission,  # noqa: E402
                                 load_scenario, load_vehicle, parse_mission, parse_scenario)
from g500_onshore.sim import fastloop                                       # noqa: E402
from g500_onshore.sim.campaign.grid import expand, load_campaign            # noqa: E402
from g500_onshore.sim.campaign.runs import RunTask, fly                     # noqa: E402
from g500_onshore.sim.loop import simulate_mission                          # noqa: E402

KW = dict(vehicle=load_vehicle(), controller=load_controller(), bridge=load_bridge())
GRID = load_campaign("config/campaigns/robustness.yaml")


@functools.lru_cache(maxsize=None)
def _runs() -> list:
    """The grid's 5184 runs, expanded on first use (2 s: not at collection, in every worker)."""
    return expand(GRID)


#: a deterministic sample of the 5184 cells: all six plants, lag 0 / 0.2 s, thrust 1 / 0.85,
#: delay 0 / 0.15 / 0.3 / 0.5 s, loss 5 / 30 %, currents of 0 / 0.2 / 0.4 m/s, seeds 1-3
CELLS = (0, 777, 1555, 2333, 3111, 3889, 4667, 5183)


def _same(fast: dict, readable: dict) -> None:
    assert fast["engine"] == "fast", fast["engine_reason"]
    for k in fastloop.SUMMARY_KEYS:
        a, b = fast[k], readable[k]
        if isinstance(a, float) and math.isnan(a):
            assert isinstance(b, float) and math.isnan(b), k
        else:
            assert a == b, (k, a, b)                 # identical, not merely within 0.1 %
    for k, v in fast["filter"].items():
        assert v == readable["filter"][k], k


def _both(mission, scenario) -> tuple[dict, dict]:
    return (fastloop.simulate_fast(mission, scenario, **KW).summary,
            simulate_mission(mission, scenario, **KW).summary)


@pytest.mark.parametrize("index", CELLS)
def test_a_robustness_grid_cell_flies_identically(index: int) -> None:
    run = _runs()[index]
    # the cell as the grid flies it, but for the time limit: 200 s (the harbour mission takes
    # 181 s; a cell that fails it would fly on to 600 s, which the test need not wait for)
    fast, readable = _both(GRID.mission, parse_scenario({**run.scenario, "max_time": 200.0}))
    _same(fast, readable)
    assert fast["samples"] > 500             # (a cell may fail its mission: alike on both)


def test_outages_latch_the_bridge_and_the_mission_times_out_alike() -> None:
    # 6 s without the link: navigation stale (safety), then latched after 5 s; the supervisor's
    # status lost while navigation arrives later latches too; the run ends on the time limit
    sc = replace(load_scenario("harsh"), max_time=60.0,
                 link=LinkParams(delay=0.15, jitter=0.05, loss=0.1, outages=((20.0, 6.0), (40.0, 2.0))))
    fast, readable = _both(load_mission(), sc)
    _same(fast, readable)
    assert not readable["completed"] and readable["link"]["uplink"]["dropped_outage"] > 100


@pytest.mark.parametrize("start", ({"north": -4.0, "east": 3.0, "depth": 0.5, "yaw_deg": 40.0},
                                   {"north": 0.0, "east": 0.0, "depth": 0.5, "yaw_deg": -30.0}))
def test_off_the_first_waypoint_a_descent_leg_and_a_perfect_link(start: dict) -> None:
    # the first leg runs from the start to waypoint 0; from above it, a pure descent (a leg
    # with no course of its own takes the next leg's)
    mission = parse_mission({"waypoints": [[0.0, 0.0, 3.0], [12.0, 5.0, 4.0], [0.0, 8.0, 3.0]],
                             "acceptance_radius": 1.0, "yaw_tolerance_deg": 3.0}, "test")
    sc = parse_scenario({"name": "t", "start": start, "max_time": 100.0, "seed": 3,
                         "current": {"speed": 0.1, "direction_deg": 200.0},
                         "plant": {"thruster_time_constant": 0.1, "coefficients": "previous"}})
    fast, readable = _both(mission, sc)          # no noise, a perfect link
    _same(fast, readable)
    noisy = replace(sc, navigation_noise=load_scenario("harsh").navigation_noise, link=load_scenario("harsh").link)
    _same(*_both(mission, noisy))


def test_what_the_kernel_does_not_implement_falls_back_to_the_readable_loop() -> None:
    harsh = load_scenario("harsh")
    assert fastloop.supports(load_mission(), harsh) == (True, "")
    assert not fastloop.supports(load_mission(), replace(harsh, vehicle_side="passive"))[0]
    assert not fastloop.supports(load_mission(), replace(harsh, mode="paper"))[0]
    assert not fastloop.supports(load_mission(), replace(harsh, safety_events=((1.0, 2, "x"),)))[0]
    assert not fastloop.supports(load_mission(), harsh, keep_series=True)[0]
    short = replace(harsh, max_time=5.0)
    s = fastloop.simulate_fast(load_mission(), replace(short, mode="paper"), **KW).summary
    assert s["engine"] == "readable" and "paper" in s["engine_reason"]
    assert s["rmse"] == simulate_mission(load_mission(), replace(short, mode="paper"), **KW).summary["rmse"]
    # a 70 s outage: the vehicle's 60 s heartbeat rule fires (abort and surface), which the
    # kernel leaves to the readable loop: the run is flown there from the start
    sc = replace(harsh, max_time=75.0, link=LinkParams(delay=0.15, outages=((1.0, 70.0),)))
    s = fastloop.simulate_fast(load_mission(), sc, **KW).summary
    r = simulate_mission(load_mission(), sc, **KW).summary
    assert s["engine"] == "readable" and "heartbeat" in s["engine_reason"]
    assert r["recovery_actions"] and s == {**r, "wall_time": s["wall_time"], "real_time_factor":
                                           s["real_time_factor"], "engine": "readable",
                                           "engine_reason": s["engine_reason"]}


def test_a_campaign_run_gives_the_same_row_on_both_engines() -> None:
    run = _runs()[CELLS[3]]
    _, fast = fly(RunTask(run.index, GRID.mission, run.scenario, engine="fast"))
    _, readable = fly(RunTask(run.index, GRID.mission, run.scenario, engine="readable"))
    assert {k: v for k, v in fast.items() if k != "wall_time"} == \
        {k: v for k, v in readable.items() if k != "wall_time"}


@pytest.mark.parametrize("hits, recompiled", [({}, False), ({"sig": 1}, True)])
def test_make_setup_recompiles_only_a_kernel_loaded_from_the_cache(monkeypatch, hits, recompiled) -> None:
    """``compile_all(recompile=True)`` (make setup): a warm-up that compiled the kernel (no
    cache, a fresh clone) is not compiled twice; one that loaded it from numba's cache is
    compiled again (that cache does not see changes to the helper kernels compiled into it)."""
    from collections import Counter
    from types import SimpleNamespace

    calls = []
    fly = SimpleNamespace(stats=SimpleNamespace(cache_hits=Counter(hits)), recompile=lambda: calls.append(1))
    monkeypatch.setattr(fastloop, "load", lambda: SimpleNamespace(fly=fly))
    monkeypatch.setattr(fastloop, "simulate_fast", lambda m, s: SimpleNamespace(summary={"engine": "fast"}))
    fastloop.compile_all(recompile=True)
    assert bool(calls) is recompiled
