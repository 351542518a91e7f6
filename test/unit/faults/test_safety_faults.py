"""Fault matrix, safety supervisor (issue 8, SPEC section 6) through ControlCycle.

A SafetySupervisorStatus asking to abort (RecoveryAction ABORT = 2) or surface
(ABORT_AND_SURFACE = 3, EMERGENCY_SURFACE = 4; DROP_WEIGHT = 5 too) during a leg: zero
autonomous thrust from the next cycle, the reason given, latched until resume, and resume
refused while the supervisor still asks. The bridge's zero is sent on the controller frame,
so it never outranks the vehicle's own COLA2 safety manoeuvre (e.g. surfacing).
"""
from __future__ import annotations

import pytest

from fault_helpers import drive, is_zero, straight_cycle, well_formed
from g500_onshore.records import JoySample, SafetySample

NAMES = {2: "ABORT", 3: "ABORT_AND_SURFACE", 4: "EMERGENCY_SURFACE", 5: "DROP_WEIGHT"}


@pytest.mark.parametrize("action", [2, 3, 4, 5], ids=lambda a: NAMES[a])
def test_supervisor_abort_or_surface_mid_leg(action):
    c = straight_cycle()
    before = drive(c, 0.0, 5.0)
    assert before[-1].command.source == "autonomy" and not is_zero(before[-1].command.setpoints)
    c.on_safety(SafetySample(5.0, status_code=1, recovery_action=action, error_string="battery low"), 5.0)
    out = drive(c, 5.0, 8.0)
    first = out[0]
    print(f"\n[safety {NAMES[action]}] zero from the first cycle after the request "
          f"(+{first.progress.t - 5.0:.2f} s); reason {first.command.reason!r}; frame {first.command.frame_id}")
    assert all(r.command.source == "safety" and is_zero(r.command.setpoints) for r in out)
    assert NAMES[action] in first.command.reason and "battery low" in first.command.reason
    assert first.command.frame_id == c.settings.arbiter.frame_ids["safety"]
    # resume refused while the supervisor still asks
    ok, refused = c.resume(8.0)
    assert not ok and "still requests" in refused
    assert drive(c, 8.0, 9.0)[0].command.source == "safety"
    # supervisor back to NONE: still latched (no surprise restart) ...
    c.on_safety(SafetySample(9.0, status_code=0, recovery_action=0), 9.0)
    latched = drive(c, 9.0, 11.0)
    assert all(r.command.source == "safety" and is_zero(r.command.setpoints) for r in latched)
    assert "latched: call resume" in latched[-1].command.reason
    # ... until resume
    ok, msg = c.resume(11.0)
    assert ok, msg
    back = drive(c, 11.0, 12.0)
    assert back[0].command.source == "autonomy" and not is_zero(back[0].command.setpoints)
    print(f"  resume while asked: {refused!r}; after NONE: {latched[-1].command.reason!r}; resume: {msg!r}")


@pytest.mark.parametrize("action", [0, 1], ids=["NONE", "INFORMATIVE"])
def test_supervisor_none_or_informative_does_not_stop(action):
    a, b = straight_cycle(), straight_cycle()
    ra, rb = drive(a, 0.0, 5.0), drive(b, 0.0, 5.0)
    b.on_safety(SafetySample(5.0, status_code=0, recovery_action=action, error_string="fyi"), 5.0)
    ra += drive(a, 5.0, 7.0)
    rb += drive(b, 5.0, 7.0)
    assert [r.command.setpoints for r in ra] == [r.command.setpoints for r in rb]
    assert all(r.command.source == "autonomy" for r in rb)


def test_unreadable_supervisor_status_is_an_abort():
    c = straight_cycle()
    drive(c, 0.0, 5.0)
    c.on_safety(SafetySample(5.0, recovery_action="???"), 5.0)      # type: ignore[arg-type]
    out = drive(c, 5.0, 6.0)
    print(f"\n[safety unreadable status] {out[0].command.reason!r}")
    assert all(r.command.source == "safety" and is_zero(r.command.setpoints) for r in out)


def test_joystick_outranks_supervisor_abort():
    """Operator above safety: with the supervisor asking to abort, the joystick still drives
    (the operator may need to bring the vehicle back); the safety reason is still reported."""
    c = straight_cycle()
    drive(c, 0.0, 5.0)
    c.on_safety(SafetySample(5.0, recovery_action=2), 5.0)
    axes = (0.0, 0.6, 0.0, 0.0, 0.0, 0.0)
    c.on_joystick(JoySample(5.0, axes, (0, 0)), 5.0)
    c.on_joystick(JoySample(5.02, axes, (1, 0)), 5.02)
    out = drive(c, 5.05, 6.0, joy=lambda now: JoySample(now, axes, (1, 0)))
    assert all(r.command.source == "joystick" and not is_zero(r.command.setpoints) for r in out)
    assert all(well_formed(r.command.setpoints) for r in out)
    assert "ABORT" in out[0].decision.safety_reason
    print(f"\n[safety abort + joystick] joystick drives; safety reason reported: {out[0].decision.safety_reason!r}")
