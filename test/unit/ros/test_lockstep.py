"""LockstepGate: when the simulated vehicle may advance its clock (ros/lockstep.py)."""
from __future__ import annotations

import math

import pytest

from g500_onshore.ros.lockstep import LockstepGate, progress_answer, stamp_key

P, DT = 0.1, 0.01


def test_holds_on_each_unanswered_tick_and_only_there() -> None:
    g = LockstepGate(P, DT, start=0.0)
    assert g.blocked(0.05) is None
    assert g.blocked(0.09) is None
    assert "cycle at t = 0.10" in g.blocked(0.1)
    g.answer(0.1, now=0.1)
    assert g.blocked(0.1) is None
    assert g.blocked(0.19) is None
    assert g.blocked(0.2) is not None


def test_a_stamp_from_the_future_does_not_open_the_gate_ahead() -> None:
    g = LockstepGate(P, DT)
    g.answer(50.0, now=0.1)
    assert g.newest == pytest.approx(0.1)
    assert g.blocked(0.2) is not None


def test_waits_for_setpoints_in_flight_only_once_they_are_due() -> None:
    g = LockstepGate(P, DT)
    g.in_flight(0.1, 0.253, now=0.1)          # the emulator received it: the cycle is answered
    assert g.blocked(0.1) is None
    g.answer(0.2, now=0.2)
    assert g.blocked(0.25) is None             # not due yet
    assert "due at t = 0.253" in g.blocked(0.26)
    g.arrived(0.1, now=0.26)
    assert g.blocked(0.26) is None
    assert g.pending() == 0


def test_a_lost_setpoint_answers_its_cycle_and_is_never_waited_for() -> None:
    g = LockstepGate(P, DT)
    g.in_flight(0.1, math.nan, now=0.1)
    g.in_flight(0.2, None, now=0.2)
    assert g.lost == 2
    assert g.blocked(0.29) is None and g.pending() == 0


def test_arrival_before_the_emulators_report_is_matched() -> None:
    g = LockstepGate(P, DT)
    g.arrived(0.1, now=0.1)
    g.in_flight(0.1, 0.1, now=0.1)
    assert g.pending() == 0 and g.blocked(0.15) is None


def test_duplicate_stamps_are_counted_one_by_one() -> None:
    g = LockstepGate(P, DT)
    for _ in range(3):                          # e.g. the bridge's three shutdown messages
        g.in_flight(0.1, 0.15, now=0.1)
    g.arrived(0.1, now=0.15)
    assert g.pending() == 2 and g.blocked(0.15) is not None


def test_guard_expiry_advances_one_period_and_holds_again() -> None:
    g = LockstepGate(P, DT)
    assert g.blocked(0.1) is not None
    g.expire(0.1)                               # the bridge never answered at 0.1, e.g. stopped
    assert g.expired == 1
    assert g.blocked(0.1) is None and g.blocked(0.19) is None
    assert g.blocked(0.2) is not None           # still no bridge: the next tick waits again
    g.answer(0.21, now=0.21)                    # a late answer off the grid realigns on the next
    assert g.blocked(0.3) is None and g.blocked(0.31) is not None


def test_expiry_forgets_only_what_was_overdue() -> None:
    g = LockstepGate(P, DT)
    g.in_flight(0.1, 0.2, now=0.1)
    g.in_flight(0.2, 0.5, now=0.2)
    g.expire(0.3)
    assert g.pending() == 1


def test_stamp_key_matches_ros_nanoseconds() -> None:
    assert stamp_key(0.1) == 100_000_000
    assert stamp_key(141.9) == stamp_key(141 + 1e-9 * 900_000_000)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_bad_period_is_refused(bad: float) -> None:
    with pytest.raises(ValueError, match="period"):
        LockstepGate(bad, DT)


# ---------------------------------------------------------------- navigation (issue 21)
def _answered(g: LockstepGate, upto: float) -> None:
    k = 1
    while k * P <= upto + 1e-9:
        g.answer(k * P, now=k * P)
        k += 1


def test_navigation_is_not_waited_for_until_an_emulator_reports_it() -> None:
    g = LockstepGate(P, DT)
    _answered(g, 1.0)
    g.nav_published(0.05)
    assert g.blocked(0.5) is None and not g.nav_active


def test_holds_until_the_navigation_due_ashore_is_delivered() -> None:
    g = LockstepGate(P, DT)
    _answered(g, 1.0)
    g.nav_in_flight(0.05, 0.21)                 # the emulator holds it until t = 0.21
    g.nav_delivered(0.20)
    assert g.blocked(0.20) is None
    assert "navigation due ashore at t = 0.210" in g.blocked(0.21)
    g.nav_delivered(0.21)
    assert g.blocked(0.21) is None and g.nav_pending() == 0


def test_a_fix_reported_after_its_delivery_is_not_waited_for() -> None:
    g = LockstepGate(P, DT)
    _answered(g, 1.0)
    g.nav_delivered(0.30)
    g.nav_in_flight(0.10, 0.25)                 # delivered on receipt, reported afterwards
    assert g.nav_pending() == 0 and g.blocked(0.3) is None


def test_holds_for_a_fix_the_emulator_has_not_received() -> None:
    g = LockstepGate(P, DT)
    _answered(g, 2.0)
    g.nav_in_flight(0.0, math.nan)              # a lost fix: counted, never waited for
    assert g.nav_lost == 1 and g.nav_active
    g.nav_published(1.0)
    assert g.blocked(1.04) is None              # less than half a period ago: no hold
    assert "receipt of the navigation stamped 1.000" in g.blocked(1.05)
    g.nav_in_flight(1.0, 1.2)
    assert g.blocked(1.05) is None


def test_expiry_stops_waiting_on_a_silent_emulator_until_it_reports_again() -> None:
    g = LockstepGate(P, DT)
    _answered(g, 2.0)
    g.nav_in_flight(0.5, 0.6)
    assert g.blocked(0.7) is not None
    g.expire(0.7)
    assert not g.nav_active and g.blocked(0.75) is None
    g.nav_published(0.75)                       # not awaited while inactive
    assert g.blocked(0.95) is None
    g.nav_in_flight(0.8, 0.9)
    assert g.nav_active and g.blocked(0.95) is not None


def test_a_cycle_that_sent_nothing_or_a_request_is_answered_by_its_progress_record() -> None:
    """body_force before the transit is measured (or the vehicle's safety acting): the bridge
    sends nothing; its progress record answers the cycle, so the clock does not wait a guard.
    A body force request is stamped at its send time in the vehicle's clock: its cycle's
    record answers too."""
    from g500_onshore.records import Progress

    g = LockstepGate(P, DT)
    assert g.blocked(0.1) is not None
    t = progress_answer(Progress(t=0.1, sent="nothing", reason="transit not measured yet").to_json())
    assert t == pytest.approx(0.1)
    g.answer(t, now=0.1)
    assert g.blocked(0.1) is None
    assert progress_answer(Progress(t=0.2, sent="body_force").to_json()) == pytest.approx(0.2)
    # setpoints carry their cycle's time and answer it themselves
    assert progress_answer(Progress(t=0.2, sent="setpoints").to_json()) is None
    # unreadable records answer nothing
    for bad in ('{"sent": "nothing"', '{"sent": "nothing", "t": null}', '["nothing"]', '{"sent":"nothing","t":true}'):
        assert progress_answer(bad) is None


def test_waits_for_the_bridge_to_receive_the_navigation_due_to_it() -> None:
    """Condition 5: a fix due ashore two periods ago and not received by the bridge holds the
    clock (a starved receiving thread); a lost fix is covered by the next one received."""
    g = LockstepGate(P, DT)
    g.bridge_received(0.0)                        # the bridge reports: condition 5 on
    g.answer(0.1, now=0.1)
    g.answer(0.2, now=0.2)
    # no emulator: due ashore when published
    g.nav_published(0.05)
    assert g.blocked(0.24) is None                # not yet two periods after it
    assert "bridge's receipt of the navigation stamped 0.050" in g.blocked(0.25)
    g.bridge_received(0.05 + 1e-9)                # its ROS time, rounded
    assert g.blocked(0.25) is None
    g.nav_published(0.10)                         # lost on the way ...
    g.nav_published(0.15)
    g.bridge_received(0.15)                       # ... the next one received covers it
    g.answer(0.3, now=0.3)
    assert g.blocked(0.35) is None


def test_through_the_emulator_the_bridge_is_awaited_from_the_fix_s_arrival() -> None:
    g = LockstepGate(P, DT)
    g.bridge_received(0.0)
    g.nav_in_flight(0.05, 0.20)                   # reaches the shore at 0.20
    g.nav_in_flight(0.10, math.nan)               # lost: never awaited
    for k in range(1, 5):
        g.answer(0.1 * k, now=0.1 * k)
    g.nav_delivered(0.20)
    assert g.blocked(0.39) is None
    assert "stamped 0.050" in g.blocked(0.40)
    g.expire(0.40)                                # a bridge that stopped answering: not awaited
    assert not g.ack_active
    g.nav_in_flight(0.15, 0.30)
    g.nav_delivered(0.30)
    g.answer(0.5, now=0.5)
    assert g.blocked(0.55) is None
    g.bridge_received(0.15)                       # it reports again: on again
    assert g.ack_active
