"""Fault matrix, operator joystick (issue 8, SPEC section 6) through ControlCycle.

Malformed Joy messages are ignored (counted, with a warning) and never take control; a
joystick that stops sending (or sends only garbage) while it holds control gives zero thrust
within the joystick timeout + one cycle; autonomy stays off until the resume service.
"""
from __future__ import annotations

import math

import pytest

from fault_helpers import CYCLE, JOY_TIMEOUT, drive, is_zero, straight_cycle, well_formed
from g500_onshore.gnc.joystick import joystick_wrench
from g500_onshore.records import JoySample

JS = straight_cycle().settings.arbiter.joystick
N_AXES, N_BUTTONS = JS.min_axes, JS.min_buttons       # 5 axes, 2 buttons with config/bridge.yaml
FWD = tuple(0.6 if i == JS.axes[0] else 0.0 for i in range(6))   # half ahead on surge


def joy(t, axes=FWD, take=0, stop=0, n_buttons=4):
    b = [0] * n_buttons
    if n_buttons > JS.button_take_control:
        b[JS.button_take_control] = take
    if n_buttons > JS.button_stop:
        b[JS.button_stop] = stop
    return JoySample(stamp=t, axes=tuple(axes), buttons=tuple(b))


def in_control(t0=5.0):
    """A cycle mid-leg whose operator has just taken control (release, then press)."""
    c = straight_cycle()
    drive(c, 0.0, t0)
    c.on_joystick(joy(t0, take=0), t0)
    c.on_joystick(joy(t0 + 0.02, take=1), t0 + 0.02)
    r = c.step(t0 + 0.05)
    assert r.command.source == "joystick" and not is_zero(r.command.setpoints)
    return c, t0 + 0.05


MALFORMED = {
    "no-axes": JoySample(0.0, (), (0, 1, 0, 0)),
    "3-axes": JoySample(0.0, (0.5, 0.5, 0.5), (1, 0, 0, 0)),
    f"{N_AXES - 1}-axes": JoySample(0.0, (0.5,) * (N_AXES - 1), (1, 0, 0, 0)),
    "no-buttons": JoySample(0.0, FWD, ()),
    "1-button": JoySample(0.0, FWD, (1,)),
    "nan-axis": JoySample(0.0, (math.nan,) + FWD[1:], (1, 0, 0, 0)),
    "inf-axis": JoySample(0.0, FWD[:1] + (math.inf,) + FWD[2:], (1, 0, 0, 0)),
    "axis-out-of-range": JoySample(0.0, FWD[:1] + (3.0,) + FWD[2:], (1, 0, 0, 0)),
    "nan-stamp": JoySample(math.nan, FWD, (1, 0, 0, 0)),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_malformed_joystick_ignored_while_autonomy_drives(case):
    """A stream of malformed messages, incl. ones with the take-control button pressed,
    changes nothing: same commands as a twin cycle that never saw them."""
    a, b = straight_cycle(), straight_cycle()
    ra = drive(a, 0.0, 5.0)
    rb = drive(b, 0.0, 5.0)
    template = MALFORMED[case]

    def bad(now):
        stamp = math.nan if math.isnan(template.stamp) else now
        return JoySample(stamp, template.axes, template.buttons)

    ra += drive(a, 5.0, 7.0)
    rb += drive(b, 5.0, 7.0, joy=bad)
    arb = b.arbiter
    print(f"\n[joy {case}] ignored {arb.malformed_joystick} of 40 messages; warning: {arb.last_warning!r}")
    assert arb.malformed_joystick >= 39 and arb.last_warning.startswith("joystick message ignored")
    assert arb.owner == "autonomy"
    assert [r.command.setpoints for r in ra] == [r.command.setpoints for r in rb]
    assert all(r.command.source == "autonomy" and well_formed(r.command.setpoints) for r in rb)


def _first_zero(results):
    return next(r for r in results if is_zero(r.command.setpoints))


@pytest.mark.parametrize("case", ["silence"] + [k for k in MALFORMED if k != "nan-stamp"] + ["nan-stamp"])
def test_joystick_lost_while_in_control_gives_zero_then_needs_resume(case):
    """The operator holds control and the joystick stops (or sends only garbage): zero
    within timeout + one cycle, still the operator's channel (no autonomy), until resume."""
    c, t = in_control()
    last_valid = t - 0.03                     # the press message at t0 + 0.02
    template = MALFORMED.get(case)

    def stream(now):
        if template is None:
            return None
        return JoySample(math.nan if math.isnan(template.stamp) else now, template.axes, template.buttons)

    out = drive(c, t, t + 3.0, joy=stream)
    z = _first_zero(out)
    latency = z.progress.t - last_valid
    print(f"\n[joy lost: {case}] zero {latency:.2f} s after the last valid message "
          f"(bar {JOY_TIMEOUT + CYCLE:.2f} s): source={z.command.source} reason={z.command.reason!r}")
    assert latency <= JOY_TIMEOUT + CYCLE + 1e-9
    assert z.command.source == "joystick" and "joystick lost" in z.command.reason
    after = [r for r in out if r.progress.t >= z.progress.t]
    assert all(is_zero(r.command.setpoints) and r.command.source == "joystick" for r in after)
    assert all(r.command.frame_id == "open_loop" for r in after)
    # autonomy does not come back by itself, not even with good navigation for 3 s ...
    assert c.arbiter.owner == "joystick"
    # ... only on resume
    ok, msg = c.resume(t + 3.0)
    assert ok, msg
    back = drive(c, t + 3.0, t + 4.0)
    assert back[0].command.source == "autonomy" and not is_zero(back[0].command.setpoints)


def test_joystick_commands_are_joystick_derived():
    c, t = in_control()
    out = drive(c, t, t + 1.0, joy=lambda now: joy(now, take=1))
    w = joystick_wrench(FWD, JS)
    expected = c._allocate_setpoints(w)
    assert all(r.command.source == "joystick" for r in out)
    assert all(r.command.setpoints == pytest.approx(expected, abs=1e-12) for r in out)
    print(f"\n[joy in control] wrench {w} -> setpoints {tuple(round(x, 3) for x in expected)} "
          f"frame {out[0].command.frame_id}")


def test_stuck_take_control_button_from_the_start_takes_control_once():
    """Button 0 held down from the first message on (stuck, or the operator's first message
    already carrying the press): the first message takes control (issue 14, item 1), once;
    the neutral axes command zero thrust, the safe direction."""
    c = straight_cycle()
    out = drive(c, 0.0, 5.0, joy=lambda now: joy(now, take=1, axes=(0.0,) * 6))
    print(f"\n[joy stuck take-control from start] owner={c.arbiter.owner}; sources "
          f"{sorted({r.command.source for r in out})}")
    assert c.arbiter.owner == "joystick"
    assert all(r.command.source == "joystick" and is_zero(r.command.setpoints) for r in out)
    assert c.resume(5.0)[0]
    out = drive(c, 5.0, 7.0, joy=lambda now: joy(now, take=1, axes=(0.0,) * 6))
    assert all(r.command.source == "autonomy" for r in out)          # held: not again


def test_first_joystick_message_pressed_drives_within_one_cycle():
    """Autonomy drives; the operator's first joystick message ever carries take-control down
    and the stick forward: the next cycle's setpoints are the joystick's."""
    c = straight_cycle()
    drive(c, 0.0, 5.0)
    c.on_joystick(joy(5.02, take=1), 5.02)
    r = c.step(5.1)
    assert r.command.source == "joystick" and r.command.frame_id == "open_loop"
    assert r.command.setpoints == pytest.approx(c._allocate_setpoints(joystick_wrench(FWD, JS)), abs=1e-12)


def test_stuck_take_control_button_after_resume_does_not_retrigger():
    """The operator took control and the button stays stuck down; resume hands control back
    and the held button does not take it again; a real release + press does."""
    c, t = in_control()
    drive(c, t, t + 1.0, joy=lambda now: joy(now, take=1))
    assert c.resume(t + 1.0)[0]
    out = drive(c, t + 1.0, t + 3.0, joy=lambda now: joy(now, take=1))
    assert all(r.command.source == "autonomy" for r in out)
    assert c.arbiter.owner == "autonomy"
    c.on_joystick(joy(t + 3.0, take=0), t + 3.0)
    c.on_joystick(joy(t + 3.02, take=1), t + 3.02)
    assert c.step(t + 3.05).command.source == "joystick"
    print("\n[joy stuck take-control after resume] stays autonomy; release+press takes control")


def test_stop_button_latched_and_autonomy_off_until_resume():
    c = straight_cycle()
    drive(c, 0.0, 5.0)
    c.on_joystick(joy(5.0, stop=1), 5.0)
    out = drive(c, 5.0, 7.0, joy=lambda now: joy(now, stop=0))
    assert all(r.command.source == "stop" and is_zero(r.command.setpoints) for r in out)
    assert "operator stop" in out[0].command.reason
    assert c.resume(7.0)[0]
    assert drive(c, 7.0, 7.5)[0].command.source == "autonomy"
    print(f"\n[joy stop button] {out[0].command.reason!r}, frame {out[0].command.frame_id}")
