"""SPEC 12, COLA2's controller: request merge, 0.3 s expiry on stamp, co-publishing, hold."""
import pytest

from g500_onshore.params import load_vehicle
from g500_onshore.vehicle.cola2 import (CONTROLLER_FRAME, HOLD_REQUESTER, BodyForceRequest, Cola2Controller,
                                        Priority, RequestMerger, ThrusterSwitch, vehicle_thrusters)
from g500_onshore.params import load_cola2_side

FREE = (False,) * 6


def req(stamp, who, prio, w, disable=FREE):
    return BodyForceRequest(stamp, who, int(prio), tuple(float(v) for v in w), disable)


@pytest.fixture(scope="module")
def thrusters():
    return vehicle_thrusters(load_vehicle(), load_cola2_side())


def test_request_expires_0_3_s_after_its_stamp_not_its_arrival():
    m = RequestMerger()
    m.add(req(10.0, "bridge", Priority.NORMAL, (5, 0, 0, 0, 0, 0)), now=10.2)
    assert m.merge(10.29).wrench[0] == 5.0
    assert m.merge(10.31).empty                       # stamp + 0.3 s, whatever the arrival
    m.add(req(20.0, "late", Priority.NORMAL, (1, 0, 0, 0, 0, 0)), now=20.35)
    assert m.expired_on_arrival == 1 and m.merge(20.35).empty


def test_newest_request_per_requester_replaces_the_previous():
    m = RequestMerger()
    m.add(req(0.0, "a", Priority.NORMAL, (5, 0, 0, 0, 0, 0)))
    m.add(req(0.1, "a", Priority.NORMAL, (7, 0, 0, 0, 0, 0)))
    assert m.merge(0.1).wrench[0] == 7.0


def test_highest_priority_wins_and_equal_priorities_add():
    m = RequestMerger()
    m.add(req(0.0, "captain", Priority.NORMAL, (5, 1, 0, 0, 0, 0)))
    m.add(req(0.0, "bridge", Priority.NORMAL, (3, 2, 0, 0, 0, 0)))
    mg = m.merge(0.1)
    assert mg.wrench[:2] == (8.0, 3.0) and mg.winner == "bridge+captain"
    m.add(req(0.0, "safety", Priority.SAFETY, (-1, 0, -9, 0, 0, 0)))
    mg = m.merge(0.1)
    assert mg.wrench[0] == -1.0 and mg.wrench[2] == -9.0 and mg.winner == "safety"
    assert mg.wrench[1] == 0.0                        # the safety request commands y too (0)


def test_disable_axis_means_not_commanded_by_that_request():
    m = RequestMerger()
    m.add(req(0.0, "bridge", Priority.NORMAL, (3, 0, 2, 0, 0, 1)))
    # the higher-priority request leaves x and yaw to the others
    m.add(req(0.0, "safety", Priority.SAFETY, (99, 0, -9, 0, 0, 99), (True, False, False, True, True, True)))
    mg = m.merge(0.1)
    assert mg.wrench[0] == 3.0 and mg.wrench[5] == 1.0 and mg.wrench[2] == -9.0
    assert mg.priority[0] == Priority.NORMAL and mg.priority[2] == Priority.SAFETY
    only_roll = RequestMerger()
    only_roll.add(req(0.0, "x", Priority.NORMAL, (1, 1, 1, 1, 1, 1), (True,) * 6))
    assert only_roll.merge(0.0).empty


def test_thrusters_switch_and_start_state():
    assert not ThrusterSwitch().enabled                     # COLA2's Girona500 starts disabled
    sw = ThrusterSwitch(enabled_at_start=True)
    assert sw.disable() == (True, "thrusters disabled") and not sw.enabled
    assert sw.enable()[0] and sw.enabled


def test_controller_publishes_framed_base_link_and_zeros_when_disabled_or_navigation_stale(thrusters):
    c = Cola2Controller(thrusters)
    c.navigation(0.0, 5.0, (0, 0, 0, 0))
    c.request(req(0.0, "bridge", Priority.NORMAL, (40, 0, 0, 0, 0, 0)))
    out = c.step(0.1, enabled=True)
    assert out.frame_id == CONTROLLER_FRAME == "girona500/base_link"
    assert out.winner == "bridge" and out.setpoints[0] < 0 and out.setpoints[1] < 0   # forward: negative
    assert c.step(0.1, enabled=False).setpoints == (0.0,) * 5
    c.request(req(1.2, "bridge", Priority.NORMAL, (40, 0, 0, 0, 0, 0)))
    out = c.step(1.2, enabled=True)                   # navigation 1.2 s old
    assert out.setpoints == (0.0,) * 5 and out.reason == "navigation stale"


def test_allocation_uses_the_vehicles_matrix(thrusters):
    c = Cola2Controller(thrusters)
    c.navigation(0.0, 0.5, (0, 0, 0, 0))
    c.request(req(0.0, "bridge", Priority.NORMAL, (0, 0, 0, 0, 0, 10)))       # yaw to starboard
    sp = c.step(0.0, True).setpoints
    # COLA2's matrix: N = -l f_port + l f_starboard -> starboard pushes astern (+), port ahead (-)
    assert sp[0] < 0 < sp[1]


def test_zero_velocity_hold_below_one_metre_with_no_request(thrusters):
    c = Cola2Controller(thrusters)
    c.navigation(0.0, 0.5, (0.5, 0, 0, 0))
    out = c.step(0.0, True)
    assert out.setpoints == (0.0,) * 5 and out.winner == ""       # above 1 m: nothing
    c.navigation(0.1, 3.0, (0.5, 0.0, 0.0, 0.0))
    out = c.step(0.1, True)
    assert out.winner == HOLD_REQUESTER and out.wrench[0] < 0     # brakes the forward speed
    assert out.setpoints[0] > 0 and out.setpoints[1] > 0          # astern
    # any request (even at a low priority) replaces the hold
    c.request(req(0.2, "bridge", Priority.TELEOPERATION_LOW, (0, 0, 0, 0, 0, 0)))
    assert c.step(0.2, True).winner == "bridge"
    assert c.wins[HOLD_REQUESTER] == 1 and c.wins["bridge"] == 1


def test_hold_priority_is_safety_low(thrusters):
    c = Cola2Controller(thrusters)
    r = c.hold.request(0.0, (0.1, 0.0, 0.0, 0.0))
    assert r.priority == Priority.SAFETY_LOW == 5


def test_vehicle_allocates_with_its_own_matrix_whatever_the_bridge_believes():
    bridge_believes = load_vehicle(overrides={"thrusters.configuration": "article"})
    th = vehicle_thrusters(bridge_believes, load_cola2_side())
    assert th.T[3].tolist() == [-0.2432, 0.2432, 0.0, 0.0, 0.0]           # COLA2's, from cola2_girona500.yaml


def test_cola2_side_file_is_validated():
    from g500_onshore.params import ParameterError

    s = load_cola2_side()
    assert s.thrust_matrix == "cola2" and s.thrusters_enabled_at_start is False    # COLA2's Girona500
    with pytest.raises(ParameterError, match="cola2.thrust_matrix"):
        load_cola2_side(overrides={"thrust_matrix": "mirror"})
    with pytest.raises(ParameterError, match="cola2.safety_status_period"):
        load_cola2_side(overrides={"safety_status_period": 5.0})
