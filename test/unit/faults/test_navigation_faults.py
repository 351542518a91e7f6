"""Fault matrix, navigation (issue 8, SPEC section 6): bad NavSts through ControlCycle.

Every bad sample must be rejected with the right reason and have no effect at all on the
commands (checked against a twin cycle that never saw it); a stream of bad data must end in
zero thrust (no thrust from bad data), and the mission continues once good data returns.
"""
from __future__ import annotations

import math
from dataclasses import replace

import pytest

from fault_helpers import (BRIDGE, CYCLE, NAV_TIMEOUT, drive, is_zero, nav_at, straight_cycle, well_formed)
from g500_onshore.gnc.navigation import Reason
from g500_onshore.params import parse_mission
from g500_onshore.geometry import wrap_angle

DELAY = 0.1       # navigation arrives 100 ms after its stamp
T_BAD = 5.0       # when the fault is injected (the vehicle is mid-leg, autonomy driving)

NAN, INF = math.nan, math.inf

#: id -> (make the bad sample from the good one arriving at ``now``, expected Reason)
SINGLE = {
    "nan-north": (lambda s, now: replace(s, north=NAN), Reason.NON_FINITE),
    "inf-east": (lambda s, now: replace(s, east=INF), Reason.NON_FINITE),
    "nan-depth": (lambda s, now: replace(s, depth=NAN), Reason.NON_FINITE),
    "nan-yaw": (lambda s, now: replace(s, yaw=NAN), Reason.NON_FINITE),
    "-inf-u": (lambda s, now: replace(s, u=-INF), Reason.NON_FINITE),
    "nan-r": (lambda s, now: replace(s, r=NAN), Reason.NON_FINITE),
    "nan-stamp": (lambda s, now: replace(s, stamp=NAN), Reason.NON_FINITE),
    "inf-stamp": (lambda s, now: replace(s, stamp=INF), Reason.NON_FINITE),
    "nan-latitude": (lambda s, now: replace(s, latitude=NAN), Reason.NON_FINITE),
    "huge-north": (lambda s, now: replace(s, north=1e308, east=1e308), Reason.NON_FINITE),
    "latlon-zero": (lambda s, now: replace(s, latitude=0.0, longitude=0.0), Reason.INVALID),
    "out-of-order": (lambda s, now: replace(s, stamp=s.stamp - 0.3, east=s.east - 0.15), Reason.OUT_OF_ORDER),
    "duplicate": (lambda s, now: s, Reason.DUPLICATE),
    "duplicate-other-content": (lambda s, now: replace(s, east=s.east + 0.3), Reason.DUPLICATE),
    "future-1s": (lambda s, now: replace(s, stamp=now + 1.0), Reason.FUTURE),
    "stale-2s": (lambda s, now: replace(s, stamp=now - 2.0), Reason.STALE),
    "jump-50m": (lambda s, now: replace(s, stamp=s.stamp + 0.01, north=s.north + 50.0), Reason.OUTLIER),
    "jump-50m-depth": (lambda s, now: replace(s, stamp=s.stamp + 0.01, depth=s.depth + 50.0), Reason.OUTLIER),
}


def _twin_run(bad, t_bad=T_BAD, t_end=T_BAD + 2.0):
    """Two identical cycles; ``b`` also gets ``bad(good, now)`` right after the good sample at
    ``t_bad``. Returns (commands of a, commands of b, b's verdict on the bad sample)."""
    a, b = straight_cycle(), straight_cycle()
    ra = drive(a, 0.0, t_bad, delay=DELAY)
    rb = drive(b, 0.0, t_bad, delay=DELAY)
    good = nav_at(t_bad - DELAY)
    a.on_navigation(good, t_bad)
    b.on_navigation(good, t_bad)
    verdict = b.on_navigation(bad(good, t_bad), t_bad)
    ra += drive(a, t_bad, t_end, delay=DELAY)
    rb += drive(b, t_bad, t_end, delay=DELAY)
    return ra, rb, verdict


@pytest.mark.parametrize("case", list(SINGLE))
def test_single_bad_sample_rejected_without_effect(case):
    make, reason = SINGLE[case]
    ra, rb, verdict = _twin_run(make)
    print(f"\n[nav {case}] verdict: accepted={verdict.accepted} reason={verdict.reason!r}")
    assert not verdict.accepted and verdict.reason == reason
    assert all(well_formed(r.command.setpoints) for r in rb)
    # no effect at all: the same commands as the twin that never saw it
    assert [r.command.setpoints for r in ra] == [r.command.setpoints for r in rb]
    assert all(r.command.source == "autonomy" for r in rb[-20:])


#: id -> (bad(t_stamp, now) for every sample of the faulty stretch, allowed reasons)
STREAMS = {
    "nan": (lambda ts, now: nav_at(ts, north=NAN), {Reason.NON_FINITE}),
    "inf": (lambda ts, now: nav_at(ts, yaw=INF), {Reason.NON_FINITE}),
    "latlon-zero": (lambda ts, now: nav_at(ts, latitude=0.0, longitude=0.0), {Reason.INVALID}),
    "out-of-order": (lambda ts, now: nav_at(T_BAD - DELAY - 0.5 - 0.1 * (now - T_BAD)),
                     {Reason.OUT_OF_ORDER, Reason.STALE}),
    "future": (lambda ts, now: nav_at(now + 1.0), {Reason.FUTURE}),
    "stale": (lambda ts, now: nav_at(now - 1.5), {Reason.STALE}),
    # the very same message again and again (same stamp)
    "repeated-message": (lambda ts, now: nav_at(T_BAD - DELAY), {Reason.DUPLICATE, Reason.STALE}),
}


@pytest.mark.parametrize("case", list(STREAMS))
def test_bad_stream_gives_no_thrust_and_mission_continues(case):
    make, allowed = STREAMS[case]
    t_back = T_BAD + 3.0            # good data returns (before navigation_latch = 5 s)
    c = straight_cycle()
    drive(c, 0.0, T_BAD, delay=DELAY)
    verdicts = []

    def nav(ts):
        now = ts + DELAY
        if now < T_BAD - 1e-9 or now >= t_back - 1e-9:
            return nav_at(ts)
        return make(ts, now)

    out = []
    for i in range(round((t_back + 3.0 - T_BAD) * 20)):
        now = T_BAD + i * 0.05
        v = c.on_navigation(nav(now - DELAY), now)
        if T_BAD <= now < t_back - 1e-9:
            verdicts.append(v)
        if i % 2 == 0:
            out.append(c.step(now))
    bad_reasons = {v.reason for v in verdicts[1:]}     # the first may be the last good one
    assert bad_reasons <= allowed, bad_reasons
    assert all(well_formed(r.command.setpoints) for r in out)
    first_zero = next(r for r in out if is_zero(r.command.setpoints))
    latency = first_zero.estimate.age        # since the stamp of the newest accepted fix
    during = [r for r in out if first_zero.progress.t <= r.progress.t < t_back - 1e-9]
    back = next(r for r in out if r.progress.t >= t_back - 1e-9 and r.command.source == "autonomy")
    print(f"\n[nav stream {case}] reasons {sorted(bad_reasons)}; zero thrust {latency:.2f} s after the last "
          f"good fix ({first_zero.command.reason!r}); autonomy back {back.progress.t - t_back:.2f} s "
          f"after good data")
    assert latency <= NAV_TIMEOUT + CYCLE + 1e-9
    assert all(is_zero(r.command.setpoints) and r.command.source == "safety" and r.command.reason for r in during)
    assert back.progress.t - t_back <= CYCLE + 1e-9
    assert not is_zero(back.command.setpoints)


def test_frozen_stream_new_stamps_detected():
    """The navigator repeats the same content with new stamps (a frozen sensor): after
    frozen_after (2 s) the samples are rejected as "frozen stream" and the estimate is
    unhealthy -> zero thrust; when the content moves again, autonomy continues."""
    frozen_after = BRIDGE.navigation.frozen_after
    c = straight_cycle()
    drive(c, 0.0, T_BAD, delay=DELAY)
    frozen = nav_at(T_BAD - DELAY)
    t_back = T_BAD + 4.0
    out, reasons = [], []
    for i in range(round((t_back + 2.0 - T_BAD) * 20)):
        now = T_BAD + i * 0.05
        ts = now - DELAY
        s = replace(frozen, stamp=ts) if now < t_back - 1e-9 else nav_at(ts)
        v = c.on_navigation(s, now)
        if now < t_back - 1e-9:
            reasons.append((now, v.reason))
        if i % 2 == 0:
            out.append(c.step(now))
    first_frozen = next(t for t, r in reasons if r == Reason.FROZEN)
    first_zero = next(r for r in out if is_zero(r.command.setpoints))
    back = next(r for r in out if r.progress.t >= t_back - 1e-9 and r.command.source == "autonomy")
    print(f"\n[nav frozen stream] frozen detected {first_frozen - T_BAD:.2f} s after the freeze "
          f"(frozen_after {frozen_after:g} s); zero thrust at +{first_zero.progress.t - T_BAD:.2f} s "
          f"({first_zero.command.reason!r}); autonomy back +{back.progress.t - t_back:.2f} s after fresh data")
    # until it counts as frozen, the still position disagrees with the reported 0.5 m/s:
    # outliers, possibly a re-initialisation on the still position
    assert {r for _, r in reasons} <= {Reason.ACCEPTED, Reason.OUTLIER, Reason.REINIT_JUMP, Reason.FROZEN}
    assert first_frozen - T_BAD <= frozen_after + 0.1 + 1e-9
    assert first_zero.progress.t - T_BAD <= frozen_after + 0.1 + CYCLE + 1e-9
    assert "frozen" in first_zero.command.reason
    assert all(is_zero(r.command.setpoints) for r in out if first_zero.progress.t <= r.progress.t < t_back - 1e-9)
    assert back.progress.t - t_back <= CYCLE + 1e-9
    assert all(well_formed(r.command.setpoints) for r in out)


def test_persistent_50m_jump_reinitialises_after_consistent_outliers():
    """A 50 m jump that stays (a navigation reset): the first reinit_after - 1 samples are
    outliers (no effect), then the filter re-initialises on the new position; setpoints stay
    finite and within [-1, 1] throughout."""
    n = BRIDGE.navigation.reinit_after
    c = straight_cycle()
    drive(c, 0.0, T_BAD, delay=DELAY)
    reasons = []
    out = []
    for i in range(40):
        now = T_BAD + i * 0.05
        v = c.on_navigation(nav_at(now - DELAY, north=50.0), now)
        reasons.append(v.reason)
        if i % 2 == 0:
            out.append(c.step(now))
    print(f"\n[nav persistent 50 m jump] verdicts: {reasons[:n + 1]} ... "
          f"re-initialised at sample {reasons.index(Reason.REINIT_JUMP) + 1}")
    assert reasons[:n - 1] == [Reason.OUTLIER] * (n - 1)
    assert reasons[n - 1] == Reason.REINIT_JUMP
    assert set(reasons[n:]) <= {Reason.ACCEPTED, Reason.OUTLIER}
    assert all(well_formed(r.command.setpoints) for r in out)
    assert abs(out[-1].estimate.north - 50.0) < 1.0


SOUTH = parse_mission({"waypoints": [[40.0, 0.0, 4.0], [0.0, 0.0, 4.0], [0.0, 20.0, 4.0]]})


def _south_nav(ts, flip=lambda i: i % 2, shift=0.0):
    i = round(ts * 20)
    yaw = (math.pi - 0.004) if flip(i) else (-math.pi + 0.004)
    return nav_at(ts, north=40.0 - 0.5 * ts, yaw=yaw + shift, speed=0.0, u=0.5)


def test_yaw_wrapping_across_pi():
    """Heading South (psi = +-pi) with yaw alternating between +pi - 0.004 and -pi + 0.004:
    every sample accepted, the estimate stays at the wrap, no spurious yaw torque; the same
    stream written with yaw + 2 pi gives the same commands."""
    a = straight_cycle(mission=SOUTH)
    b = straight_cycle(mission=SOUTH)
    ra = drive(a, 0.0, 10.0, nav=_south_nav, delay=DELAY)
    rb = drive(b, 0.0, 10.0, nav=lambda ts: _south_nav(ts, shift=2 * math.pi if round(ts * 20) % 3 else 0.0),
               delay=DELAY)
    h = a.filter_health()
    yaw_err = max(abs(wrap_angle(r.estimate.yaw - math.pi)) for r in ra[5:])
    diff = max(abs(r.command.setpoints[0] - r.command.setpoints[1]) for r in ra[20:])
    twin = max(abs(x - y) for r, q in zip(ra, rb) for x, y in zip(r.command.setpoints, q.command.setpoints))
    print(f"\n[nav yaw wrap] rejected {h['rejected_total']} of {h['accepted'] + h['rejected_total']}; "
          f"max |yaw estimate - pi| {math.degrees(yaw_err):.2f} deg; max surge-thruster differential "
          f"{diff:.4f}; max difference vs yaw+2pi twin {twin:.2e}")
    assert h["rejected_total"] == 0
    assert yaw_err < math.radians(1.0)
    assert diff < 0.1
    assert twin < 1e-6
    assert all(r.command.source == "autonomy" for r in ra[5:])


# ------------------------------------------- spikes the position gate cannot see, absurd fixes
# (found by this matrix, fixed in gnc/navigation/ (gates.py): the per-component gate on yaw, DVL and
# gyro innovations, and the plausibility limits)

SPIKES = {
    "dvl-u-3mps": dict(u=3.0),          # surge 0.5 -> 3 m/s: surge thrusters flip to full astern
    "dvl-v-5mps": dict(v=5.0),
    "dvl-w-2mps": dict(w=2.0),
    "yaw-rate-1radps": dict(r=1.0),
    "yaw-90deg": dict(yaw=0.0),         # heading East (pi/2) reported as North for one sample
}


@pytest.mark.parametrize("case", list(SPIKES))
def test_single_velocity_or_yaw_spike_is_an_outlier(case):
    """One NavSts whose position fits but whose DVL velocity / yaw rate / yaw is far off the
    filter's prediction should be rejected as an outlier, like a position jump, and leave the
    commands unchanged."""
    ra, rb, verdict = _twin_run(lambda s, now: replace(s, stamp=s.stamp + 0.01, **SPIKES[case]))
    worst = max(abs(x - y) for r, q in zip(ra, rb) for x, y in zip(r.command.setpoints, q.command.setpoints))
    print(f"\n[nav spike {case}] verdict {verdict.reason!r}; max setpoint change vs twin {worst:.3f}")
    assert not verdict.accepted and verdict.reason == Reason.OUTLIER
    assert worst <= 0.05


def test_absurd_first_fix_rejected():
    c = straight_cycle()
    v = c.on_navigation(nav_at(0.0, north=1e300, u=1e300), 0.1)
    print(f"\n[nav absurd first fix] verdict {v.reason!r}")
    assert not v.accepted and v.reason == Reason.IMPLAUSIBLE
