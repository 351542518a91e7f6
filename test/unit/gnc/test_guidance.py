"""LOS guidance (Eq. 13-16) and cascade switching (Eq. 17, Section 4.2)."""
from __future__ import annotations

import json
import math

import pytest

from g500_onshore.gnc.guidance import (GuidanceOutput, LosGuidance, PathGuidance, along_track,
                                       cross_track_error, path_angle)
from g500_onshore.params import PidGains
from g500_onshore.geometry import wrap_angle

DEG = math.radians(1.0)
LOS = PidGains(kp=0.0333)


# ------------------------------------------------------------------ Eq. 14, 16
def test_cross_track_sign_hand_worked():
    # leg north, vehicle 2 m east of it: right of the leg, e > 0
    assert cross_track_error(5.0, 2.0, (0.0, 0.0), (10.0, 0.0)) == pytest.approx(2.0)
    assert cross_track_error(5.0, -2.0, (0.0, 0.0), (10.0, 0.0)) == pytest.approx(-2.0)
    # leg east (chi_p = 90 deg), vehicle 3 m south: e = -(N - N_k) sin 90 = +3
    assert cross_track_error(-3.0, 4.0, (0.0, 0.0), (0.0, 10.0)) == pytest.approx(3.0)
    # leg south-west from (10, 10): chi_p = -135 deg; vehicle at (10, 12) (east of start):
    # e = -(0) sin + 2 cos(-135) = -sqrt(2)
    assert path_angle((10.0, 10.0), (0.0, 0.0)) == pytest.approx(-0.75 * math.pi)
    assert cross_track_error(10.0, 12.0, (10.0, 10.0), (0.0, 0.0)) == pytest.approx(-math.sqrt(2))
    # the formula literally
    chi = math.atan2(7.0 - 1.0, 3.0 - 2.0)
    n, e = 4.2, -1.3
    assert cross_track_error(n, e, (2.0, 1.0), (3.0, 7.0)) == pytest.approx(
        -(n - 2.0) * math.sin(chi) + (e - 1.0) * math.cos(chi), abs=1e-15)


def test_along_track():
    assert along_track(5.0, 2.0, (0.0, 0.0), (10.0, 0.0)) == pytest.approx(5.0)
    assert along_track(-3.0, 4.0, (0.0, 0.0), (0.0, 10.0)) == pytest.approx(4.0)
    assert along_track(0.0, 0.0, (10.0, 10.0), (0.0, 0.0)) == pytest.approx(math.sqrt(200))


# ------------------------------------------------------------------ Eq. 15
def test_chi_r_proportional_and_saturation():
    los = LosGuidance(LOS)
    assert los.update(0.0, 0.0) == 0.0
    assert los.update(2.0, 0.1) == pytest.approx(math.atan(-0.0333 * 2.0))
    # right of the path (e > 0) -> steer left (chi_r < 0)
    assert los.update(1e6, 0.2) == pytest.approx(-math.pi / 2, abs=1e-4)
    assert los.update(1e300, 0.3) == pytest.approx(-math.pi / 2, abs=1e-12)
    assert los.update(-1e300, 0.4) == pytest.approx(math.pi / 2, abs=1e-12)
    assert abs(los.update(-1e300, 0.5)) <= math.pi / 2


def test_integral_accumulates_with_caller_time_and_is_clamped():
    los = LosGuidance(PidGains(kp=0.0, ki=0.01, integral_limit=0.5))
    assert los.update(1.0, 10.0) == 0.0           # first call only sets the time reference
    los.update(1.0, 12.0)                          # dt = 2
    assert los.integral == pytest.approx(2.0)
    assert los.chi_r(0.0) == pytest.approx(math.atan(-0.02))
    los.update(1.0, 11.0)                          # time went backwards: not integrated
    assert los.integral == pytest.approx(2.0)
    los.update(1.0, 11.5)
    assert los.integral == pytest.approx(2.5)
    for k in range(1000):                          # wind-up: |ki * I| stays <= 0.5
        los.update(5.0, 12.0 + k)
    assert los.gains.ki * los.integral == pytest.approx(0.5)
    assert los.chi_r(0.0) == pytest.approx(math.atan(-0.5))
    los.update(-5.0, 1012.0)                       # unwinds at once from the clamp
    assert los.gains.ki * los.integral < 0.5
    los.reset()
    assert los.integral == 0.0


def test_integral_default_limit_and_zero_ki():
    los = LosGuidance(PidGains(kp=0.1, ki=0.1))
    for k in range(200):
        los.update(10.0, float(k))
    assert 0.1 * los.integral == pytest.approx(1.0)     # DEFAULT_LOS_INTEGRAL_LIMIT
    p = LosGuidance(LOS)
    for k in range(10):
        p.update(10.0, float(k))
    assert p.integral == 0.0


def test_los_rejects_non_finite():
    los = LosGuidance(LOS)
    with pytest.raises(ValueError, match="cross_track"):
        los.update(math.nan, 0.0)
    with pytest.raises(ValueError, match="'t'"):
        los.update(0.0, math.inf)


# ------------------------------------------------------------------ switching
SQUARE = [(0.0, 0.0, 4.0), (20.0, 0.0, 4.0), (20.0, 20.0, 4.0), (0.0, 20.0, 4.0)]


def make(waypoints=SQUARE, radius=1.0, tol=DEG, gains=LOS):
    return PathGuidance(waypoints, gains, radius, tol)


def test_tracking_output_on_first_leg():
    g = make()
    g.start((0.0, 0.0, 4.0), 0.0)          # inside waypoint 0's sphere: first leg 0 -> 1
    out = g.update(0.1, 5.0, 2.0, 4.0, 0.0)
    assert isinstance(out, GuidanceOutput)
    assert (out.segment, out.phase, out.active_waypoint, out.n_waypoints) == (0, "tracking", 1, 4)
    assert out.start == SQUARE[0] and out.target == SQUARE[1]
    assert out.chi_p == 0.0
    assert out.cross_track == pytest.approx(2.0)
    assert out.along_track == pytest.approx(5.0)
    assert out.chi_r == pytest.approx(math.atan(-0.0333 * 2.0))
    assert out.psi_d == pytest.approx(out.chi_p + out.chi_r)          # Eq. 13
    assert out.distance_to_target == pytest.approx(math.hypot(15.0, 2.0))
    assert out.yaw_error == pytest.approx(-out.psi_d)
    assert not out.switched
    json.dumps(out.as_dict())


def test_sphere_alone_does_not_switch_and_yaw_alone_does_not_switch():
    g = make()
    g.start((0.0, 0.0, 4.0), 0.0)
    # heading already east (next leg's course) but far from waypoint 1: still tracking leg 0
    out = g.update(1.0, 10.0, 0.0, 4.0, math.pi / 2)
    assert out.phase == "tracking" and out.segment == 0 and out.active_waypoint == 1
    # 3-D sphere: right above waypoint 1 but 2 m shallower -> outside R = 1
    out = g.update(2.0, 20.0, 0.0, 2.0, math.pi / 2 + 0.5)
    assert out.phase == "tracking"
    # inside the sphere, heading north (yaw error 90 deg): turning, the target stays
    out = g.update(3.0, 19.5, 0.2, 4.3, 0.0)
    assert out.phase == "turning" and out.segment == 0 and out.active_waypoint == 1
    assert out.target == SQUARE[1]
    assert out.psi_d == pytest.approx(math.pi / 2) and out.chi_p == pytest.approx(math.pi / 2)
    assert out.chi_r == 0.0 and not out.switched
    # still turning while yaw error >= 1 deg, even after leaving the sphere (latched)
    out = g.update(4.0, 18.0, 0.0, 4.0, math.pi / 2 - 2 * DEG)
    assert out.phase == "turning" and out.active_waypoint == 1
    out = g.update(5.0, 19.9, 0.0, 4.0, math.pi / 2 - 1.0001 * DEG)
    assert out.phase == "turning"
    # both conditions -> next leg active
    out = g.update(6.0, 19.9, 0.0, 4.0, math.pi / 2 - 0.5 * DEG)
    assert out.phase == "tracking" and out.switched
    assert out.segment == 1 and out.active_waypoint == 2
    assert out.start == SQUARE[1] and out.target == SQUARE[2]
    assert out.cross_track == pytest.approx(0.1)      # leg east, vehicle 0.1 m south -> e > 0
    out = g.update(6.1, 19.9, 0.5, 4.0, math.pi / 2)
    assert not out.switched


def test_sphere_and_yaw_in_same_cycle_switches_at_once():
    g = make(waypoints=[(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (20.0, 0.0, 0.0)])
    g.start((0.0, 0.0, 0.0), 0.0)
    out = g.update(1.0, 9.5, 0.0, 0.0, 0.0)          # straight on: yaw error 0
    assert out.phase == "tracking" and out.switched and out.active_waypoint == 2


def test_last_waypoint_done():
    g = make(waypoints=[(0.0, 0.0, 0.0), (10.0, 0.0, 0.0)])
    g.start((0.0, 0.0, 0.0), 0.0)
    out = g.update(1.0, 9.2, 0.3, 0.0, 1.0)           # wrong heading is irrelevant at the end
    assert out.phase == "done" and out.active_waypoint == 1 and out.target == (10.0, 0.0, 0.0)
    out = g.update(2.0, 5.0, 0.0, 0.0, 1.0)
    assert out.phase == "done"


def test_first_leg_from_current_position():
    g = make()
    g.start((-10.0, 5.0, 0.0), 0.0)
    assert g.path[0] == (-10.0, 5.0, 0.0) and g.path[1:] == tuple(SQUARE)
    out = g.update(0.0, -10.0, 5.0, 0.0, 0.0)
    assert out.segment == 0 and out.active_waypoint == 0 and out.target == SQUARE[0]
    assert out.chi_p == pytest.approx(math.atan2(-5.0, 10.0))
    assert out.cross_track == pytest.approx(0.0, abs=1e-12)
    out = g.update(1.0, -0.1, 0.1, 3.8, math.atan2(-5.0, 10.0))
    assert out.phase == "turning" and out.active_waypoint == 0
    assert out.psi_d == pytest.approx(0.0)
    out = g.update(2.0, 0.0, 0.0, 4.0, 0.0)
    assert out.phase == "tracking" and out.switched and out.segment == 1 and out.active_waypoint == 1


def test_pure_descent_leg_takes_next_course():
    g = make()
    g.start((0.0, 0.0, 0.0), 0.0)                     # above waypoint 0, 4 m shallower
    out = g.update(0.0, 0.0, 0.0, 0.0, 0.3)
    assert out.active_waypoint == 0 and out.phase == "tracking"
    assert out.chi_p == 0.0 and out.chi_r == 0.0 and out.psi_d == 0.0
    for v in (out.cross_track, out.psi_d, out.distance_to_target):
        assert math.isfinite(v)


def test_update_before_start_starts_there():
    g = make()
    out = g.update(0.0, 0.0, 0.0, 4.0, 0.0)
    assert g.started and out.active_waypoint == 1


def test_snapshot_restore_tracking_resumes_from_current_position():
    g = make()
    g.start((0.0, 0.0, 4.0), 0.0)
    g.update(1.0, 19.8, 0.0, 4.0, math.pi / 2)        # reaches 1, switches to leg 1 -> 2
    g.update(2.0, 20.0, 8.0, 4.0, math.pi / 2)
    snap = g.snapshot()
    assert snap["active_waypoint"] == 2 and snap["phase"] == "tracking"
    snap = json.loads(json.dumps(snap))                # survives serialisation
    h = make()                                          # "node restart"
    h.restore(snap)
    assert h.active_waypoint == 2 and h.phase == "tracking"
    out = h.update(100.0, 21.0, 9.0, 4.0, math.pi / 2)
    assert out.active_waypoint == 2 and out.phase == "tracking"
    assert out.start == (21.0, 9.0, 4.0) and out.target == SQUARE[2]
    assert out.cross_track == pytest.approx(0.0, abs=1e-12)


def test_snapshot_restore_turning_and_done():
    g = make()
    g.start((0.0, 0.0, 4.0), 0.0)
    g.update(1.0, 19.8, 0.0, 4.0, 0.0)                  # turning at 1
    snap = g.snapshot()
    assert (snap["phase"], snap["active_waypoint"]) == ("turning", 1)
    h = make()
    h.restore(snap)
    out = h.update(50.0, 19.0, 0.3, 4.0, 0.0)           # still turning after the restart
    assert out.phase == "turning" and out.active_waypoint == 1 and out.target == SQUARE[1]
    assert out.psi_d == pytest.approx(math.pi / 2)
    out = h.update(50.1, 19.0, 0.3, 4.0, math.pi / 2)
    assert out.phase == "tracking" and out.active_waypoint == 2
    d = make()
    d.restore({**snap, "phase": "done", "active_waypoint": 3})
    assert d.update(0.0, 5.0, 5.0, 4.0, 0.0).phase == "done"


@pytest.mark.parametrize("bad, match", [
    ({"phase": "tracking", "n_waypoints": 4}, "active_waypoint"),
    ({"active_waypoint": 9, "phase": "tracking", "n_waypoints": 4}, "active_waypoint"),
    ({"active_waypoint": 1, "phase": "flying", "n_waypoints": 4}, "phase"),
    ({"active_waypoint": 1, "phase": "tracking", "n_waypoints": 5}, "5 waypoints"),
    ({"active_waypoint": 1, "phase": "tracking", "n_waypoints": 4,
      "waypoints": [[0, 0, 4], [20, 0, 4], [20, 21, 4], [0, 20, 4]]}, "another mission"),
    ([1, 2], "mapping"),
])
def test_restore_rejects_bad_snapshots(bad, match):
    with pytest.raises(ValueError, match=match):
        make().restore(bad)


def test_skip_to():
    g = make()
    g.start((0.0, 0.0, 4.0), 0.0)
    g.skip_to(3)
    out = g.update(1.0, 5.0, 5.0, 4.0, 0.0)
    assert out.active_waypoint == 3 and out.start == (5.0, 5.0, 4.0) and out.switched
    with pytest.raises(ValueError):
        g.skip_to(4)
    with pytest.raises(ValueError):
        g.skip_to(-1)


def test_los_integral_reset_per_leg():
    g = make(gains=PidGains(kp=0.0333, ki=0.01))
    g.start((0.0, 0.0, 4.0), 0.0)
    for k in range(50):
        g.update(0.1 * k, 5.0, 2.0, 4.0, 0.0)
    assert g.los.integral > 0
    g.update(10.0, 20.0, 0.0, 4.0, math.pi / 2)         # reaches 1 heading east: switches
    assert g.los.integral == 0.0


def test_non_finite_inputs_rejected():
    g = make()
    g.start((0.0, 0.0, 4.0), 0.0)
    for args in [(math.nan, 0, 0, 4, 0), (0, math.inf, 0, 4, 0), (0, 0, math.nan, 4, 0),
                 (0, 0, 0, -math.inf, 0), (0, 0, 0, 4, math.nan)]:
        with pytest.raises(ValueError, match="finite"):
            g.update(*args)
    with pytest.raises(ValueError, match="finite"):
        g.start((math.nan, 0.0, 0.0), 0.0)
    with pytest.raises(ValueError):
        PathGuidance([(0.0, math.nan, 0.0), (1.0, 0.0, 0.0)], LOS, 1.0, DEG)
    with pytest.raises(ValueError, match="acceptance_radii"):
        PathGuidance(SQUARE, LOS, [1.0, 1.0], DEG)
    with pytest.raises(ValueError, match="yaw_tolerances"):
        PathGuidance(SQUARE, LOS, 1.0, 0.0)


def test_closed_loop_kinematic_follows_the_square():
    """A unicycle that turns at a bounded rate follows the square and completes it."""
    g = make(radius=1.0, tol=DEG, gains=PidGains(kp=0.3))
    n, e, d, psi, t, dt = -5.0, -3.0, 4.0, 0.0, 0.0, 0.1
    g.start((n, e, d), t)
    seen, max_e = [], 0.0
    for _ in range(20000):
        out = g.update(t, n, e, d, psi)
        seen.append(out.active_waypoint)
        if out.phase == "done":
            break
        if out.phase == "tracking" and out.segment >= 2 and out.along_track > 3:
            max_e = max(max_e, abs(out.cross_track))
        err = wrap_angle(out.psi_d - psi)
        psi = wrap_angle(psi + max(-0.3, min(0.3, 2.0 * err)) * dt)
        speed = 0.5 if out.phase == "tracking" else 0.0
        if out.phase == "turning":       # the position controller holds the waypoint
            n += 0.5 * (out.target[0] - n) * dt
            e += 0.5 * (out.target[1] - e) * dt
        n += speed * math.cos(psi) * dt
        e += speed * math.sin(psi) * dt
        t += dt
    assert out.phase == "done"
    assert sorted(set(seen)) == [0, 1, 2, 3]
    assert seen == sorted(seen)            # progress is monotone
    assert max_e < 0.1
