"""Property-based fuzzing of every message handler and of the cycle's arbitration (issue 8).

Seeded (``derandomize=True``), no deadline. Properties:

* the ROS converters (``ros/convert.py``) fed with generated rospy messages (NaN, inf, huge
  values, wrong lengths, also after a serialise/deserialise round trip) return a faithful
  record or raise ``ConversionError`` -- nothing else -- and the record then goes through
  ``ControlCycle`` without an exception;
* ``ControlCycle`` driven by generated sequences of navigation (good and bad), joystick
  (any axes/buttons), supervisor, service and step events at generated times: no exception
  escapes; every command has exactly 5 finite setpoints in [-1, 1]; and the priority order
  holds: stop latched => zero; joystick in control => joystick-derived or zero; a safety
  condition and no joystick => zero; autonomy only after start/resume, never after an
  override or a supervisor abort until resume, and only with healthy, fresh navigation.
"""
from __future__ import annotations

import io
import math
from collections import Counter

import genpy
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from sensor_msgs.msg import Joy

from fault_helpers import BRIDGE, NAV_TIMEOUT, is_zero, nav_at, straight_cycle, well_formed
from g500_onshore.gnc.joystick import joystick_wrench
from g500_onshore.gnc.navigation import Reason
from g500_onshore.interfaces import rospy_class
from g500_onshore.ros.convert import (ConversionError, command_to_setpoints, joy_to_sample, navsts_to_sample,
                                      safety_to_sample, setpoints_to_values, to_stamp)
from g500_onshore.records import JoySample, NavSample, SafetySample

FUZZ = settings(derandomize=True, deadline=None, max_examples=400, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

NavSts = rospy_class("NavSts")
Setpoints = rospy_class("Setpoints")
SafetyStatus = rospy_class("SafetySupervisorStatus")

any64 = st.floats(allow_nan=True, allow_infinity=True)                      # incl. +-1e308
any32 = st.floats(allow_nan=True, allow_infinity=True, width=32)            # what a float32 can hold
secs = st.integers(0, 2**32 - 1)
nsecs = st.integers(0, 999_999_999)
JS = BRIDGE.arbiter.joystick
REASONS = set(Reason.ACCEPTANCES) | set(Reason.REJECTIONS)


def same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


def _roundtrip(msg, cls):
    buf = io.BytesIO()
    msg.serialize(buf)
    out = cls()
    out.deserialize(buf.getvalue())
    return out


# --------------------------------------------------------------------------- converters

@st.composite
def navsts(draw, wire: bool):
    f32 = any32 if wire else any64
    m = NavSts()
    m.header.stamp = genpy.Time(draw(secs), draw(nsecs))
    m.header.frame_id = draw(st.text(max_size=8))
    m.global_position.latitude = draw(st.one_of(st.just(0.0), any64))
    m.global_position.longitude = draw(st.one_of(st.just(0.0), any64))
    m.origin.latitude, m.origin.longitude = draw(any64), draw(any64)
    m.position.north, m.position.east, m.position.depth = draw(any64), draw(any64), draw(any64)
    m.altitude = draw(f32)
    m.body_velocity.x, m.body_velocity.y, m.body_velocity.z = draw(any64), draw(any64), draw(any64)
    m.orientation.roll, m.orientation.pitch, m.orientation.yaw = draw(f32), draw(f32), draw(f32)
    m.orientation_rate.roll, m.orientation_rate.pitch, m.orientation_rate.yaw = draw(f32), draw(f32), draw(f32)
    m.position_variance.north, m.position_variance.east, m.position_variance.depth = (draw(any64), draw(any64),
                                                                                     draw(any64))
    m.orientation_variance.roll, m.orientation_variance.pitch, m.orientation_variance.yaw = (draw(f32), draw(f32),
                                                                                            draw(f32))
    return _roundtrip(m, NavSts) if wire else m


@FUZZ
@given(msg=st.one_of(navsts(wire=False), navsts(wire=True)), now=st.one_of(any64, st.floats(0, 5e9)))
def test_fuzz_navsts_converter_and_filter(msg, now):
    s = navsts_to_sample(msg)
    assert isinstance(s, NavSample)
    assert same(s.north, msg.position.north) and same(s.east, msg.position.east)
    assert same(s.depth, msg.position.depth) and same(s.yaw, msg.orientation.yaw)
    assert same(s.r, msg.orientation_rate.yaw) and same(s.latitude, msg.global_position.latitude)
    assert s.stamp == msg.header.stamp.secs + 1e-9 * msg.header.stamp.nsecs
    c = straight_cycle()
    v1 = c.on_navigation(s, now)
    v2 = c.on_navigation(s, now)            # the same message twice
    assert v1.reason in REASONS and v2.reason in REASONS
    assert not (v2.accepted and v1.accepted)
    if v1.accepted:
        assert math.isfinite(s.north + s.east + s.depth + s.yaw) and (s.latitude, s.longitude) != (0.0, 0.0)
    for t in (now, now + 0.1, now + 2.0):
        r = c.step(t)
        assert well_formed(r.command.setpoints)


@FUZZ
@given(values=st.lists(st.one_of(any64, st.floats(-1, 1)), max_size=9), wire=st.booleans())
def test_fuzz_setpoints_converter(values, wire):
    m = Setpoints()
    m.header.stamp = genpy.Time(1, 0)
    m.setpoints = values
    if wire:
        m = _roundtrip(m, Setpoints)
    try:
        out = setpoints_to_values(m)
    except ConversionError as exc:
        assert str(exc)
        assert len(values) != 5 or not all(math.isfinite(x) and abs(x) <= 1.0 for x in values)
        return
    assert len(out) == 5 and all(math.isfinite(x) and -1.0 <= x <= 1.0 for x in out)
    assert list(out) == list(values)


joy_axes = st.lists(st.one_of(any32, st.floats(-1, 1, width=32)), max_size=9)
joy_buttons = st.lists(st.integers(-2**31, 2**31 - 1) | st.integers(0, 1), max_size=6)


@FUZZ
@given(axes=joy_axes, buttons=joy_buttons, received=st.one_of(any64, st.floats(0, 1e6)), wire=st.booleans())
def test_fuzz_joy_converter_and_cycle(axes, buttons, received, wire):
    m = Joy()
    m.axes, m.buttons = axes, buttons
    if wire:
        m = _roundtrip(m, Joy)
    s = joy_to_sample(m, received)
    assert isinstance(s, JoySample) and len(s.axes) == len(axes) and list(s.buttons) == list(buttons)
    c = straight_cycle()
    c.on_joystick(JoySample(received - 0.05 if math.isfinite(received) else 0.0,
                            s.axes, tuple(0 for _ in s.buttons)), received)
    c.on_joystick(s, received)
    r = c.step(received)
    assert well_formed(r.command.setpoints)


@FUZZ
@given(code=st.integers(0, 2**32 - 1), level=st.integers(0, 2**16 - 1), text=st.text(max_size=20),
       stamp=st.tuples(secs, nsecs), received=st.floats(0, 1e6), wire=st.booleans())
def test_fuzz_safety_converter_and_cycle(code, level, text, stamp, received, wire):
    m = SafetyStatus()
    m.header.stamp = genpy.Time(*stamp)
    m.status_code = code
    m.recovery_action.error_level = level
    m.recovery_action.error_string = text
    if wire:
        m = _roundtrip(m, SafetyStatus)
    s = safety_to_sample(m, received)
    assert s.recovery_action == level and s.status_code == code and s.error_string == text
    c = straight_cycle()
    c.on_safety(s, received)
    r = c.step(received)
    assert well_formed(r.command.setpoints)
    if level >= BRIDGE.arbiter.abort_level:
        assert is_zero(r.command.setpoints) and c.resume(received)[0] is False


@FUZZ
@given(t=any64)
def test_fuzz_to_stamp(t):
    try:
        s = to_stamp(t)
    except ConversionError:
        assert not (math.isfinite(t) and t >= 0.0) or t >= 2**32
        return
    assert abs(s.to_sec() - t) <= 1e-6 * max(1.0, abs(t))


def test_wrong_message_types_rejected_with_reason():
    for fn, msg in ((navsts_to_sample, Joy()), (setpoints_to_values, NavSts()),
                    (lambda m: joy_to_sample(m, 0.0), Setpoints()), (lambda m: safety_to_sample(m, 0.0), Joy()),
                    (navsts_to_sample, None), (navsts_to_sample, "NavSts")):
        with pytest.raises(ConversionError, match="expected a"):
            fn(msg)


# --------------------------------------------------------------------------- the cycle

NAV_KINDS = ["good"] * 6 + ["nan", "inf", "latlon0", "future", "stale", "jump", "huge", "dup", "old"]


def _bad_nav(kind: str, t: float, delay: float, last: NavSample | None) -> NavSample:
    s = nav_at(t - delay)
    if kind == "nan":
        return NavSample(s.stamp, math.nan, s.east, s.depth, s.yaw, latitude=1.0, longitude=1.0)
    if kind == "inf":
        return NavSample(s.stamp, s.north, s.east, math.inf, -math.inf, latitude=1.0, longitude=1.0)
    if kind == "latlon0":
        return NavSample(s.stamp, s.north, s.east, s.depth, s.yaw, u=s.u)
    if kind == "future":
        return nav_at(t + 2.0)
    if kind == "stale":
        return nav_at(t - 3.0)
    if kind == "jump":
        return nav_at(t - delay, north=50.0)
    if kind == "huge":
        return nav_at(t - delay, north=1e300, speed=1e300)
    if kind == "dup" and last is not None:
        return last
    if kind == "old":
        return nav_at(t - delay - 0.4)
    return s


axis = st.one_of(st.floats(-1, 1), st.sampled_from([0.0, 1.0, -1.0, 0.04, math.nan, math.inf, 1.5]))
event = st.one_of(
    st.tuples(st.just("nav"), st.floats(0.0, 0.3), st.floats(0.0, 0.4), st.sampled_from(NAV_KINDS)),
    st.tuples(st.just("nav"), st.floats(0.0, 0.1), st.floats(0.0, 0.2), st.just("good")),
    st.tuples(st.just("step"), st.floats(0.0, 0.3)),
    st.tuples(st.just("step"), st.floats(0.0, 0.3)),
    # any axes and buttons (mostly malformed) ...
    st.tuples(st.just("joy"), st.floats(0.0, 0.3), st.lists(axis, min_size=0, max_size=7),
              st.lists(st.integers(0, 1), min_size=0, max_size=4)),
    # ... and well-formed messages: take-control often, stop rarely
    st.tuples(st.just("joy"), st.floats(0.0, 0.3), st.lists(st.floats(-1, 1), min_size=6, max_size=6),
              st.tuples(st.sampled_from([0, 0, 1, 1, 1]), st.sampled_from([0] * 9 + [1]), st.just(0)).map(list)),
    st.tuples(st.just("joy"), st.floats(0.0, 0.3), st.lists(st.floats(-1, 1), min_size=6, max_size=6),
              st.tuples(st.sampled_from([0, 1]), st.just(0)).map(list)),
    st.tuples(st.just("safety"), st.floats(0.0, 0.3), st.sampled_from([0] * 8 + [1, 2, 3, 4, 5])),
    st.tuples(st.just("service"), st.floats(0.0, 0.3), st.sampled_from(["start", "pause", "resume", "abort"])),
    st.tuples(st.just("gap"), st.sampled_from([0.6, 1.2, 3.0, 6.0, -0.5, math.nan])),
)


def _valid_axes(axes, buttons) -> bool:
    return (len(axes) >= JS.min_axes and len(buttons) >= JS.min_buttons
            and all(math.isfinite(a) and abs(a) <= 1.0 for a in axes))


SEEN: Counter = Counter()      # sources and events met by the cycle fuzzer (coverage check)


@settings(derandomize=True, deadline=None, max_examples=400, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(events=st.lists(event, min_size=20, max_size=150), autostart=st.booleans())
def _fuzz_cycle(events, autostart):
    c = straight_cycle(autostart=autostart)
    arb = c.arbiter
    t = 0.0
    last_nav = None
    started = autostart               # a successful start/resume happened
    overridden = False                # joystick took control / stop since the last successful resume
    abort_asked = False               # supervisor asked for an abort since the last successful resume
    action = 0                        # the supervisor's current request
    wrenches = {(0.0, 0.0, 0.0, 0.0)}
    for ev in events:
        kind, dt = ev[0], ev[1]
        t = t + dt if math.isfinite(dt) else t
        now = math.nan if (kind == "gap" and math.isnan(dt)) else t
        if kind == "nav":
            s = _bad_nav(ev[3], t, ev[2], last_nav)
            v = c.on_navigation(s, t)
            assert v.reason in REASONS
            if v.accepted:     # "huge" is finite: it can be a first fix (see docs/faults.md)
                assert ev[3] in ("good", "jump", "old", "dup", "future", "huge"), (ev, v)
                assert ev[3] != "huge" or v.reason != Reason.ACCEPTED
            last_nav = s
        elif kind == "joy":
            axes, buttons = tuple(ev[2]), tuple(ev[3])
            c.on_joystick(JoySample(t, axes, buttons), t)
            if _valid_axes(axes, buttons):
                wrenches.add(joystick_wrench([float(a) for a in axes], JS))
            if arb.owner == "joystick" or arb.stop_latched:
                overridden = True
        elif kind == "safety":
            action = ev[2]
            c.on_safety(SafetySample(t, recovery_action=action), t)
            if action >= BRIDGE.arbiter.abort_level:
                abort_asked = True
        elif kind == "service":
            ok, msg = getattr(c, ev[2])(t)
            assert isinstance(msg, str) and msg
            if ok and ev[2] == "resume":
                assert action < BRIDGE.arbiter.abort_level
                overridden = abort_asked = False
            if ok and ev[2] in ("start", "resume"):
                started = True
        if kind in ("step", "gap"):
            r = c.step(now)
            cmd, d = r.command, r.decision
            SEEN[cmd.source] += 1
            SEEN["steps"] += 1
            sp = cmd.setpoints
            assert well_formed(sp), sp
            if math.isfinite(cmd.stamp) and cmd.stamp >= 0.0:
                command_to_setpoints(cmd)            # publishable
            if cmd.source not in ("autonomy", "joystick"):
                assert is_zero(sp) and cmd.reason, cmd
            if not math.isfinite(now):
                # an invalid cycle time: zero, whoever holds control (label: safety/joystick)
                assert is_zero(sp) and cmd.reason == "invalid cycle time"
                continue
            if arb.stop_latched:
                assert cmd.source == "stop" and is_zero(sp)
            elif arb.owner == "joystick":
                assert cmd.source == "joystick"
                if not is_zero(sp):
                    assert d.wrench in wrenches
                    assert sp == pytest.approx(tuple(max(-1.0, min(1.0, x)) for x in c._allocate_setpoints(d.wrench)),
                                               abs=1e-9)
            elif d.safety_reason:
                assert cmd.source == "safety" and is_zero(sp)
            if cmd.source == "autonomy":
                assert started and not overridden and not abort_asked
                assert action < BRIDGE.arbiter.abort_level
                assert arb.mode == "running" and arb.owner == "autonomy"
                assert r.estimate is not None and r.estimate.healthy and r.estimate.age <= NAV_TIMEOUT
                assert math.isfinite(now)


def test_fuzz_cycle_priority_order():
    """The cycle fuzzer (400 generated event sequences of 20-150 events), then a check that
    it actually exercised every source, so that the properties are not vacuous."""
    SEEN.clear()
    _fuzz_cycle()
    print(f"\n[fuzz cycle] {SEEN['steps']} cycles; by source: "
          + ", ".join(f"{k} {SEEN[k]}" for k in ("autonomy", "joystick", "stop", "safety", "idle")))
    for src in ("autonomy", "joystick", "stop", "safety", "idle"):
        assert SEEN[src] >= 20, (src, dict(SEEN))
