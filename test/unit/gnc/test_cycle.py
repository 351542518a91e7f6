"""The control cycle: navigation -> filter -> guidance -> control -> allocation -> arbiter."""
from __future__ import annotations

import math

import pytest

from g500_onshore.gnc.cycle import ControlCycle
from g500_onshore.params import load_bridge
from g500_onshore.params import load_controller, load_mission, load_vehicle, parse_mission
from g500_onshore.records import JoySample, NavSample, SafetySample

PROGRESS_KEYS = {"t", "segment", "start", "target", "active_waypoint", "n_waypoints", "phase", "source",
                 "mission_state", "reason", "cross_track", "along_track", "psi_d", "saturated", "frame_id",
                 "clock", "output_mode", "sent", "heartbeat_age", "captain", "vehicle_recovery",
                 "mission_start", "path_remaining", "path_length", "eta"}


def make_cycle(mode: str = "pathframe", autostart: bool = True, mission=None) -> ControlCycle:
    return ControlCycle(vehicle=load_vehicle(), controller=load_controller(mode=mode),
                        mission=mission or parse_mission({"waypoints": [[0, 0, 4], [30, 0, 4], [30, 20, 4]]}),
                        settings=load_bridge(), autostart=autostart)


def nav(t: float, n: float = 0.0, e: float = 0.0, d: float = 4.0, yaw: float = 0.0, u: float = 0.0) -> NavSample:
    return NavSample(stamp=t, north=n, east=e, depth=d, yaw=yaw, u=u, latitude=41.77, longitude=3.03,
                     origin_latitude=41.77, origin_longitude=3.03)


def feed(c: ControlCycle, t0: float, t1: float, n: float = 0.0, **kw) -> None:
    """Navigation at 20 Hz from t0 to t1; a millimetre of jitter so it is not a frozen stream."""
    t = t0
    while t <= t1 + 1e-9:
        c.on_navigation(nav(t, n=n + 1e-3 * math.sin(7.0 * t), **kw), t)
        t += 0.05


def test_no_navigation_no_thrust_with_a_reason() -> None:
    c = make_cycle()
    r = c.step(0.0)
    assert r.command.setpoints == (0.0,) * 5
    assert r.command.reason
    assert set(r.progress.as_dict()) == PROGRESS_KEYS
    assert math.isnan(r.cross_track)


def test_autonomy_drives_forward_on_the_first_leg() -> None:
    c = make_cycle()
    feed(c, 0.0, 1.0)
    r = c.step(1.0)
    assert r.command.source == "autonomy" and r.command.reason == ""
    assert r.progress.source == "autonomy" and r.progress.segment == 0
    assert r.progress.active_waypoint == 1
    sp = r.command.setpoints
    assert len(sp) == 5 and all(-1.0 <= s <= 1.0 for s in sp)
    # surge pair pushes forward: negative setpoints through T's -1 entries (Eq. 6)
    assert sp[0] < 0 and sp[1] < 0
    # buoyancy feed-forward pushes down with the heave pair (negative setpoints, Z > 0)
    assert sp[2] < 0 and sp[3] < 0
    assert r.command.frame_id == "girona500/onshore/safety"


def test_without_autostart_the_mission_waits_for_start() -> None:
    c = make_cycle(autostart=False)
    feed(c, 0.0, 1.0)
    r = c.step(1.0)
    assert r.command.setpoints == (0.0,) * 5 and r.progress.source == "idle" and r.progress.mission_state == "idle"
    ok, _ = c.start(1.0)
    assert ok
    assert c.step(1.05).command.source == "autonomy"


def test_navigation_lost_means_zero_within_the_timeout() -> None:
    c = make_cycle()
    feed(c, 0.0, 1.0)
    assert c.step(1.0).command.source == "autonomy"
    timeout = load_bridge().arbiter.nav_timeout
    r = c.step(1.0 + timeout + 0.1)
    assert r.command.setpoints == (0.0,) * 5
    assert r.command.source == "safety" and "stale" in r.command.reason


def test_joystick_overrides_and_autonomy_waits_for_resume() -> None:
    c = make_cycle()
    feed(c, 0.0, 1.0)
    assert c.step(1.0).command.source == "autonomy"
    axes = [0.0] * 8
    axes[1] = 1.0                                   # full forward
    c.on_joystick(JoySample(1.01, tuple(axes), (0,) * 8), 1.01)
    press = (1,) + (0,) * 7
    c.on_joystick(JoySample(1.02, tuple(axes), press), 1.02)
    c.on_joystick(JoySample(1.03, tuple(axes), (0,) * 8), 1.03)
    r = c.step(1.05)
    assert r.command.source == "joystick" and r.command.frame_id == "open_loop"
    assert r.command.setpoints[0] < 0 and r.command.setpoints[1] < 0
    # joystick silent longer than its timeout: zero, joystick keeps control
    feed(c, 1.05, 2.0)
    r = c.step(1.03 + 0.5 + 0.1)
    assert r.command.setpoints == (0.0,) * 5 and r.command.source == "joystick"
    r = c.step(3.0)
    assert r.command.source == "joystick"           # autonomy does not come back by itself
    ok, _ = c.resume(3.0)
    assert ok
    feed(c, 2.05, 3.1)
    assert c.step(3.1).command.source == "autonomy"


def test_supervisor_abort_latches_until_resume() -> None:
    c = make_cycle()
    feed(c, 0.0, 1.0)
    c.on_safety(SafetySample(1.0, 0, 2, "low battery"), 1.0)
    r = c.step(1.0)
    assert r.command.setpoints == (0.0,) * 5 and "recovery action ABORT" in r.command.reason
    assert not c.resume(1.0)[0]                     # still asked to abort
    c.on_safety(SafetySample(1.1, 0, 0, ""), 1.1)
    assert c.step(1.1).command.source == "safety"   # latched
    assert c.resume(1.1)[0]
    assert c.step(1.1).command.source == "autonomy"


def test_progress_survives_a_restart_and_waits_for_resume() -> None:
    c = make_cycle()
    t = 0.0
    # fly the vehicle along the first leg by hand: navigation walks to waypoint 1
    for i in range(1400):
        t = i * 0.05
        n = min(30.0, 0.5 * t) + 1e-3 * math.sin(7.0 * t)
        c.on_navigation(nav(t, n=n, yaw=0.0 if n < 29.9 else math.pi / 2, u=0.5 if n < 29.9 else 0.0), t)
        if i % 2 == 0:
            r = c.step(t)
    assert r.progress.active_waypoint == 2
    state = c.snapshot()
    c2 = make_cycle()
    c2.restore(state)
    feed(c2, t, t + 1.0, n=30.0, yaw=math.pi / 2)
    r2 = c2.step(t + 1.0)
    assert r2.command.setpoints == (0.0,) * 5 and r2.progress.mission_state == "paused"
    assert r2.progress.active_waypoint == 2
    assert c2.resume(t + 1.0)[0]
    r3 = c2.step(t + 1.05)
    assert r3.command.source == "autonomy" and r3.progress.active_waypoint == 2


def test_latches_and_the_mission_clock_survive_a_restart() -> None:
    c = make_cycle()
    feed(c, 0.0, 2.0, n=0.0)
    c.step(2.0)
    assert c.step(2.05).command.source == "autonomy"
    c.arbiter._stop = True                     # the operator's stop button, latched
    c.arbiter._abort_latch = "safety supervisor: ABORT"
    state = c.snapshot()
    assert state["latches"]["stop"] and state["mission_clock"]["start"] == pytest.approx(2.0)
    c2 = make_cycle()
    c2.restore(state)
    assert c2.arbiter.mode == "paused" and c2.arbiter.stop_latched
    assert "supervisor" in c2.arbiter.status()["supervisor_abort_latched"]
    assert c2.clock.start == pytest.approx(2.0)
    ok, msg = c2.resume(3.0)
    assert ok and "stop" in msg and "supervisor abort" in msg
    c.abort(3.0)
    c3 = make_cycle()
    c3.restore(c.snapshot())
    assert c3.arbiter.mode == "aborted"        # an aborted mission comes back aborted


def test_mission_done_goes_idle_with_zero_thrust() -> None:
    c = make_cycle(mission=parse_mission({"waypoints": [[0, 0, 4], [5, 0, 4]]}))
    feed(c, 0.0, 0.5, n=0.0)
    assert c.step(0.5).progress.phase == "tracking"
    feed(c, 0.55, 1.5, n=5.0)            # (a jump the EKF takes in, < gate)
    r = c.step(1.5)
    for t in (1.6, 1.7, 1.8):
        feed(c, t - 0.05, t, n=5.0)
        r = c.step(t)
    assert r.progress.phase == "done" and r.progress.mission_state == "completed"
    assert r.command.setpoints == (0.0,) * 5


def test_paper_mode_saturates_far_from_the_target_and_says_so() -> None:
    c = make_cycle(mode="paper", mission=load_mission())
    wp0 = c.waypoints[0]
    feed(c, 0.0, 1.0, n=wp0[0], e=wp0[1], yaw=0.4636)
    r = c.step(1.0)
    assert r.command.saturated and r.progress.saturated
    assert max(abs(s) for s in r.command.setpoints) == pytest.approx(1.0, abs=1e-6)


def test_diagnostics_name_the_filter_and_the_arbiter() -> None:
    c = make_cycle()
    feed(c, 0.0, 1.0)
    c.step(1.0)
    names = [d[0] for d in c.diagnostics()]
    assert any("navigation" in n for n in names) and any("arbiter" in n for n in names)
    assert all(d[1] in (0, 1, 2) for d in c.diagnostics())


def test_zero_command_is_zero() -> None:
    z = make_cycle().zero_command(5.0)
    assert z.setpoints == (0.0,) * 5 and z.stamp == 5.0


def test_update_values_is_update():
    """The control cycle's record-free path gives ControlOutput's fields, in both modes."""
    from g500_onshore.gnc.control import ControlInput, ControlOutput, Controller
    from g500_onshore.params import load_controller, load_vehicle

    veh = load_vehicle()
    for mode in ("paper", "pathframe"):
        a = Controller(load_controller(mode=mode), veh)
        b = Controller(load_controller(mode=mode), veh)
        for k in range(50):
            args = (0.1 * k, 1.0 + 0.01 * k, -2.0, 3.9, 0.4 - 0.01 * k, 0.3, 0.1, -0.02, 0.01,
                    (0.0, 0.0, 4.0), (10.0, 5.0, 4.0), 0.5, k % 7 == 0)
            assert ControlOutput(*b.update_values(*args)) == a.update(ControlInput(*args))


def test_latches_survive_a_restart_through_the_snapshot() -> None:
    c = make_cycle()
    feed(c, 0.0, 1.0)
    c.step(1.0)
    c.on_safety(SafetySample(1.05, 0, 3, "Missing teleoperation link"), 1.05)
    r = c.step(1.1)
    assert r.command.source == "safety" and c.arbiter.vehicle_safety
    assert r.wrench is None
    saved = c.snapshot()
    c2 = make_cycle(autostart=False)
    c2.restore(saved)
    assert c2.arbiter.mode == "paused" and "Missing teleoperation link" in c2.arbiter.vehicle_safety
    feed(c2, 1.0, 2.0)
    assert c2.step(2.0).command.source == "safety"


def test_the_controller_wrench_comes_with_an_autonomy_command() -> None:
    c = make_cycle()
    feed(c, 0.0, 1.0)
    r = c.step(1.0)
    assert r.command.source == "autonomy" and r.wrench is not None and len(r.wrench) == 4
    assert r.wrench[0] > 0.0                      # forward along the first leg


def test_the_predictors_disturbance_estimate_survives_a_restart() -> None:
    """What the model misses (the loop predictor's disturbance estimate) is a property of the
    vehicle and the water: a restarted bridge takes it back from the state file instead of
    learning it again; a malformed value is ignored (the estimate starts from zero)."""
    c = make_cycle()
    assert c.predictor is not None
    c.predictor.disturbance = [1.5, -2.0, 40.0, 0.25]
    state = c.snapshot()
    assert state["disturbance"] == [1.5, -2.0, 40.0, 0.25]
    c2 = make_cycle()
    c2.restore(state)
    assert list(c2.predictor.disturbance) == [1.5, -2.0, 40.0, 0.25]
    for bad in ([1.0, 2.0, 3.0], [1.0, float("nan"), 0.0, 0.0], [True, 0.0, 0.0, 0.0], "x", None):
        c3 = make_cycle()
        before = list(c3.predictor.disturbance)
        c3.restore(dict(state, disturbance=bad))
        assert list(c3.predictor.disturbance) == before
