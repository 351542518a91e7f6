"""The fast navigation EKF against its oracles (``reference.py``: filterpy's KalmanFilter and
ExtendedKalmanFilter, a dense numpy form) and against the readable maths of ``model.py``."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from reference import REFERENCES, reference_filter

from g500_onshore.gnc.navigation import NavigationFilter
from g500_onshore.gnc.navigation.filter import spd6_inv
from g500_onshore.gnc.navigation.model import fill_jacobian, propagate
from g500_onshore.records import NavSample

LAT, LON = 41.98, 3.21


def sample(t, n=0.0, e=0.0, d=4.0, yaw=0.0, u=0.0, v=0.0, w=0.0, r=0.0, **kw):
    kw.setdefault("latitude", LAT)
    kw.setdefault("longitude", LON)
    return NavSample(stamp=t, north=n, east=e, depth=d, yaw=yaw, u=u, v=v, w=w, r=r, **kw)


def test_jacobian_matches_finite_differences():
    x = [1.0, 2.0, 3.0, 0.7, 0.8, -0.3, 0.1, 0.2]
    dt = 0.3
    F = np.eye(8)
    fill_jacobian(F, x, dt)
    num = np.zeros((8, 8))
    for j in range(8):
        h = 1e-6
        xp, xm = list(x), list(x)
        xp[j] += h
        xm[j] -= h
        num[:, j] = (np.array(propagate(xp, dt)[0]) - np.array(propagate(xm, dt)[0])) / (2 * h)
    assert np.allclose(F, num, atol=1e-7)


@pytest.mark.parametrize("reference", REFERENCES)
def test_references_agree(reference):
    ref, other = NavigationFilter(), reference_filter(reference)
    rng = np.random.default_rng(5)
    for k in range(200):
        t = 0.05 * k
        s = sample(t, t * 0.4 + rng.normal(0, 0.1), 0.1 * t + rng.normal(0, 0.1), yaw=math.remainder(3.0 + 0.1 * t, 2 * math.pi),
                   u=0.4, r=0.1)
        assert ref.update(s, t + 0.1).reason == other.update(s, t + 0.1).reason
    a, b = ref.estimate(10.2), other.estimate(10.2)
    assert np.allclose(a[1:9], b[1:9], atol=1e-9)
    assert np.allclose(a.covariance, b.covariance, rtol=1e-7, atol=1e-12)


# --------------------------------------------------------------------------- the fast filter against the references

def harsh_stream(duration=60.0, seed=11):
    """Navigation as the shore receives it in the harsh scenario: the harsh sensor noise on a
    turning lawnmower-like track, through the harsh WiFi link (delay, jitter, 5 % loss).
    Returns (sample, arrival time) pairs in arrival order."""
    from g500_onshore.params import load_scenario
    from g500_onshore.vehicle.link import LinkModel
    from g500_onshore.vehicle.sensors import NavigationSensor

    sc = load_scenario("harsh")
    sensor = NavigationSensor(sc.navigation_noise, seed=seed)
    link = LinkModel(sc.link, seed=seed + 1)
    out = []
    x = [0.0, 0.0, 4.0, 2.5, 0.5, 0.05, 0.0, 0.0]
    dt = 0.05
    for k in range(int(duration / dt)):
        t = k * dt
        x[7] = 0.15 * math.sin(0.1 * t)       # a turn now and then, crossing +-pi
        x[3] += x[7] * dt
        c, s = math.cos(x[3]), math.sin(x[3])
        x[0] += (x[4] * c - x[5] * s) * dt
        x[1] += (x[4] * s + x[5] * c) * dt
        link.send(t, sensor.measure(t, x))
        out.extend((smp, t) for smp in link.receive(t))
    return out


@pytest.mark.parametrize("reference", ["ekf", "dense"])
def test_fast_filter_matches_full_ekf_on_harsh_stream(reference):
    """The fast filter (structure-exploiting, not filterpy) is the full EKF: on the
    harsh-scenario stream its verdicts equal, and its estimates and covariances agree with,
    filterpy's ExtendedKalmanFilter and the dense numpy implementation, at every cycle."""
    stream = harsh_stream()
    assert len(stream) > 1000
    d, ref = NavigationFilter(), reference_filter(reference)
    worst = 0.0
    for k, (smp, now) in enumerate(stream):
        va, vb = d.update(smp, now), ref.update(smp, now)
        assert va.reason == vb.reason
        assert va.d2 == pytest.approx(vb.d2, rel=1e-9, abs=1e-12, nan_ok=True)
        if k % 2 == 0:
            a, b = d.estimate(now + 0.02), ref.estimate(now + 0.02)
            worst = max(worst, float(np.max(np.abs(np.subtract(a[1:9], b[1:9])))))
            assert np.allclose(a.covariance, b.covariance, rtol=1e-8, atol=1e-15)
            assert a.healthy == b.healthy and a.status == b.status
    assert worst < 1e-9
    assert np.allclose(d.covariance, ref.covariance, rtol=1e-8, atol=1e-15)
    assert d.health()["accepted"] == ref.health()["accepted"]


def test_covariance_is_block_diagonal_and_symmetric():
    f = NavigationFilter()
    for smp, now in harsh_stream(10.0):
        f.update(smp, now)
    P = f.covariance
    assert np.array_equal(P, P.T)
    a = [0, 1, 3, 4, 5, 7]
    b = [2, 6]
    assert not P[np.ix_(a, b)].any()            # [N, E, psi, u, v, r] vs [D, w]: exactly zero
    assert np.all(np.linalg.eigvalsh(P) > 0.0)


def test_estimate_covariance_is_diagonal_of_F_P_Ft_plus_Q():
    f = NavigationFilter()
    for smp, now in harsh_stream(10.0):
        f.update(smp, now)
    for dt in (0.13, -0.04):                 # forwards and (a stamp ahead of the clock) backwards
        est = f.estimate(f.last_stamp + dt)
        F, Q = np.eye(8), np.zeros((8, 8))
        fill_jacobian(F, list(f.state), dt)
        f._qn.fill(Q, f.state[3], abs(dt))
        expected = np.diag(F @ f.covariance @ F.T + Q)
        # Q's position/velocity cross terms do not reach the diagonal; its diagonal is |dt|'s
        assert np.allclose(est.covariance, expected, rtol=1e-12, atol=1e-18)


def test_spd6_inverse():
    rng = np.random.default_rng(2)
    iu = np.triu_indices(6)
    for _ in range(20):
        A = rng.normal(size=(6, 6))
        S = A @ A.T + 0.05 * np.eye(6)
        inv = spd6_inv(tuple(S[iu].tolist()))
        assert np.allclose(inv, np.linalg.inv(S)[iu], rtol=1e-9, atol=1e-12)
    S = np.eye(6)
    S[4, 4] = -1.0
    assert spd6_inv(tuple(S[iu].tolist())) is None          # not positive definite
    S[4, 4] = math.nan
    assert spd6_inv(tuple(S[iu].tolist())) is None


def test_numpy_scalars_in_samples_give_the_same_estimates():
    a, b = NavigationFilter(), NavigationFilter()
    for smp, now in harsh_stream(5.0):
        a.update(smp, now)
        npsmp = replace(smp, north=np.float64(smp.north), yaw=np.float64(smp.yaw), u=np.float64(smp.u))
        b.update(npsmp, now)
    assert np.allclose(a.estimate(5.1)[1:9], b.estimate(5.1)[1:9], rtol=0, atol=1e-12)
