"""Priority arbiter: joystick > safety > autonomy, latches, timeouts, malformed input, fuzzing."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings as hsettings, strategies as st

from g500_onshore.gnc.arbiter import AutonomyCommand, NavStatus, PriorityArbiter
from g500_onshore.gnc.joystick import joystick_wrench
from g500_onshore.params import load_bridge
from g500_onshore.records import JoySample, SafetySample

# Eq. 5-6 configuration (SPEC section 4), a stand-in for vehicle/thrusters.py's allocator:
# least-squares forces, linear 100 N per unit setpoint, scaled down (direction kept) to fit.
_T = np.array([[-1, -1, 0, 0, 0], [0, 0, 0, 0, 1], [0, 0, -1, -1, 0], [0.2432, -0.2432, 0, 0, 0]], float)
_TP = np.linalg.pinv(_T)


def allocate(w):
    sp = _TP @ np.asarray(w, float) / 100.0
    m = np.abs(sp).max()
    return tuple(sp / m) if m > 1.0 else tuple(sp)


GOOD = NavStatus(True, 0.1, "ok")
CMD = (0.3, 0.3, -0.2, -0.2, 0.1)
NEUTRAL = (0.0,) * 6


def joy(t, axes=NEUTRAL, tc=0, stop=0):
    return JoySample(stamp=t, axes=tuple(axes), buttons=(tc, stop, 0, 0))


def arb(**kw):
    s = load_bridge().arbiter
    if kw:
        from dataclasses import replace
        s = replace(s, **kw)
    return PriorityArbiter(s, allocate)


def running():
    a = arb()
    assert a.start() == (True, "mission started")
    return a


def take_control(a, t):
    a.step(t, joy=joy(t), nav=GOOD, autonomy=CMD)                    # released
    return a.step(t + 0.01, joy=joy(t + 0.01, tc=1), nav=GOOD, autonomy=CMD)   # pressed


# ------------------------------------------------------------------ autonomy and services

def test_autonomy_drives_only_after_start():
    a = arb()
    d = a.step(0.0, nav=GOOD, autonomy=CMD)
    assert d.source == "idle" and d.setpoints == (0.0,) * 5 and d.reason == "no mission started"
    a.start()
    d = a.step(0.1, nav=GOOD, autonomy=CMD)
    assert d.source == "autonomy" and d.setpoints == CMD and d.frame_id == "girona500/onshore/safety"
    assert d.reason == ""


def test_autonomy_wrench_is_allocated_and_clipped():
    a = running()
    d = a.step(0.0, nav=GOOD, autonomy=AutonomyCommand(wrench=(50.0, 0.0, 0.0, 0.0)))
    assert d.source == "autonomy" and d.setpoints == pytest.approx(allocate((50.0, 0, 0, 0)))
    d = a.step(0.1, nav=GOOD, autonomy=(1.5, -3.0, 0.0, 0.0, 0.2))
    assert d.setpoints == (1.0, -1.0, 0.0, 0.0, 0.2) and d.saturated


@pytest.mark.parametrize("bad", [(math.nan,) * 5, (0.1, 0.2), ("a",) * 5, AutonomyCommand(wrench=(math.inf, 0, 0, 0))])
def test_malformed_autonomy_command_gives_zero(bad):
    a = running()
    d = a.step(0.0, nav=GOOD, autonomy=bad)
    assert d.source == "safety" and d.setpoints == (0.0,) * 5 and d.reason


def test_pause_resume_abort_start():
    a = running()
    assert a.pause()[0]
    d = a.step(0.0, nav=GOOD, autonomy=CMD)
    assert d.source == "idle" and d.reason == "mission paused"
    assert a.start() == (False, "mission paused: call resume to continue")
    ok, msg = a.resume()
    assert ok and "resumed" in msg
    assert a.step(0.1, nav=GOOD, autonomy=CMD).source == "autonomy"
    assert a.abort()[0]
    d = a.step(0.2, nav=GOOD, autonomy=CMD)
    assert d.source == "idle" and d.reason == "mission aborted"
    ok, msg = a.resume()
    assert ok and "call start" in msg
    assert a.step(0.3, nav=GOOD, autonomy=CMD).source == "idle"
    assert a.start()[0] and a.step(0.4, nav=GOOD, autonomy=CMD).source == "autonomy"
    assert a.pause()[0] and not a.pause()[0]


def test_mission_completed_goes_idle():
    a = running()
    d = a.step(0.0, nav=GOOD, autonomy=CMD, mission_state="completed")
    assert d.source == "idle" and d.reason == "mission completed" and a.mode == "completed"


# ------------------------------------------------------------------ safety

def test_stale_navigation_withholds_autonomy_and_recovers_if_short():
    a = running()
    d = a.step(0.0, nav=NavStatus(True, 1.2), autonomy=CMD)
    assert d.source == "safety" and d.setpoints == (0.0,) * 5 and "navigation stale" in d.reason
    d = a.step(0.1, nav=None, autonomy=CMD)
    assert d.source == "safety" and "no navigation" in d.reason
    d = a.step(0.2, nav=NavStatus(False, 0.1, "frozen stream"), autonomy=CMD)
    assert d.source == "safety" and "frozen stream" in d.reason
    d = a.step(0.3, nav=GOOD, autonomy=CMD, link_ok=False)
    assert d.source == "safety" and "link lost" in d.reason
    assert a.step(0.4, nav=GOOD, autonomy=CMD).source == "autonomy"      # short dropout: continues


def test_long_navigation_loss_latches_until_resume():
    a = running()
    for k in range(70):                                                   # 7 s without navigation
        d = a.step(0.1 * k, nav=None, autonomy=CMD)
    assert d.source == "safety" and "latched" in d.reason
    d = a.step(7.1, nav=GOOD, autonomy=CMD)
    assert d.source == "safety" and "latched" in d.reason                # no surprise resume
    assert a.resume()[0]
    assert a.step(7.2, nav=GOOD, autonomy=CMD).source == "autonomy"


def test_supervisor_abort_latches_until_resume():
    a = running()
    d = a.step(0.0, nav=GOOD, autonomy=CMD, safety=SafetySample(0.0, 1, 2, "battery low"))
    assert d.source == "safety" and "ABORT" in d.reason and "battery low" in d.reason
    ok, msg = a.resume()
    assert not ok and "still requests" in msg                             # supervisor still aborting
    d = a.step(0.1, nav=GOOD, autonomy=CMD, safety=SafetySample(0.1, 0, 0))
    assert d.source == "safety" and "latched" in d.reason                # cleared status: still latched
    assert a.resume()[0]
    assert a.step(0.2, nav=GOOD, autonomy=CMD, safety=SafetySample(0.1, 0, 0)).source == "autonomy"


def test_informative_supervisor_status_does_not_stop():
    a = running()
    assert a.step(0.0, nav=GOOD, autonomy=CMD, safety=SafetySample(0.0, 0, 1, "info")).source == "autonomy"


def test_supervisor_status_timeout_optional():
    s = load_bridge(overrides={"timeouts.safety_status": 2.0}).arbiter
    a = PriorityArbiter(s, allocate)
    a.start()
    ok = SafetySample(0.0, 0, 0)
    assert a.step(0.0, nav=GOOD, autonomy=CMD, safety=ok).source == "autonomy"
    d = a.step(2.5, nav=GOOD, autonomy=CMD, safety=ok)
    assert d.source == "safety" and "status lost" in d.reason
    assert "status lost" in a.vehicle_safety                     # the bridge goes silent (gnc/output.py)
    ok2, msg = a.resume()
    assert not ok2 and "not fresh" in msg                        # refused while the status is stale
    fresh = SafetySample(2.6, 0, 0)
    d = a.step(2.6, nav=GOOD, autonomy=CMD, safety=fresh)
    assert d.source == "safety" and "latched" in d.reason        # back, but latched: no resume by itself
    assert a.resume()[0] and a.step(2.7, nav=GOOD, autonomy=CMD, safety=fresh).source == "autonomy"


def test_pause_reason_is_reported_and_latches_survive_a_restart():
    a = running()
    assert a.pause("the vehicle's captain ended our external mission")[0]
    d = a.step(0.0, nav=GOOD, autonomy=CMD)
    assert d.source == "idle" and "captain ended" in d.reason
    a2 = running()
    a2.step(0.0, nav=GOOD, autonomy=CMD, safety=SafetySample(0.0, 0, 3, "Missing teleoperation link"))
    saved = a2.latches()
    b = arb()
    b.restore_latches(saved)
    assert b.mode == "paused" and "Missing teleoperation link" in b.vehicle_safety
    assert b.step(1.0, nav=GOOD, autonomy=CMD).source == "safety"
    c = arb()
    c.restore_latches({"owner": "joystick", "stop": True, "mode": "aborted"})
    assert c.owner == "joystick" and c.stop_latched and c.mode == "aborted"


def test_unreadable_supervisor_status_is_an_abort():
    a = running()
    d = a.step(0.0, nav=GOOD, autonomy=CMD, safety=SafetySample(0.0, 0, "x"))   # type: ignore[arg-type]
    assert d.source == "safety"


# ------------------------------------------------------------------ joystick

def test_joystick_take_control_drives_open_loop_with_mapping():
    a = running()
    d = take_control(a, 0.0)
    assert d.source == "joystick" and d.frame_id == "open_loop" and a.owner == "joystick"
    axes = (0.0, 1.0, 0.0, 0.0, 0.0, 0.0)                 # left stick fully up: surge forward
    d = a.step(0.1, joy=joy(0.1, axes), nav=GOOD, autonomy=CMD)
    assert d.wrench == (150.0, 0.0, 0.0, 0.0)
    assert d.setpoints == pytest.approx(allocate((150.0, 0, 0, 0)))
    assert d.setpoints[0] < 0 and d.setpoints[1] < 0                       # T has -1 on surge thrusters
    d = a.step(0.2, joy=joy(0.2, (0.03, 0.02, 0.0, 0.0, 0.04, 0.0)), nav=GOOD, autonomy=CMD)
    assert d.wrench == (0.0, 0.0, 0.0, 0.0) and d.setpoints == (0.0,) * 5 # deadband


def test_joystick_mapping_signs_and_deadband():
    js = load_bridge().arbiter.joystick
    w = joystick_wrench((-1.0, 0.5, 0.0, 1.0, 1.0), js)       # stick right, half up, yaw left, heave up
    assert w[0] == pytest.approx(150.0 * (0.5 - 0.05) / 0.95)
    assert w[1] == pytest.approx(80.0)       # axes[0] = -1 (right) -> +Y starboard
    assert w[2] == pytest.approx(-150.0)     # axes[4] = +1 (up) -> -Z ascend
    assert w[3] == pytest.approx(-40.0)      # axes[3] = +1 (left) -> yaw to port


def test_joystick_lost_while_in_control_zeroes_thrust_and_keeps_control():
    a = running()
    take_control(a, 0.0)
    axes = (0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
    last = joy(0.1, axes)
    assert a.step(0.1, joy=last, nav=GOOD, autonomy=CMD).setpoints != (0.0,) * 5
    assert a.step(0.6, joy=last, nav=GOOD, autonomy=CMD).setpoints != (0.0,) * 5      # 0.5 s: still ok
    d = a.step(0.61, joy=last, nav=GOOD, autonomy=CMD)                                # > 0.5 s: lost
    assert d.source == "joystick" and d.setpoints == (0.0,) * 5 and "joystick lost" in d.reason
    assert a.owner == "joystick"
    d = a.step(5.0, joy=last, nav=GOOD, autonomy=CMD)
    assert d.source == "joystick" and d.setpoints == (0.0,) * 5                       # never autonomy
    d = a.step(5.1, joy=joy(5.1, axes), nav=GOOD, autonomy=CMD)                       # back
    assert d.source == "joystick" and d.setpoints != (0.0,) * 5


def test_autonomy_never_resumes_by_itself_after_override():
    a = running()
    take_control(a, 0.0)
    for k in range(1, 100):
        t = 0.1 * k
        d = a.step(t, joy=joy(t), nav=GOOD, autonomy=CMD)
        assert d.source == "joystick"
    assert a.start()[0] is False                                         # start does not override
    ok, msg = a.resume()
    assert ok and "joystick override" in msg
    assert a.step(10.0, joy=joy(10.0), nav=GOOD, autonomy=CMD).source == "autonomy"


def test_stop_button_latches_until_take_control_or_resume():
    a = running()
    a.step(0.0, joy=joy(0.0), nav=GOOD, autonomy=CMD)
    d = a.step(0.1, joy=joy(0.1, stop=1), nav=GOOD, autonomy=CMD)
    assert d.source == "stop" and d.setpoints == (0.0,) * 5 and d.frame_id == "open_loop" and d.reason
    d = a.step(0.2, joy=joy(0.2), nav=GOOD, autonomy=CMD)                 # released: still stopped
    assert d.source == "stop"
    d = a.step(0.3, joy=joy(0.3, tc=1), nav=GOOD, autonomy=CMD)           # take control clears it
    assert d.source == "joystick"
    a.step(0.4, joy=joy(0.4, tc=1, stop=1), nav=GOOD, autonomy=CMD)        # stop again while in control
    assert a.step(0.5, joy=joy(0.5, tc=1), nav=GOOD, autonomy=CMD).source == "stop"
    assert a.resume()[0]
    assert a.step(0.6, joy=joy(0.6, tc=1), nav=GOOD, autonomy=CMD).source == "autonomy"   # tc held: no retrigger


def test_first_message_pressed_takes_control():
    """The joystick driver publishes on change: the operator's first message may carry the
    press (issue 14, item 1). It takes control at once, with that message's axes."""
    a = running()
    assert a.step(0.0, nav=GOOD, autonomy=CMD).source == "autonomy"
    d = a.step(0.1, joy=joy(0.1, (0.0, 1.0, 0, 0, 0, 0), tc=1), nav=GOOD, autonomy=CMD)
    assert a.owner == "joystick" and d.source == "joystick"
    assert d.wrench[0] > 0.0 and d.setpoints != (0.0,) * 5          # the stick forward: surge


def test_first_message_pressed_between_cycles_takes_control():
    a = running()
    a.step(0.0, nav=GOOD, autonomy=CMD)
    a.feed_joystick(joy(0.05, tc=1))                                   # arrives between two cycles
    assert a.step(0.1, nav=GOOD, autonomy=CMD).source == "joystick"


def test_pressed_from_the_start_and_held_takes_control_once():
    """Held down from the first message on (also a stuck button: the safe direction, neutral
    axes mean zero thrust): one take-over; after resume the held button does not take control
    again."""
    a = running()
    for k in range(20):
        t = 0.05 * k
        d = a.step(t, joy=joy(t, tc=1), nav=GOOD, autonomy=CMD)
        assert d.source == "joystick" and d.setpoints == (0.0,) * 5   # neutral axes: zero thrust
    ok, msg = a.resume()
    assert ok and "joystick override" in msg
    for k in range(20):                                                   # still held after resume
        t = 1.0 + 0.05 * k
        assert a.step(t, joy=joy(t, tc=1), nav=GOOD, autonomy=CMD).source == "autonomy"
    assert a.owner == "autonomy"


def test_press_release_press():
    a = running()
    a.step(0.0, joy=joy(0.0, tc=1), nav=GOOD, autonomy=CMD)
    assert a.owner == "joystick"
    assert a.resume()[0]
    assert a.step(0.1, joy=joy(0.1, tc=0), nav=GOOD, autonomy=CMD).source == "autonomy"   # released
    assert a.step(0.2, joy=joy(0.2, tc=1), nav=GOOD, autonomy=CMD).source == "joystick"   # pressed again
    assert a.resume()[0]
    assert a.step(0.3, joy=joy(0.3, tc=1), nav=GOOD, autonomy=CMD).source == "autonomy"   # held: no retrigger


def test_malformed_first_message_pressed_does_not_count_but_the_next_valid_does():
    a = running()
    a.step(0.0, joy=JoySample(0.0, (0.0,) * 3, (1, 0)), nav=GOOD, autonomy=CMD)      # too few axes
    assert a.owner == "autonomy" and a.malformed_joystick == 1
    assert a.step(0.1, joy=joy(0.1, tc=1), nav=GOOD, autonomy=CMD).source == "joystick"


def test_same_message_passed_again_does_not_retrigger():
    a = running()
    a.step(0.0, joy=joy(0.0), nav=GOOD, autonomy=CMD)
    press = joy(0.1, tc=1)
    a.step(0.1, joy=press, nav=GOOD, autonomy=CMD)
    assert a.resume()[0]
    assert a.step(0.2, joy=press, nav=GOOD, autonomy=CMD).source == "autonomy"


def test_joystick_works_while_safety_active():
    a = running()
    take_control(a, 0.0)
    d = a.step(0.1, joy=joy(0.1, (0.0, 1.0, 0, 0, 0, 0)), nav=None, autonomy=CMD,
               safety=SafetySample(0.1, 0, 3, "leak"))
    assert d.source == "joystick" and d.setpoints != (0.0,) * 5 and "ABORT_AND_SURFACE" in d.safety_reason


def test_stop_is_always_first():
    a = running()
    a.step(0.0, joy=joy(0.0, stop=1), nav=GOOD, autonomy=CMD)             # first-ever message, held: stops
    assert a.step(0.1, nav=GOOD, autonomy=CMD).source == "stop"


@pytest.mark.parametrize("bad,why", [
    (JoySample(0.1, (0.0,) * 3, (0, 0)), "axes"),
    (JoySample(0.1, (0.0,) * 6, (0,)), "buttons"),
    (JoySample(0.1, (0.0, math.nan, 0, 0, 0, 0), (0, 0)), "axis 1"),
    (JoySample(0.1, (0.0, 0.0, 0, 0, math.inf, 0), (0, 0)), "axis 4"),
    (JoySample(0.1, (0.0, 1.5, 0, 0, 0, 0), (0, 0)), "outside"),
    (JoySample(math.nan, (0.0,) * 6, (0, 0)), "stamp"),
    (JoySample(0.1, ("x",) * 6, (0, 0)), "numbers"),          # type: ignore[arg-type]
    (object(), "not a joystick"),
])
def test_malformed_joystick_ignored_with_reason(bad, why):
    a = running()
    take_control(a, 0.0)
    d = a.step(0.05, joy=joy(0.05, (0.0, 1.0, 0, 0, 0, 0)), nav=GOOD, autonomy=CMD)
    assert d.setpoints != (0.0,) * 5
    d = a.step(0.1, joy=bad, nav=GOOD, autonomy=CMD)
    assert a.malformed_joystick == 1 and why in a.last_warning
    assert all(math.isfinite(x) for x in d.setpoints)
    for k in range(10):                                 # garbage does not refresh the timeout
        d = a.step(0.1 + 0.1 * k, joy=JoySample(0.11 + 0.1 * k, (math.nan,) * 6, (0, 0)), nav=GOOD, autonomy=CMD)
    assert d.setpoints == (0.0,) * 5 and "joystick lost" in d.reason


def test_allocator_failures_never_escape():
    def broken(w):
        raise RuntimeError("singular")

    for alloc in (broken, lambda w: (math.nan,) * 5, lambda w: (0.1,) * 3, None):
        a = PriorityArbiter(load_bridge().arbiter, alloc)
        a.start()
        take_control(a, 0.0)
        d = a.step(0.1, joy=joy(0.1, (0.0, 1.0, 0, 0, 0, 0)), nav=GOOD, autonomy=CMD)
        assert d.source == "joystick" and d.setpoints == (0.0,) * 5 and d.reason


def test_invalid_cycle_time_gives_zero():
    a = running()
    d = a.step(math.nan, nav=GOOD, autonomy=CMD)
    assert d.setpoints == (0.0,) * 5 and d.reason == "invalid cycle time"


def test_decision_to_command():
    a = running()
    c = a.step(0.0, nav=GOOD, autonomy=CMD).command()
    assert c.setpoints == CMD and c.frame_id == "girona500/onshore/safety" and c.source == "autonomy"


# ------------------------------------------------------------------ property-based fuzzing

# Weighted towards well-formed input so that every source is reached often; malformed and
# extreme values are mixed in.
_good_axis = st.one_of(st.sampled_from([0.0, 1.0, -1.0, 0.5, 0.02]), st.floats(-1.0, 1.0))
_bad_axis = st.sampled_from([math.nan, math.inf, -math.inf, 1.5, -2.0])
_axes = st.one_of(st.lists(_good_axis, min_size=6, max_size=6), st.lists(_good_axis, min_size=6, max_size=6),
                  st.lists(st.one_of(_good_axis, _bad_axis), min_size=0, max_size=8))
_buttons = st.one_of(st.lists(st.integers(0, 1), min_size=2, max_size=4), st.lists(st.integers(0, 1), max_size=4))
_joy_ev = st.tuples(st.just("joy"), st.floats(0.001, 0.8), _axes, _buttons)
_safety_ev = st.tuples(st.just("safety"), st.floats(0.0, 0.5), st.sampled_from([0, 0, 0, 0, 0, 0, 1, 2, 3, 5]))
_nav = st.one_of(st.tuples(st.just(True), st.floats(0.0, 0.9)), st.tuples(st.just(True), st.floats(0.0, 0.9)),
                 st.tuples(st.booleans(), st.floats(0.0, 3.0)), st.none())
_svc_ev = st.tuples(st.just("svc"), st.sampled_from(["start", "start", "resume", "resume", "pause", "abort"]))
_sp = st.one_of(st.floats(-2.0, 2.0), st.sampled_from([math.nan, math.inf, -math.inf]))
_cmd = st.one_of(st.tuples(*[st.floats(-1.0, 1.0)] * 5), st.tuples(*[st.floats(-1.0, 1.0)] * 5),
                 st.none(), st.tuples(*[_sp] * 5), st.tuples(*[st.floats(-300.0, 300.0)] * 4), st.just((0.1, 0.2)))
_step_ev = st.tuples(st.just("step"), st.floats(0.0, 0.6), _cmd, st.sampled_from([True, True, True, False]),
                     st.sampled_from(["active"] * 9 + ["completed"]), _nav)
_events = st.lists(st.one_of(_joy_ev, _joy_ev, _safety_ev, _svc_ev, _step_ev, _step_ev, _step_ev),
                   min_size=5, max_size=100)


class _Oracle:
    """Independent bookkeeping of what must hold (not a copy of the arbiter's logic)."""

    def __init__(self, js):
        self.js = js
        self.prev_tc = None
        self.prev_stop = None
        self.revoked = False        # an override/stop/abort happened since the last successful resume/start

    def joy(self, smp):
        try:
            ok = (len(smp.axes) >= self.js.min_axes and len(smp.buttons) >= self.js.min_buttons
                  and all(math.isfinite(a) and abs(a) <= 1.0 for a in smp.axes))
        except TypeError:
            ok = False
        if not ok:
            return
        tc, stp = bool(smp.buttons[self.js.button_take_control]), bool(smp.buttons[self.js.button_stop])
        if (stp and self.prev_stop is not True) or (tc and self.prev_tc is False):
            self.revoked = True
        self.prev_tc, self.prev_stop = tc, stp


# Seeded like the fault matrix's fuzz tests (test/unit/faults/test_fuzz.py: derandomize, 400
# examples): the same sequences every run.
@hsettings(max_examples=400, derandomize=True, database=None, deadline=None,
           suppress_health_check=[HealthCheck.too_slow])
@given(_events)
def test_fuzz_priority_invariants(events):
    a = arb()
    oracle = _Oracle(a.settings.joystick)
    t = 0.0
    latest_joy = latest_safety = None
    nav = None
    last_valid_joy = seen_safety = None
    for ev in events:
        kind = ev[0]
        if kind == "joy":
            t += ev[1]
            latest_joy = JoySample(t, tuple(ev[2]), tuple(ev[3]))
            continue
        if kind == "safety":
            t += ev[1]
            latest_safety = SafetySample(t, 0, ev[2])
            continue
        if kind == "svc":
            ok, msg = getattr(a, ev[1])()
            assert isinstance(ok, bool) and isinstance(msg, str) and msg
            if ev[1] == "abort":
                oracle.revoked = True
            if ev[1] in ("resume", "start") and ok:
                oracle.revoked = False
            continue
        t += ev[1]
        nav = None if ev[5] is None else NavStatus(ev[5][0], ev[5][1], "test")
        d = a.step(t, joy=latest_joy, safety=latest_safety, nav=nav, autonomy=ev[2], link_ok=ev[3],
                   mission_state=ev[4])
        if latest_joy is not None and latest_joy is not last_valid_joy:
            oracle.joy(latest_joy)
            last_valid_joy = latest_joy
        if latest_safety is not None and latest_safety is not seen_safety:
            seen_safety = latest_safety
            if latest_safety.recovery_action >= 2:
                oracle.revoked = True
        sp = d.setpoints
        assert len(sp) == 5 and all(math.isfinite(x) and -1.0 <= x <= 1.0 for x in sp)
        assert d.source in ("joystick", "stop", "safety", "autonomy", "idle")
        if d.source != "joystick" and d.source != "autonomy":
            assert sp == (0.0,) * 5 and d.reason                   # withheld thrust always explained
        if a.owner == "joystick":
            assert d.source in ("joystick", "stop")
            if d.source == "joystick" and not d.reason:
                assert sp == pytest.approx(allocate(d.wrench) if any(d.wrench) else (0.0,) * 5)
                assert all(abs(w) <= m + 1e-9 for w, m in zip(d.wrench, a.settings.joystick.max_wrench))
        else:
            assert d.source != "joystick"
        if d.source == "autonomy":
            assert a.mode == "running" and a.owner == "autonomy" and not a.stop_latched
            assert not oracle.revoked, "autonomy resumed without resume()/start()"
            assert nav is not None and nav.healthy and nav.age <= a.settings.nav_timeout and ev[3]
            assert latest_safety is None or latest_safety.recovery_action < 2
        if d.safety_reason and a.owner != "joystick":
            assert sp == (0.0,) * 5
