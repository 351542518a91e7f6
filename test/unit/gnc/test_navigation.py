"""Navigation filter: gates, timing, yaw wrap, persistent jumps, frozen streams, noise.

Its agreement with the reference implementations (filterpy, dense numpy) is in
``navigation/test_agreement.py``."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from g500_onshore.gnc.navigation import NavigationFilter, Reason
from g500_onshore.params import load_bridge
from g500_onshore.records import NavSample

LAT, LON = 41.98, 3.21   # any valid position (lat = lon = 0 is COLA2's "invalid")


def sample(t, n=0.0, e=0.0, d=4.0, yaw=0.0, u=0.0, v=0.0, w=0.0, r=0.0, **kw):
    kw.setdefault("latitude", LAT)
    kw.setdefault("longitude", LON)
    return NavSample(stamp=t, north=n, east=e, depth=d, yaw=yaw, u=u, v=v, w=w, r=r, **kw)


def track(t0, t1, rate=20.0, speed=1.0, yaw=math.pi / 2, n0=0.0, e0=0.0, noise=0.0, seed=3):
    """Straight track at ``speed`` on heading ``yaw`` (sample noise optional, seeded)."""
    rng = np.random.default_rng(seed)
    out = []
    k = 0
    while t0 + k / rate <= t1 + 1e-9:
        t = t0 + k / rate
        dn, de = rng.normal(0.0, noise, 2) if noise else (0.0, 0.0)
        out.append(sample(t, n0 + speed * math.cos(yaw) * (t - t0) + dn, e0 + speed * math.sin(yaw) * (t - t0) + de,
                          yaw=yaw, u=speed))
        k += 1
    return out


def feed(f, samples, delay=0.0):
    return [f.update(s, s.stamp + delay) for s in samples]


# ------------------------------------------------------------------ basics

def test_no_estimate_before_first_fix_then_initialised():
    f = NavigationFilter()
    assert f.estimate(0.0) is None
    v = f.update(sample(1.0, 3.0, 4.0), 1.0)
    assert v.accepted and v.reason == Reason.INITIALISED
    est = f.estimate(1.0)
    assert est.position == pytest.approx((3.0, 4.0, 4.0))
    assert est.healthy and est.age == 0.0


@pytest.mark.parametrize("field", ["stamp", "north", "east", "depth", "yaw", "u", "v", "w", "r", "latitude"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_gate_non_finite(field, bad):
    f = NavigationFilter()
    f.update(sample(0.0), 0.0)
    v = f.update(replace(sample(0.05), **{field: bad}), 0.05)
    assert not v.accepted and v.reason == Reason.NON_FINITE
    assert f.health()["rejected"]["non-finite"] == 1


def test_gate_invalid_latlon_and_switch():
    f = NavigationFilter()
    v = f.update(sample(0.0, latitude=0.0, longitude=0.0), 0.0)
    assert v.reason == Reason.INVALID and not f.initialised
    f2 = NavigationFilter(replace(load_bridge().navigation, reject_zero_latlon=False))
    assert f2.update(sample(0.0, latitude=0.0, longitude=0.0), 0.0).accepted


def test_gate_stale_future_duplicate_out_of_order():
    f = NavigationFilter()
    assert f.update(sample(10.0), 10.0).accepted
    assert f.update(sample(8.5), 10.0).reason == Reason.STALE             # 1.5 s old > 1.0
    assert f.update(sample(10.5), 10.1).reason == Reason.FUTURE           # 0.4 s ahead > 0.25
    assert f.update(sample(10.0), 10.1).reason == Reason.DUPLICATE
    assert f.update(sample(10.1), 10.15).accepted
    assert f.update(sample(10.05), 10.2).reason == Reason.OUT_OF_ORDER
    h = f.health()
    assert h["rejected"]["stale"] == h["rejected"]["future stamp"] == 1
    assert h["rejected"]["duplicate"] == h["rejected"]["out-of-order"] == 1
    assert h["accepted"] == 2 and h["last_stamp"] == 10.1


def test_small_future_stamp_within_tolerance_is_accepted():
    f = NavigationFilter()
    f.update(sample(0.0), 0.0)
    assert f.update(sample(0.2), 0.05).accepted          # 0.15 s ahead (vehicle clock offset)


def test_single_outlier_rejected_without_reinit():
    f = NavigationFilter()
    feed(f, track(0.0, 5.0))
    spike = sample(5.05, 50.0, 5.05, yaw=math.pi / 2, u=1.0)
    v = f.update(spike, 5.05)
    assert not v.accepted and v.reason == Reason.OUTLIER and v.d2 > 1e3
    verdicts = feed(f, track(5.1, 7.0, n0=0.0, e0=5.1))
    assert all(x.accepted and x.reason == Reason.ACCEPTED for x in verdicts)
    assert f.health()["reinit_jump"] == 0
    assert f.estimate(7.0).east == pytest.approx(7.0, abs=0.05)


def test_persistent_50m_jump_is_reaccepted_after_n_consistent_outliers():
    s = replace(load_bridge().navigation, reinit_after=5)
    f = NavigationFilter(s)
    feed(f, track(0.0, 5.0))
    jumped = track(5.05, 7.0, n0=50.0, e0=5.05)          # a navigation reset: +50 m North, stays
    verdicts = feed(f, jumped)
    assert [v.reason for v in verdicts[:4]] == [Reason.OUTLIER] * 4
    assert verdicts[4].accepted and verdicts[4].reason == Reason.REINIT_JUMP
    assert all(v.reason == Reason.ACCEPTED for v in verdicts[5:])
    est = f.estimate(7.0)
    assert est.north == pytest.approx(50.0, abs=0.05) and est.east == pytest.approx(7.0, abs=0.05)
    assert est.healthy
    assert f.health()["reinit_jump"] == 1


def test_inconsistent_outliers_do_not_reinitialise():
    f = NavigationFilter()
    feed(f, track(0.0, 5.0))
    rng = np.random.default_rng(7)
    for k in range(10):                                   # wild, mutually inconsistent spikes
        t = 5.05 + 0.05 * k
        v = f.update(sample(t, *rng.uniform(30, 100, 2), yaw=math.pi / 2, u=1.0), t)
        assert v.reason == Reason.OUTLIER
    assert f.health()["reinit_jump"] == 0


def test_reinit_after_long_gap():
    f = NavigationFilter()
    feed(f, track(0.0, 1.0))
    v = f.update(sample(20.0, 100.0, 100.0), 20.0)        # 19 s later, far away
    assert v.accepted and v.reason == Reason.REINIT_GAP


# ------------------------------------------------------------------ timing

def test_delayed_sample_fused_at_its_stamp_and_predicted_to_control_time():
    f = NavigationFilter()
    delay = 0.3                                           # WiFi delay: arrives 0.3 s after its stamp
    feed(f, track(0.0, 10.0), delay=delay)                # 1 m/s East
    assert f.last_stamp == pytest.approx(10.0)            # the filter sits at header.stamp ...
    now = 10.0 + delay
    est = f.estimate(now)                                 # ... and predicts to the control instant
    assert est.east == pytest.approx(10.0 + delay, abs=0.01)
    assert est.north == pytest.approx(0.0, abs=0.01)
    assert est.velocity_ned == pytest.approx((0.0, 1.0, 0.0), abs=0.01)
    assert est.age == pytest.approx(delay)
    assert est.healthy
    # uncertainty grows with the prediction horizon
    assert f.estimate(now + 0.5).covariance[0] > est.covariance[0]


def test_estimate_does_not_modify_the_filter():
    f1, f2 = NavigationFilter(), NavigationFilter()
    samples = track(0.0, 3.0, noise=0.1)
    for s in samples:
        f1.update(s, s.stamp + 0.1)
        f1.estimate(s.stamp + 0.7)
        f2.update(s, s.stamp + 0.1)
    assert f1.estimate(3.2) == f2.estimate(3.2)


def test_stale_estimate_unhealthy():
    f = NavigationFilter()
    feed(f, track(0.0, 1.0))
    assert f.estimate(1.5).healthy
    est = f.estimate(2.5)
    assert not est.healthy and est.status.startswith("stale")


def test_smoothing_reduces_position_noise():
    f = NavigationFilter()
    samples = track(0.0, 30.0, noise=0.1, seed=11)
    err_raw, err_f = [], []
    for s in samples:
        f.update(s, s.stamp)
        if s.stamp > 5.0:
            est = f.estimate(s.stamp)
            err_raw.append(s.north)
            err_f.append(est.north)
    assert np.std(err_f) < 0.6 * np.std(err_raw)


# ------------------------------------------------------------------ yaw wrap

def test_yaw_wrap_across_pi_gives_small_innovation():
    f = NavigationFilter()
    r = 0.2
    last = None
    for k in range(60):                                   # yaw 3.0 -> 3.0 + 0.6 (through +pi)
        t = 0.05 * k
        yaw = math.remainder(3.0 + r * t, 2 * math.pi)
        v = f.update(sample(t, yaw=yaw, r=r), t)
        assert v.accepted, (k, v)
        last = f.health()["innovation"]["last_yaw"]
        if k:
            assert abs(last) < 0.05
    est = f.estimate(3.0)
    assert -math.pi <= est.yaw < math.pi
    assert math.remainder(est.yaw - (3.0 + r * 3.0), 2 * math.pi) == pytest.approx(0.0, abs=0.01)
    assert last is not None


# ------------------------------------------------------------------ frozen stream

def test_frozen_stream_flagged_then_recovers():
    s = replace(load_bridge().navigation, frozen_after=1.0)
    f = NavigationFilter(s)
    frozen = [sample(0.05 * k, 5.0, 5.0, yaw=0.3) for k in range(60)]   # same content, 3 s
    verdicts = feed(f, frozen)
    reasons = [v.reason for v in verdicts]
    assert Reason.FROZEN in reasons
    first = reasons.index(Reason.FROZEN)
    assert 0.05 * first == pytest.approx(1.05, abs=0.06)   # after frozen_after
    assert all(r == Reason.FROZEN for r in reasons[first:])
    est = f.estimate(3.0)
    assert not est.healthy and est.status == "frozen stream"
    v = f.update(sample(3.05, 5.0, 5.01, yaw=0.3), 3.05)   # content changes again
    assert v.accepted and f.estimate(3.05).healthy


def test_frozen_check_can_be_disabled():
    f = NavigationFilter(replace(load_bridge().navigation, frozen_after=None))
    assert all(v.accepted for v in feed(f, [sample(0.05 * k) for k in range(100)]))


# ------------------------------------------------------------------ noise

def test_reported_variance_used_and_nan_variance_ignored():
    f = NavigationFilter()
    f.update(sample(0.0, position_variance=(4.0, 4.0, 1.0)), 0.0)
    assert f.covariance[0, 0] == pytest.approx(4.0)        # reported 4 m^2 > floor 0.01
    g = NavigationFilter()
    g.update(sample(0.0, position_variance=(1e-9, math.nan, 0.0)), 0.0)
    assert g.covariance[0, 0] == pytest.approx(0.01) and g.covariance[1, 1] == pytest.approx(0.01)
    assert g.health()["variance_ignored"] == 1


def test_health_counts_every_reason():
    f = NavigationFilter()
    h = f.health()
    assert set(h["rejected"]) == {"non-finite", "implausible value", "invalid (lat=lon=0)", "stale", "duplicate",
                                  "out-of-order", "future stamp", "outlier", "frozen stream"}
    f.update(sample(0.0), 0.0)
    f.reset()
    assert not f.initialised and f.health()["accepted"] == 0


def test_variance_change_between_samples_is_used():
    """R follows the reported variances sample by sample (the filter remembers the last
    variance tuples by identity only as a shortcut)."""
    f = NavigationFilter()
    f.update(sample(0.0, position_variance=(0.01, 0.01, 0.0025)), 0.0)
    f.update(sample(0.05, position_variance=(0.01, 0.01, 0.0025)), 0.05)
    f.update(sample(0.10, position_variance=(25.0, 25.0, 0.0025)), 0.10)   # a poor fix
    assert f._rl[0] == 25.0
    inf_var = (math.inf, 0.01, 0.0025)
    g = NavigationFilter()
    for k in range(3):
        g.update(sample(0.05 * k, position_variance=inf_var), 0.05 * k)     # the same tuple object
    assert g.health()["variance_ignored"] == 3
