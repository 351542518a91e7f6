"""The output modes (issue 20): what the bridge sends a COLA2 vehicle, or its silence."""
from __future__ import annotations

from dataclasses import replace

import pytest

from g500_onshore.gnc.output import BODY_FORCE, NOTHING, SETPOINTS, OutputStage
from g500_onshore.params import load_bridge
from g500_onshore.records import Command

SP = (-0.3, -0.3, 0.1, 0.1, 0.0)
W = (40.0, 0.0, 20.0, 3.0)
B = load_bridge()


def stage(mode: str, fallback: str | None = None) -> OutputStage:
    out = replace(B.output, fallback=fallback)          # None: refuse
    return OutputStage(out, B.arbiter.frame_ids, mode)


def cmd(source: str, sp=SP, frame: str = "x", reason: str = "") -> Command:
    return Command(0.0, sp, frame, source, False, reason)


def fast_link(s: OutputStage, age: float = 0.15) -> None:
    for _ in range(60):
        s.transit.observe(age)


def test_the_first_fixes_do_not_count() -> None:
    s = stage(BODY_FORCE)
    n = B.output.body_force.min_samples
    for _ in range(n):
        s.transit.observe(0.9)              # the graph connecting
    for _ in range(n):
        s.transit.observe(0.15)
    assert s.refusal() == "" and s.transit.p90 == pytest.approx(0.15)


def test_setpoints_autonomy_is_framed_to_outrank_the_controller_not_the_vehicle_safety() -> None:
    o = stage(SETPOINTS).select(0.0, cmd("autonomy"), W)
    assert o.kind == SETPOINTS and o.setpoints == SP
    f = o.frame_id
    assert "safety" in f and "open_loop" not in f      # rank: above girona500/base_link, equal to "safety"


def test_body_force_sends_the_controller_wrench_once_the_transit_is_measured() -> None:
    s = stage(BODY_FORCE)
    assert s.select(0.0, cmd("autonomy"), W).kind == NOTHING       # not measured yet
    fast_link(s)
    o = s.select(1.0, cmd("autonomy"), W)
    assert o.kind == BODY_FORCE and o.wrench == W


def test_body_force_refused_on_a_slow_link_with_a_plain_reason() -> None:
    s = stage(BODY_FORCE)
    fast_link(s, 0.29)
    o = s.select(1.0, cmd("autonomy"), W)
    assert o.kind == NOTHING and "290 ms" in o.note and "0.3 s" in o.note
    assert s.refusal()


def test_body_force_falls_back_to_setpoints_when_configured() -> None:
    s = stage(BODY_FORCE, fallback="setpoints")
    fast_link(s, 0.29)
    o = s.select(1.0, cmd("autonomy"), W)
    assert o.kind == SETPOINTS and o.setpoints == SP and "fallback" in o.note
    fast_link(s, 0.1)                                    # the fallback stays for the run
    assert s.select(2.0, cmd("autonomy"), W).kind == SETPOINTS and s.mode == SETPOINTS


@pytest.mark.parametrize("mode", [SETPOINTS, BODY_FORCE])
def test_vehicle_safety_silences_autonomy_and_our_zeros_but_not_the_held_joystick(mode) -> None:
    s = stage(mode)
    fast_link(s)
    for src in ("autonomy", "safety", "stop", "idle"):
        assert s.select(1.0, cmd(src), W, vehicle_safety="EMERGENCY_SURFACE").kind == NOTHING
    j = s.select(1.0, cmd("joystick", frame="open_loop"), None, vehicle_safety="EMERGENCY_SURFACE")
    assert j.kind == SETPOINTS and j.frame_id == "open_loop"


@pytest.mark.parametrize("mode", [SETPOINTS, BODY_FORCE])
def test_own_safety_sends_zeros_for_zero_hold_then_nothing(mode) -> None:
    s = stage(mode)
    fast_link(s)
    hold = B.output.zero_hold
    first = s.select(10.0, cmd("safety", sp=(0.0,) * 5, reason="navigation stale"), None)
    assert first.kind == mode
    assert first.setpoints in ((0.0,) * 5, ()) and first.wrench == (0.0,) * 4
    assert s.select(10.0 + hold - 0.1, cmd("safety", sp=(0.0,) * 5), None).kind == mode
    late = s.select(10.0 + hold + 0.1, cmd("safety", sp=(0.0,) * 5), None)
    assert late.kind == NOTHING and "vehicle's own controller" in late.note


@pytest.mark.parametrize("mode", [SETPOINTS, BODY_FORCE])
def test_idle_is_silent(mode) -> None:
    assert stage(mode).select(0.0, cmd("idle", reason="mission paused"), None).kind == NOTHING


def test_check_pulses_fly_in_the_mode() -> None:
    assert stage(SETPOINTS).for_check(W, SP).kind == SETPOINTS
    assert stage(BODY_FORCE).for_check(W, SP).wrench == W


@pytest.mark.parametrize("mode", [SETPOINTS, BODY_FORCE])
def test_open_loop_only_while_the_operator_holds_a_live_joystick(mode) -> None:
    """Take-control keeps COLA2's open-loop rank; a lost joystick does not: zeros at the
    autonomy rank (never above the vehicle's safety) while the operator keeps control; nothing
    at all while the vehicle's safety acts. The operator's joystick back: open loop again."""
    from g500_onshore.gnc.arbiter import JOYSTICK_LOST

    s = stage(mode)
    fast_link(s)
    held = s.select(1.0, cmd("joystick", frame="open_loop"), None)
    assert held.kind == SETPOINTS and held.frame_id == "open_loop"
    lost = cmd("joystick", sp=(0.0,) * 5, frame="open_loop", reason=f"{JOYSTICK_LOST} (no valid message for 0.6 s)")
    first = s.select(2.0, lost, None)
    assert first.kind == mode and "open_loop" not in first.frame_id
    assert first.setpoints in ((0.0,) * 5, ()) and first.wrench == (0.0,) * 4
    assert s.select(2.0 + B.output.zero_hold + 10.0, lost, None).kind == mode      # as long as it is lost
    assert s.select(3.0, lost, None, vehicle_safety="EMERGENCY_SURFACE").kind == NOTHING
    assert s.select(5.0, cmd("joystick", frame="open_loop"), None).frame_id == "open_loop"


@pytest.mark.parametrize("mode", [SETPOINTS, BODY_FORCE])
def test_without_autonomy_nothing_outranks_the_vehicle(mode) -> None:
    """Every source but a live joystick: silence, or zeros below the "open_loop" ranks."""
    from g500_onshore.vehicle.cola2 import frame_rank

    s = stage(mode)
    fast_link(s)
    safety_rank = frame_rank("safety")
    for t, src in enumerate(("idle", "safety", "stop", "autonomy")):
        o = s.select(float(t), cmd(src, sp=(0.0,) * 5, frame="open_loop"), (0.0,) * 4)
        assert o.kind == NOTHING or o.kind == BODY_FORCE or frame_rank(o.frame_id) <= safety_rank
