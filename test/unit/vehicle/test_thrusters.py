"""Thrust configuration (Eq. 5-6), allocation with saturation, force <-> setpoint curves."""
import math

import numpy as np
import pytest

from g500_onshore.params import ParameterError, load_vehicle
from g500_onshore.vehicle.thrusters import Allocation, ThrusterModel

# SPEC section 4 numbers, written out independently of config/vehicle.yaml.
POS_C = [0.0473235, 0.063145, -0.00256629, 5.2432528e-5, -5.0454768e-7, 1.842152e-9]
NEG_C = [0.04997604, 0.05975017, -0.0022952, 4.39588388e-5, -3.9543457e-7, 1.34487e-9]
F_POS, F_NEG = 95.122, 104.659
L = 0.2432


@pytest.fixture(scope="module")
def tm():
    return ThrusterModel(load_vehicle().thrusters)


def poly(c, a):
    return sum(ci * a ** i for i, ci in enumerate(c))


def test_configuration_matrix_default_is_cola2(tm):
    """SPEC 12: COLA2's Girona500 matrix (yaw row -l_y1, +l_y2) in COLA2's order is the default."""
    expected = np.array([[-1, -1, 0, 0, 0], [0, 0, 0, 0, 1], [0, 0, -1, -1, 0], [-L, L, 0, 0, 0]], float)
    assert np.array_equal(tm.T, expected)
    assert load_vehicle().thrusters.configuration == "cola2"
    assert tm.T.shape == (4, 5)
    assert tm.max_positive == F_POS and tm.max_negative == F_NEG
    assert tm.names == ("surge_port", "surge_starboard", "heave_bow", "heave_stern", "sway")


def test_article_eq6_matrix_is_a_named_configuration():
    expected = np.array([[-1, -1, 0, 0, 0], [0, 0, 0, 0, 1], [0, 0, -1, -1, 0], [L, -L, 0, 0, 0]], float)
    th = load_vehicle().thrusters.with_configuration("article")
    assert th.configuration == "article"
    assert np.array_equal(ThrusterModel(th).T, expected)
    assert np.array_equal(ThrusterModel(load_vehicle(overrides={"thrusters.configuration": "article"})
                                        .thrusters).T, expected)


def test_cola2_matrix_agrees_with_the_physics_of_its_column_names(tm):
    """A thruster at lateral position y pushing along x gives N = -y X: the port thruster
    (y = -l_y1) pushing astern (force +1 N -> X = -1) turns the bow to port (N < 0)."""
    y = {"surge_port": -L, "surge_starboard": +L}
    for j, name in enumerate(tm.names[:2]):
        assert tm.T[3, j] == pytest.approx(-y[name] * tm.T[0, j])


def test_unknown_configuration_names_the_key():
    with pytest.raises(ParameterError, match="vehicle.thrusters.configuration"):
        load_vehicle(overrides={"thrusters.configuration": "upside_down"})
    with pytest.raises(ParameterError, match="plant.thrust_matrix"):
        load_vehicle().thrusters.with_configuration("nope", "plant.thrust_matrix")


def test_force_to_setpoint_is_cola2_polynomial(tm):
    for f in (0.5, 10.0, 50.0, 90.0):
        assert tm.force_to_setpoint(f) == pytest.approx(poly(POS_C, f), rel=1e-12)
        assert tm.force_to_setpoint(-f) == pytest.approx(-poly(NEG_C, f), rel=1e-12)
    s = tm.force_to_setpoint([0.0, F_POS, -F_NEG, 500.0, -500.0])
    assert s.tolist() == [0.0, 1.0, -1.0, 1.0, -1.0]


def test_zero_and_limits_both_ways(tm):
    assert tm.setpoint_to_force([0.0, 1.0, -1.0, 3.0, -3.0]).tolist() == [0.0, F_POS, -F_NEG, F_POS, -F_NEG]
    # The polynomial's constant term is a dead band: tiny setpoints give no thrust.
    assert tm.setpoint_to_force([0.02, -0.04]).tolist() == [0.0, 0.0]
    assert tm.setpoint_to_force(0.06) > 0.0


def test_round_trip_over_whole_range(tm):
    f = np.linspace(-F_NEG, F_POS, 200001)
    back = tm.setpoint_to_force(tm.force_to_setpoint(f))
    assert np.max(np.abs(back - f)) < 0.1
    assert np.max(np.abs(back - f)) < 0.01        # in fact much better than the bar


def test_inverse_is_monotonic_and_consistent(tm):
    s = np.linspace(-1.0, 1.0, 100001)
    f = tm.setpoint_to_force(s)
    assert np.all(np.diff(f) >= 0.0)
    live = np.abs(s) > 0.06
    # within 2e-5 (the table is pinned to (1, max) where the polynomial gives 1.000014)
    assert tm.force_to_setpoint(f[live]) == pytest.approx(s[live], abs=2e-5)
    # The scalar path agrees with the vectorised one.
    assert [tm._s2f(x) for x in s[::97]] == pytest.approx(f[::97].tolist(), abs=1e-12)


def test_sign_convention(tm):
    """Positive surge/heave wrench -> negative setpoints on surge/heave thrusters (T's -1)."""
    a = tm.allocate([50.0, 0.0, 40.0, 0.0])
    assert np.all(a.setpoints[:4] < 0.0)
    assert a.setpoints[4] == 0.0
    assert tm.allocate([0.0, 20.0, 0.0, 0.0]).setpoints[4] > 0.0


def test_allocation_reproduces_wrench_when_feasible(tm):
    rng = np.random.default_rng(7)
    for _ in range(200):
        w = rng.uniform([-80, -40, -80, -15], [80, 40, 80, 15])
        a = tm.allocate(w)
        assert isinstance(a, Allocation)
        assert not a.saturated and a.scale == 1.0
        assert tm.T @ a.forces == pytest.approx(w, abs=1e-9)
        assert a.wrench_achieved == pytest.approx(w, abs=1e-9)
        # Minimum-norm solution.
        assert a.forces == pytest.approx(np.linalg.lstsq(tm.T, w, rcond=None)[0], abs=1e-9)
        # The setpoints produce the wrench back within 0.1 N / N m per DOF.
        assert tm.wrench_from_setpoints(a.setpoints) == pytest.approx(w, abs=0.1)


def test_idle_thrusters_get_exact_zero(tm):
    assert tm.allocate([0, 0, 0, 0]).setpoints.tolist() == [0.0] * 5
    a = tm.allocate([100.0, 0, 0, 0])
    assert a.setpoints[2:].tolist() == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("w", [[400, 0, 0, 0], [-300, 50, 0, 0], [150, 50, 100, 30],
                               [0, 0, -500, 0], [100, 0, 0, 60], [0, 200, 0, 0]])
def test_saturation_keeps_direction(tm, w):
    a = tm.allocate(w)
    assert a.saturated and 0.0 < a.scale < 1.0
    assert a.wrench_achieved == pytest.approx(a.scale * np.asarray(w, float), abs=1e-9)
    assert np.all(a.forces <= F_POS + 1e-12) and np.all(a.forces >= -F_NEG - 1e-12)
    # The scale is the largest that fits: some thruster sits at its limit.
    at_limit = np.isclose(a.forces, F_POS) | np.isclose(a.forces, -F_NEG)
    assert at_limit.any()
    assert np.max(np.abs(a.setpoints)) == 1.0


def test_priority_mode_keeps_heave_and_yaw(tm):
    w = np.array([250.0, 50.0, 100.0, 30.0])
    a = tm.allocate(w, saturation="priority")
    assert a.saturated and a.mode == "priority" and a.priority_scale == 1.0
    assert a.wrench_achieved[2:] == pytest.approx(w[2:], abs=1e-9)
    assert a.wrench_achieved[:2] == pytest.approx(a.scale * w[:2], abs=1e-9)
    assert 0.0 < a.scale < 1.0
    # Versus the default, the heading / depth part is larger.
    b = tm.allocate(w)
    assert b.wrench_achieved[3] < a.wrench_achieved[3]
    # If heave alone is infeasible, it is scaled and surge/sway get nothing.
    c = ThrusterModel(load_vehicle().thrusters, saturation="priority").allocate([100, 10, -400, 0])
    assert c.scale == 0.0 and 0 < c.priority_scale < 1
    assert c.wrench_achieved == pytest.approx([0, 0, -400 * c.priority_scale, 0], abs=1e-9)


@pytest.mark.parametrize("w", [[math.nan, 0, 0, 0], [0, math.inf, 0, 0], [1, 2, 3], [[1, 2, 3, 4]], "abcd"])
def test_bad_wrench_raises(tm, w):
    with pytest.raises(ValueError, match="wrench"):
        tm.allocate(w)


def test_bad_setpoints_and_forces_raise(tm):
    with pytest.raises(ValueError, match="setpoints"):
        tm.wrench_from_setpoints([0, 0, math.nan, 0, 0])
    with pytest.raises(ValueError, match="setpoints"):
        tm.wrench_from_setpoints([0, 0, 0, 0])
    with pytest.raises(ValueError, match="setpoints"):
        tm.wrench_tuple_from_setpoints([0, 0, math.nan, 0, 0])
    with pytest.raises(ValueError, match="setpoints"):
        tm.wrench_tuple_from_setpoints([0, 0, math.inf, 0, 0])
    with pytest.raises(ValueError, match="setpoints"):
        tm.setpoint_to_force([math.nan])
    with pytest.raises(ValueError, match="forces"):
        tm.force_to_setpoint([1.0, math.nan])
    with pytest.raises(ValueError, match="saturation"):
        tm.allocate([0, 0, 0, 0], saturation="clip")
    with pytest.raises(ParameterError, match="saturation"):
        ThrusterModel(load_vehicle().thrusters, saturation="clip")


def test_tuple_path_matches(tm):
    sp = [0.3, -0.45, 0.2, -0.9, 1.0]
    assert tm.wrench_tuple_from_setpoints(sp) == pytest.approx(tm.wrench_from_setpoints(sp).tolist())
    assert tm.wrench_from_setpoints([2, -2, 0, 0, 0]) == pytest.approx(tm.wrench_from_setpoints([1, -1, 0, 0, 0]))


def test_rank_deficient_matrix_rejected():
    th = load_vehicle().thrusters
    from dataclasses import replace
    bad = replace(th, matrix=((-1.0, -1.0, 0, 0, 0), (0, 0, 0, 0, 0), (0, 0, -1, -1, 0), (L, -L, 0, 0, 0)))
    with pytest.raises(ParameterError, match="configuration_matrix"):
        ThrusterModel(bad)


def test_fast_allocation_path_equals_allocate() -> None:
    """allocate_setpoints (the control cycle's path) gives exactly allocate's setpoints."""
    from g500_onshore.params import load_vehicle
    from g500_onshore.vehicle.thrusters import ThrusterModel

    rng = np.random.default_rng(3)
    for mode in ("scale", "priority"):
        tm = ThrusterModel(load_vehicle().thrusters, saturation=mode)
        for w in rng.normal(0.0, [150.0, 80.0, 150.0, 40.0], size=(200, 4)):
            a = tm.allocate(w)
            sp, sat = tm.allocate_setpoints(tuple(w))
            assert sp == tuple(a.setpoints.tolist()) and sat == a.saturated
    with pytest.raises(ValueError):
        tm.allocate_setpoints((float("nan"), 0.0, 0.0, 0.0))


def test_fast_paths_equal_the_scalar_definitions(tm):
    """wrench_tuple_unchecked is T @ [_s2f(s)] and allocate_setpoints' setpoints are
    [_f2s(f)] of allocate's forces, bit for bit, saturated or not."""
    rng = np.random.default_rng(9)
    pm = ThrusterModel(load_vehicle().thrusters, saturation="priority")
    for _ in range(300):
        sp = tuple(rng.uniform(-1.2, 1.2, 5).tolist()) if _ % 3 else tuple(rng.choice([-1.0, 0.0, 1.0], 5).tolist())
        f = [tm._s2f(max(-1.0, min(1.0, s))) for s in sp]
        expected = tuple(sum(t * fi for t, fi in zip(row, f)) for row in tm._T_rows)
        assert tm.wrench_tuple_unchecked(tuple(max(-1.0, min(1.0, s)) for s in sp)) == expected
        assert tm.wrench_tuple_from_setpoints(sp) == expected
        w = tuple(rng.normal(0.0, 200.0, 4).tolist())
        for model in (tm, pm):
            al = model.allocate(np.array(w))
            sp2, sat = model.allocate_setpoints(w)
            assert sp2 == tuple(model._f2s(x) for x in al.forces.tolist()) and sat == al.saturated


def test_headroom_is_where_the_allocation_starts_to_saturate(tm):
    rng = np.random.default_rng(5)
    for _ in range(400):
        base = rng.uniform([-150, -60, -80, -20], [150, 60, 80, 20])
        d = rng.normal(size=4)
        d /= np.linalg.norm(d)
        if tm.allocate(base).saturated:
            continue                    # the room is counted from a wrench that fits
        t = tm.headroom(base.tolist(), d.tolist())
        assert t > 0.0
        assert not tm.allocate(base + t * (1 - 1e-6) * d).saturated
        assert tm.allocate(base + t * (1 + 1e-6) * d).saturated


def test_headroom_of_pure_surge_is_both_surge_thrusters(tm):
    # no other demand: X alone is shared by the two surge thrusters (Eq. 6)
    both = sorted((tm.headroom((0, 0, 0, 0), (1, 0, 0, 0)), tm.headroom((0, 0, 0, 0), (-1, 0, 0, 0))))
    assert both == pytest.approx(sorted((2 * tm.max_positive, 2 * tm.max_negative)))
    # a yaw moment takes its share of the same thrusters first
    assert tm.headroom((0, 0, 0, 20.0), (1, 0, 0, 0)) < tm.headroom((0, 0, 0, 0), (1, 0, 0, 0))
    # a direction no thruster feels leaves unlimited room
    assert tm.headroom((0, 0, 0, 0), (0, 0, 0, 0)) == math.inf
