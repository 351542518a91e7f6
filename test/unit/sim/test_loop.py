"""Headless closed loop (issue 4): the default mission in both modes and the scenario bars."""
from __future__ import annotations

import math
from dataclasses import replace

import pytest

from g500_onshore.params import ParameterError, load_mission, load_scenario, parse_mission
from g500_onshore.sim.loop import simulate_mission


@pytest.fixture(scope="module")
def mission():
    return load_mission()


@pytest.fixture(scope="module")
def paper_paper(mission):
    res = simulate_mission(mission, load_scenario("paper"), keep_series=True)
    res.summary["_series"] = res.series
    return res.summary


@pytest.fixture(scope="module")
def harsh_default(mission):
    return simulate_mission(mission, load_scenario("harsh")).summary


def test_paper_scenario_meets_its_bar(paper_paper) -> None:
    s = paper_paper
    assert s["mode"] == "paper"
    assert s["completed"]
    assert s["rmse"] <= 0.03                      # SPEC 8: paper scenario RMSE <= 0.03 m
    assert s["samples"] > 1000
    # perfect navigation: the navigation-based figures equal the true ones
    assert s["nav_rmse"] == pytest.approx(s["rmse"], rel=1e-9)


def test_paper_mode_leaves_the_articles_steady_depth_error(paper_paper) -> None:
    # Table 3's Down PID alone against ~81 N of buoyancy: (B - W) / K_P ~ 0.54 m above target
    s = paper_paper
    assert s["depth_error_mean"] == pytest.approx(-81.35 / 151.366, abs=0.05)


def test_harsh_scenario_default_mode_meets_its_bars(harsh_default) -> None:
    s = harsh_default
    assert s["mode"] == "pathframe"
    assert s["completed"] and s["mission_time"] <= 300.0
    assert s["rmse"] <= 0.10
    assert s["depth_reached"] and s["depth_rmse"] <= 0.2
    # noisy navigation: what the bridge saw is worse than where the vehicle was
    assert s["nav_rmse"] > s["rmse"]
    assert s["link"]["uplink"]["dropped"] > 0


def test_pathframe_mode_beats_paper_mode_under_current(mission, harsh_default) -> None:
    paper = simulate_mission(mission, replace(load_scenario("harsh"), mode="paper")).summary
    assert paper["completed"]
    assert harsh_default["rmse"] < 0.5 * paper["rmse"]


def test_default_mission_completes_in_both_modes_without_disturbance(mission) -> None:
    s = simulate_mission(mission, replace(load_scenario("paper"), mode="pathframe")).summary
    assert s["completed"] and s["rmse"] <= 0.03 and s["depth_rmse"] <= 0.05


def test_same_seed_same_run(mission) -> None:
    sc = replace(load_scenario("harsh"), max_time=60.0)
    a = simulate_mission(mission, sc).summary
    b = simulate_mission(mission, sc).summary
    assert a["rmse"] == b["rmse"] and a["nav_rmse"] == b["nav_rmse"]
    c = simulate_mission(mission, replace(sc, seed=2)).summary
    assert c["nav_rmse"] != a["nav_rmse"]


def test_the_series_follow_the_path(paper_paper) -> None:
    import numpy as np

    assert paper_paper["final_waypoint"] == 4 == paper_paper["waypoints"]    # numbered 1..n: the last one
    seg = paper_paper["_series"]["segment"]
    assert np.all(np.diff(seg) >= 0) and seg[0] == 0 and seg[-1] == 2   # legs flown in order
    e = paper_paper["_series"]["e"]
    assert np.nanmax(np.abs(e)) < 0.1


def test_a_mission_that_cannot_finish_in_time_is_reported_not_completed(mission) -> None:
    s = simulate_mission(mission, replace(load_scenario("paper"), max_time=30.0)).summary
    assert not s["completed"]
    assert s["mission_time"] == pytest.approx(30.0, abs=0.1)


def test_start_away_from_the_path_flies_a_first_leg_from_there() -> None:
    m = parse_mission({"waypoints": [[0, 0, 2], [20, 0, 2]]})
    s = simulate_mission(m, replace(load_scenario("paper"), start=(-5.0, 3.0, 2.0, 0.0))).summary
    assert s["completed"]


def test_a_one_waypoint_mission_is_refused() -> None:
    with pytest.raises(ParameterError):
        parse_mission({"waypoints": [[0, 0, 2]]})
    assert math.isfinite(load_scenario("harsh").link.delay)


def test_mission_mapping_round_trips() -> None:
    from g500_onshore.params import mission_to_mapping

    for data in ({"coverage": {"corner1": [0, 0], "corner2": [40, 20], "width": -20, "radius": 5, "depth": 4}},
                 {"waypoints": [[0, 0, 2], {"position": [10, 0, 2], "acceptance_radius": 2.0}, [10, 10, 3]],
                  "yaw_tolerance_deg": 2.0}):
        spec = parse_mission(data)
        again = parse_mission(mission_to_mapping(spec))
        assert replace(again, origin="") == replace(spec, origin="")
