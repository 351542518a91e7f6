"""The compiled kernels (sim/kernels.py, issue 23) against the readable functions they
replace: random inputs (equal to 1e-12; in practice bit for bit) and whole missions (the
same figures)."""
from __future__ import annotations

import math
import random
from dataclasses import replace

import pytest

pytest.importorskip("numba")

from g500_onshore.gnc.navigation import NavigationFilter                      # noqa: E402
from g500_onshore.gnc.prediction import LoopPredictor, PredictorSettings      # noqa: E402
from g500_onshore.params import (PlantParams, load_bridge, load_mission, load_scenario,  # noqa: E402
                                 load_vehicle)
from g500_onshore.records import NavSample                                     # noqa: E402
from g500_onshore.sim import kernels                                           # noqa: E402
from g500_onshore.sim.loop import MissionLoop                                  # noqa: E402
from g500_onshore.vehicle.model import Girona500Model                          # noqa: E402

VEH = load_vehicle()
K = kernels.load()


def _close(a, b) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x == pytest.approx(y, abs=1e-12, rel=1e-12)


def test_rk4_step_equals_the_readable_step() -> None:
    rng = random.Random(1)
    for _ in range(300):
        cur = (rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.1, 0.1))
        model = Girona500Model(VEH, cur, surface=rng.random() < 0.7)
        fast = kernels._FastStep(K.rk4_step, model)
        x = (rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-0.05, 10.0), rng.uniform(-4, 4),
             rng.uniform(-1.5, 1.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5))
        tau = tuple(rng.uniform(-300, 300) for _ in range(4))
        dt = rng.choice((0.05, 0.025, rng.uniform(1e-3, 0.2)))
        _close(fast(x, tau, dt), model.step_tuple(x, tau, dt))
    model = Girona500Model(VEH)
    fast = kernels._FastStep(K.rk4_step, model)
    model.current_ned = (0.3, -0.2, 0.0)              # a current set after install is the one used
    x = (1.0, 2.0, 3.0, 0.4, 0.5, 0.1, 0.0, 0.02)
    assert fast(x, (50.0, 0.0, 0.0, 1.0), 0.05) == model.step_tuple(x, (50.0, 0.0, 0.0, 1.0), 0.05)
    with pytest.raises(ValueError, match="non-finite"):
        fast((0.0,) * 7 + (math.nan,), (0.0,) * 4, 0.05)
    with pytest.raises(ValueError, match="dt"):
        fast((0.0,) * 8, (0.0,) * 4, 0.0)
    assert fast((0, 0, 1, 0, 0, 0, 0, 0), (0, 0, 0, 0), 0.05) == model.step_tuple((0.0, 0.0, 1.0) + (0.0,) * 5,
                                                                                  (0.0,) * 4, 0.05)


def test_rollout_and_history_equal_the_readable_predictor() -> None:
    rng = random.Random(2)
    for trial in range(20):
        st = PredictorSettings(transit=rng.uniform(0, 0.5), lag=rng.uniform(0, 0.3), step=rng.choice((0.1, 0.05)),
                               observer_time_constant=rng.uniform(0.5, 3.0), max_horizon=rng.uniform(0.5, 2.0))
        slow, quick = LoopPredictor(VEH, st), LoopPredictor(VEH, st)
        kernels._FastPredictor(K, quick)
        t = 0.0
        for k in range(150):                # beyond the 64 entries where record trims the front
            w = tuple(rng.uniform(-150, 150) for _ in range(4))
            slow.record(t, w)
            quick.record(t, w)
            if trial % 5 == 0 and k == 100:
                slow.reset()
                quick.reset()
            x = (rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(0, 8), rng.uniform(-3, 3),
                 rng.uniform(-1, 1), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3))
            if k % 2 == 0:
                slow.on_fix(t - 0.1, x)
                quick.on_fix(t - 0.1, x)
                assert quick.disturbance == slow.disturbance
            t0 = t - rng.uniform(0.0, 0.4)
            t1 = t + rng.uniform(-0.1, 2.5)
            _close(quick.rollout(t0, x, t1), slow.rollout(t0, x, t1))
            p, q = slow.predict(t), quick.predict(t)
            assert p == q
            t += 0.1
        assert quick._t == slow._t and quick._w == slow._w


def _sample(rng: random.Random, t: float, x: list[float], spike: bool) -> NavSample:
    n, e, d, psi, u, v, w, r = x
    if spike:
        which = rng.randrange(3)
        if which == 0:
            n += rng.uniform(3, 30)
        elif which == 1:
            psi += rng.uniform(0.5, 2.5)
        else:
            u += rng.uniform(0.5, 2.0)
    return NavSample(t, n, e, d, (psi + math.pi) % (2 * math.pi) - math.pi, u, v, w, r, 10.0, 41.0, 2.0,
                     41.0, 2.0, 0.0, 0.0, (0.04, 0.04, 0.01), (0.0, 0.0, 3e-4), "base_link")


def test_fuse_equals_the_readable_filter_on_a_stream_with_outliers_and_jumps() -> None:
    rng = random.Random(3)
    settings = load_bridge().navigation
    slow, quick = NavigationFilter(settings), NavigationFilter(settings)
    quick._fuse = kernels._FastFuse(K, quick)
    x = [0.0, 0.0, 2.0, 3.0, 0.5, 0.0, 0.0, 0.05]
    t = 0.0
    reasons = set()
    for k in range(3000):
        t += 0.05
        x[0] += 0.05 * x[4] * math.cos(x[3])
        x[1] += 0.05 * x[4] * math.sin(x[3])
        x[3] += 0.05 * x[7]
        noisy = [v + rng.gauss(0.0, s) for v, s in zip(x, (0.1, 0.1, 0.02, 0.01, 0.02, 0.02, 0.01, 0.005))]
        if 1500 <= k < 1510:
            noisy[0] += 40.0            # a persistent jump: outliers, then re-initialised
        smp = _sample(rng, t, noisy, rng.random() < 0.03)
        a, b = slow.update(smp, t + 0.1), quick.update(smp, t + 0.1)
        assert a == b or (math.isnan(a.d2) and math.isnan(b.d2) and a[:2] == b[:2])
        reasons.add(a.reason)
        assert quick._xl == slow._xl and quick._pa == slow._pa and quick._pb == slow._pb
        assert quick.estimate(t + 0.15) == slow.estimate(t + 0.15)
    assert quick.health() == slow.health()
    assert {"accepted", "outlier", "re-initialised (persistent jump)"} <= reasons


def test_fuse_reinitialises_when_S_is_not_positive_definite_as_the_readable_filter() -> None:
    settings = load_bridge().navigation
    filters = []
    for fast in (False, True):
        f = NavigationFilter(settings)
        if fast:
            f._fuse = kernels._FastFuse(K, f)
        rng = random.Random(4)
        f.update(_sample(rng, 0.0, [0.0, 0.0, 2.0, 0.1, 0.5, 0.0, 0.0, 0.0], False), 0.0)
        pa = list(f._pa)
        pa[11] = -10.0                  # the yaw variance made negative: S of block A not PD
        f._pa = tuple(pa)
        v = f.update(_sample(rng, 0.05, [0.025, 0.0, 2.0, 0.1, 0.5, 0.0, 0.0, 0.0], False), 0.05)
        assert v.reason == "re-initialised (numerical)"
        filters.append(f)
    slow, quick = filters
    assert quick._xl == slow._xl and quick._pa == slow._pa and quick.health() == slow.health()


@pytest.mark.parametrize("plant", [None, PlantParams(coefficients="previous", thruster_time_constant=0.2,
                                                     thrust_scale=0.85)])
def test_whole_mission_gives_the_same_figures(plant) -> None:
    sc = load_scenario("harsh")
    if plant is not None:
        sc = replace(sc, plant=plant, current_speed=0.4, current_direction_deg=120.0,
                     link=replace(sc.link, delay=0.3, loss=0.3))
    mission = load_mission()
    got = []
    for fast in (False, True):
        loop = MissionLoop(mission, sc, kernels=fast, keep_series=True).run(until=60.0)
        s = loop.summary()
        for k in ("wall_time", "real_time_factor"):
            s.pop(k)
        got.append((s, loop.series, loop.x))
    assert got[0] == got[1]
