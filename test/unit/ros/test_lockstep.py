"""LockstepGate: when the simulated vehicle may advance its clock (ros/lockstep.py)."""
from __future__ import annotations

import math

import pytest

from g500_onshore.ros.lockstep import LockstepGate, stamp_key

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
