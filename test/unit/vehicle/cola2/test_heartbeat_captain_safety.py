"""SPEC 12: the teleoperation heartbeat's 60 s rule, the captain, the safety supervisor."""
import pytest

from g500_onshore.params import ParameterError, load_vehicle
from g500_onshore.vehicle.cola2 import (KEEP_POSITION_REQUESTER, MISSING_TELEOPERATION, SAFETY_FRAME, Captain,
                                        CaptainState, Cola2VehicleSide, Priority, RecoveryLevel, SafetySupervisor,
                                        TeleoperationHeartbeat, frame_rank, heartbeat_answer)


def run_side(side, until, answer=lambda t: True, t0=0.0):
    """Tick ``side`` at 10 Hz to ``until``, answering each beat at once when ``answer(t)``."""
    ticks = []
    k = 0
    while t0 + k * 0.1 <= until + 1e-9:
        t = t0 + k * 0.1
        side.navigation_in(t, (0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0))
        tick = side.tick(t)
        if tick.heartbeat and answer(t):
            side.heartbeat_in(t, heartbeat_answer(tick.heartbeat))
        ticks.append(tick)
        k += 1
    return ticks


@pytest.fixture
def side():
    return Cola2VehicleSide(load_vehicle(), thrusters_enabled=True)


def test_beats_each_second_and_answer_is_n_plus_one_ack():
    hb = TeleoperationHeartbeat(0.0)
    beats = [hb.beat(0.1 * k) for k in range(31)]
    assert [b for b in beats if b] == ["1 ok", "2 ok", "3 ok", "4 ok"]
    assert heartbeat_answer("3 ok") == "4 ack" and heartbeat_answer("x") is None
    assert hb.answer(3.0, "4 ack") and hb.last_answer == 3.0
    assert not hb.answer(3.1, "4 ok") and not hb.answer(3.1, "9 ack")     # wrong form, never sent


def test_rule_fires_at_60_s_without_an_answer(side):
    ticks = run_side(side, 61.0, answer=lambda t: False)
    fired = [(a[0], a[1], a[2]) for tk in ticks for a in tk.actions]
    assert len(fired) == 1
    t, level, text = fired[0]
    assert 60.0 < t <= 60.15 and level == RecoveryLevel.ABORT_AND_SURFACE and text == MISSING_TELEOPERATION
    assert side.supervisor.level == 3 and side.captain.surface_hold is not None


def test_rule_does_not_fire_with_answers(side):
    run_side(side, 600.0)
    assert side.supervisor.raised == []


def test_answers_that_stop_fire_60_s_after_the_last(side):
    run_side(side, 100.0, answer=lambda t: t < 30.0)
    assert [round(a[0], 1) for a in side.supervisor.raised] == [pytest.approx(89.1, abs=0.15)]


def test_rule_silent_while_the_captain_runs_an_external_mission(side):
    assert side.enable_external_mission("/onshore_bridge") == (True, "external mission enabled")
    run_side(side, 120.0, answer=lambda t: False)
    assert side.supervisor.raised == [] and side.captain.state == CaptainState.EXTERNALMISSION
    # idle again with no answer for more than 60 s: it fires at once
    side.disable_external_mission("/onshore_bridge")
    run_side(side, 121.0, answer=lambda t: False, t0=120.1)
    assert side.supervisor.raised[0][2] == MISSING_TELEOPERATION


def test_captain_calls_the_callers_disable_when_it_ends_the_external_mission(side):
    side.enable_external_mission("/girona500/onshore_bridge")
    side.supervisor.raise_action(0.0, 0, "")
    side.supervisor._events = [(5.0, int(RecoveryLevel.ABORT), "battery")]
    ticks = run_side(side, 6.0)
    calls = [c for tk in ticks for c in tk.disable_calls]
    assert calls == ["/girona500/onshore_bridge/disable"]
    assert side.captain.idle and side.captain.external_caller is None
    # ended by its caller: no call back
    side.supervisor.raise_action(6.0, 0, "")
    side.enable_external_mission("/b")
    side.disable_external_mission("/b")
    assert side.disable_calls == calls


def test_captain_external_mission_refusals():
    c = Captain()
    assert c.enable_external_mission("/a")[0] and c.external_caller == "/a"
    assert not c.enable_external_mission("/b")[0] and c.external_caller == "/a"
    assert c.disable_external_mission("/a")[0] and c.idle
    assert not Captain().disable_external_mission("/a")[0]


def test_abort_and_surface_keeps_position_on_the_surface_at_safety():
    c = Captain()
    c.enable_external_mission("/bridge")
    assert c.abort("x", surface=True, navigation=(10.0, 20.0, 4.0, 0.5, 0, 0, 0, 0)) == ["/bridge/disable"]
    assert c.idle and c.surface_hold == (10.0, 20.0, 0.5)
    (r,) = c.requests(1.0, (12.0, 20.0, 3.0, 0.5, 0, 0, 0, 0))
    assert r.priority == Priority.SAFETY == 30 and r.requester == KEEP_POSITION_REQUESTER
    assert r.wrench[2] < 0                                  # up
    assert r.wrench[0] < 0                                  # north of the hold, facing ~north: back


def test_emergency_surface_publishes_setpoints_framed_safety_that_push_up(side):
    side.supervisor._events = [(1.0, int(RecoveryLevel.EMERGENCY_SURFACE), "leak")]
    ticks = run_side(side, 2.0)
    em = [tk.emergency for tk in ticks if tk.emergency]
    assert len(em) == 11                                  # 1.0 .. 2.0 s at 10 Hz
    frame, sp = em[0]
    assert frame == SAFETY_FRAME and frame_rank(frame) == 1
    # heave thrusters positive: push up through T's -1 heave entries
    z = side.thrusters.wrench_from_setpoints(sp)[2]
    assert z < -50.0
    assert side.setpoints(2.0) == sp and side.selector.frame_in_force(2.0) == "safety"
    # an open_loop stream outranks it (SPEC 12): whoever sends one must stop
    assert side.setpoints_in(2.05, "open_loop", (0.0,) * 5) is None


def test_bridge_framed_safety_alternates_with_emergency_surface_never_outranks(side):
    side.supervisor._events = [(0.0, int(RecoveryLevel.EMERGENCY_SURFACE), "leak")]
    side.tick(0.0)
    assert side.setpoints_in(0.05, "girona500/onshore/safety", (0.0,) * 5) is None   # equal rank
    assert side.tick(0.1).emergency_passed


def test_schedule_and_bad_events():
    s = SafetySupervisor([(2.0, 2, "a"), (1.0, 1, "i"), (3.0, 0, "")])
    assert s.step(1.5) == [(1.5, 1, "i")] and s.level == 1
    assert s.step(2.0) == [(2.0, 2, "a")] and s.level == 2
    s.step(3.0)
    assert s.level == 0 and len(s.raised) == 2
    with pytest.raises(ParameterError, match="safety_events"):
        Cola2VehicleSide(load_vehicle(), safety_events=[(1.0, 9, "x")])


def test_controller_output_enters_the_selector_once_per_tick(side):
    side.tick(0.0)
    side.tick(0.1)
    assert side.selector.passed["girona500/base_link"] == 2


def test_an_answer_after_the_rule_fired_clears_the_action_not_the_surface_hold(side):
    run_side(side, 61.0, answer=lambda t: False)
    assert side.supervisor.level == RecoveryLevel.ABORT_AND_SURFACE
    run_side(side, 63.0, t0=61.1)
    assert side.supervisor.level == RecoveryLevel.NONE and side.supervisor.text == ""
    assert side.captain.surface_hold is not None                 # until a mission is enabled again
    assert side.enable_external_mission("/bridge")[0] and side.captain.surface_hold is None
