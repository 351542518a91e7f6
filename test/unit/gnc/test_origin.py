"""A mission in latitude/longitude against the navigator's live NavSts.origin (issue 20)."""
from __future__ import annotations

import math

import pytest

from g500_onshore import geodesy
from g500_onshore.gnc.origin import NavigatorOrigin, origin_distance
from g500_onshore.params import load_bridge

ORIGIN = (41.7775, 3.0345)
TOL = load_bridge().cola2.origin_tolerance


def shifted(north: float, east: float) -> tuple[float, float]:
    return geodesy.ned_to_latlon(north, east, ORIGIN)


def test_the_tolerance_is_a_metre_in_the_file() -> None:
    assert TOL == 1.0


def test_a_ned_mission_is_never_checked() -> None:
    c = NavigatorOrigin(None, TOL)
    c.observe(0.0, 0.0)
    assert c.problem() == c.running_problem() == "" and c.status() == {"mission_origin": "(NED mission)"}


def test_refused_until_a_usable_origin_arrives_and_nothing_pauses_before() -> None:
    c = NavigatorOrigin(ORIGIN, TOL)
    assert "no navigation with a usable NavSts.origin" in c.problem()
    assert c.running_problem() == ""              # autonomy cannot drive yet anyway
    c.observe(*ORIGIN)
    assert c.problem() == "" and c.status()["origin_offset_m"] == "0.00"


@pytest.mark.parametrize("bad", [(0.0, 0.0), (math.nan, 3.0), (95.0, 3.0)])
def test_an_unusable_origin_refuses_and_pauses(bad) -> None:
    c = NavigatorOrigin(ORIGIN, TOL)
    c.observe(*ORIGIN)
    c.observe(*bad)
    assert "not a usable origin" in c.problem() and c.running_problem() == c.problem()
    c.observe(*ORIGIN)                            # valid again: flies again (after a resume)
    assert c.problem() == ""


def test_within_the_tolerance_flies_beyond_it_is_refused_with_the_distance() -> None:
    c = NavigatorOrigin(ORIGIN, TOL)
    c.observe(*shifted(0.6, -0.6))                # 0.85 m
    assert c.problem() == ""
    c.observe(*shifted(30.0, 40.0))               # the navigator reset 50 m away
    why = c.running_problem()
    assert "50.0 m from the origin the mission was converted about" in why
    assert "cola2.origin_tolerance = 1 m" in why and c.status()["origin_offset_m"] == "50.00"


def test_origin_distance_is_the_waypoints_shift() -> None:
    b = shifted(120.0, -35.0)
    assert origin_distance(ORIGIN, b) == pytest.approx(math.hypot(120.0, -35.0), abs=1e-6)


def test_bad_construction_is_a_clear_error() -> None:
    with pytest.raises(ValueError, match="invalid-navigation"):
        NavigatorOrigin((0.0, 0.0), TOL)
    with pytest.raises(ValueError, match="tolerance"):
        NavigatorOrigin(ORIGIN, 0.0)
