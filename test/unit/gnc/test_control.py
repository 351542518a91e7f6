"""The default (pathframe) controller's along-track bound: the path before the speed."""
from __future__ import annotations

import math

import pytest

from g500_onshore.params import load_controller, load_vehicle
from g500_onshore.gnc.control import Controller
from g500_onshore.vehicle.thrusters import ThrusterModel

START, TARGET = (0.0, 0.0, 2.0), (100.0, 0.0, 2.0)      # a leg due North at 2 m


def _wrench(cross_error: float, head_disturbance: float, along_share: float | None = None, *,
            yaw: float = 0.0, speed: float = 0.0):
    over = {} if along_share is None else {"modes.pathframe.along_share": along_share}
    c = Controller(load_controller(mode="pathframe", overrides=over), load_vehicle())
    c.disturbance = (-head_disturbance, 0.0, 0.0, 0.0)    # pushing the vehicle back along the leg
    w, _, _, _ = c.update_values(0.0, 10.0, cross_error, 2.0, yaw, speed, 0.0, 0.0, 0.0, START, TARGET, yaw, False)
    return c, w


@pytest.fixture(scope="module")
def tm() -> ThrusterModel:
    return ThrusterModel(load_vehicle().thrusters, saturation="priority")


def test_a_head_current_gets_the_surge_thrust_left_after_heave_and_yaw(tm) -> None:
    c, w = _wrench(0.0, 150.0)
    room = tm.headroom((0.0, w[1], w[2], w[3]), (1.0, 0.0, 0.0, 0.0))
    assert w[0] == pytest.approx(c.along_share * room, rel=1e-6)
    assert w[0] > 0.8 * 2 * min(tm.max_positive, tm.max_negative)   # more than the old fixed 80 % bound
    assert not tm.allocate(list(w)).saturated


def test_the_cross_track_force_is_served_before_the_along_one(tm) -> None:
    # heading 40 deg off the leg (crabbing into a current): the surge and sway thrusters share
    # the along and the cross force; against a strong head disturbance the along demand is
    # more than they have, and it is the along force that gives way
    crab = math.radians(-40.0)

    def along(w):   # the body wrench's components along / across the leg (course 0 = North)
        return w[0] * math.cos(crab) - w[1] * math.sin(crab)

    def cross(w):
        return w[0] * math.sin(crab) + w[1] * math.cos(crab)

    for e in (0.0, 0.05, 0.1, 0.2):
        _, w = _wrench(e, 150.0, yaw=crab)
        _, starved = _wrench(e, 150.0, along_share=0.01, yaw=crab)
        assert cross(w) == pytest.approx(cross(starved), abs=1e-6)   # the cross force in full
        assert along(starved) < along(w)
        assert not tm.allocate(list(w)).saturated                    # so no scaling cuts it
        ux, uy = math.cos(crab), -math.sin(crab)     # the leg's direction in the body frame
        room = tm.headroom((w[0] - along(w) * ux, w[1] - along(w) * uy, w[2], w[3]), (ux, uy, 0.0, 0.0))
        assert along(w) == pytest.approx(0.9 * room, rel=1e-6)       # capped at its share of the rest


def test_within_the_room_the_along_force_is_not_touched(tm) -> None:
    _, small = _wrench(0.0, 0.0, along_share=1.0, speed=0.55)
    _, tight = _wrench(0.0, 0.0, along_share=0.05, speed=0.55)
    assert abs(tight[0]) < abs(small[0])
    _, again = _wrench(0.0, 0.0, along_share=0.9, speed=0.55)
    assert again[0] == pytest.approx(small[0])      # the speed loop's own demand fits in 90 %
    assert math.isfinite(again[0])


def test_when_yaw_alone_saturates_the_along_force_keeps_its_floor(tm) -> None:
    # a large yaw error: the yaw moment alone is more than the surge thrusters give, so no
    # room is left; the along force still keeps along_floor of the surge thrust (the vehicle
    # keeps moving along the leg while the allocation cuts surge and sway)
    over = {"modes.pathframe.along_floor": 0.3}
    c = Controller(load_controller(mode="pathframe", overrides=over), load_vehicle())
    c.disturbance = (-150.0, 0.0, 0.0, 0.0)
    w, _, _, _ = c.update_values(0.0, 10.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, START, TARGET, math.radians(170.0),
                                 False)
    assert tm.headroom((0.0, w[1], w[2], w[3]), (1.0, 0.0, 0.0, 0.0)) == 0.0
    assert w[0] == pytest.approx(0.3 * c.along_limit)
    c0 = Controller(load_controller(mode="pathframe", overrides={"modes.pathframe.along_floor": 0.0}), load_vehicle())
    c0.disturbance = c.disturbance
    w0, _, _, _ = c0.update_values(0.0, 10.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, START, TARGET, math.radians(170.0),
                                   False)
    assert w0[0] == 0.0
