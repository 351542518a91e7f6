"""Identification runs flown by the simulator (trials/ident/runs.py)."""
from __future__ import annotations


import numpy as np
import pytest

from g500_onshore.params import NavigationNoise, ParameterError, load_vehicle
from g500_onshore.trials import ident as R
from g500_onshore.vehicle.thrusters import ThrusterModel

@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


def test_runs_cover_the_article_levels_and_directions(vehicle):
    runs = {r.name: r for r in R.ident_runs(vehicle)}
    assert set(runs) == {"ident_surge", "ident_sway", "ident_heave", "ident_zigzag"}
    sway = {s.setpoints[4] for s in runs["ident_sway"].segments}
    assert {0.25, 0.5, 0.75, 1.0, -0.25, -0.5, -0.75, -1.0} <= sway          # right and left
    heave = {s.setpoints[2] for s in runs["ident_heave"].segments}
    assert {-0.75, -1.0, 0.75, 1.0} <= heave                                   # down and up
    surge = {s.setpoints[0] for s in runs["ident_surge"].segments}
    assert {-0.25, -0.5, -0.75, -1.0} <= surge                                 # forward
    zig = [s.setpoints[:2] for s in runs["ident_zigzag"].segments if s.setpoints[0] != s.setpoints[1]]
    amps = {round(abs(a - b) / 2, 6) for a, b in zig}
    assert len(amps) >= 3                                                      # several amplitudes
    assert all(a + b == pytest.approx(-1.2) for a, b in zig)                   # constant forward part
    for r in runs.values():   # every segment a whole number of 10 Hz periods, zero-thrust coasts present
        assert all(abs(s.duration * 10 - round(s.duration * 10)) < 1e-9 for s in r.segments)
        assert any(s.label == "coast" for s in r.segments)


def test_hover_thrust_cancels_buoyancy(vehicle):
    tm = ThrusterModel(vehicle.thrusters)
    s3, s4 = R.hover_setpoints(vehicle, tm)
    tau = tm.wrench_from_setpoints([0, 0, s3, s4, 0])
    assert tau[2] == pytest.approx(vehicle.net_buoyancy, rel=1e-3)
    run = R.ident_runs(vehicle, hold=5, coast=3, levels=(1.0,))[0]
    flown = R.fly_run(run, vehicle, NavigationNoise(), seed=1)
    assert np.max(np.abs(flown.truth[:, 7])) < 0.01          # w stays ~0 in the surge run
    assert np.max(flown.truth[:, 5]) > 0.8                     # but the surge run does move forward


def test_rates_and_stamps(vehicle):
    run = R.ident_runs(vehicle, hold=4, coast=2, levels=(0.5,))[1]
    flown = R.fly_run(run, vehicle, R.REALISTIC_NOISE, seed=3)
    tn = np.array([s.stamp for s in flown.nav])
    tc = np.array([c.stamp for c in flown.commands])
    assert np.allclose(np.diff(tn), 0.05) and np.allclose(np.diff(tc), 0.1)
    assert len(flown.nav) == round(run.duration * 20) + 1
    # noise is realistic: DVL sigma ~0.015 m/s
    v_err = np.array([s.v for s in flown.nav]) - flown.truth[:, 6]
    assert 0.01 < np.std(v_err) < 0.02
    again = R.fly_run(run, vehicle, R.REALISTIC_NOISE, seed=3)
    assert [s.v for s in again.nav] == [s.v for s in flown.nav]   # seeded


def test_parse_noise(tmp_path):
    assert R.parse_noise("none") == NavigationNoise()
    assert R.parse_noise("realistic") == R.REALISTIC_NOISE
    f = tmp_path / "n.yaml"
    f.write_text("navigation_noise: {velocity: 0.02, yaw_deg: 1.0}\n")
    assert R.parse_noise(str(f)) == NavigationNoise(velocity=0.02, yaw_deg=1.0)
    f.write_text("velocity: -1\n")
    with pytest.raises(ParameterError, match="noise.velocity"):
        R.parse_noise(str(f))
    f.write_text("speed: 1\n")
    with pytest.raises(ParameterError, match="noise.speed"):
        R.parse_noise(str(f))
    with pytest.raises(ParameterError, match="neither"):
        R.parse_noise("loud")


def test_thruster_lag_is_exact_and_matches_the_fit_model():
    """The plant's lag (mean force over each step) against the closed form and the fit's lagged_force."""
    from g500_onshore.trials.ident.model import lagged_force
    lag = R.ThrusterLag(0.15)
    dt = 0.05
    cmds = [(0.0, 0.0, 10.0, 0.0)] * 3 + [(100.0, -20.0, 10.0, 5.0)] * 40
    means = [lag.step(c, dt) for c in cmds]
    # first-order step response: f(t) = 100 (1 - exp(-t / 0.15)); its mean over [k dt, (k+1) dt]
    k = np.arange(40)
    t0, t1 = k * dt, (k + 1) * dt
    exact = 100.0 * (1.0 - 0.15 * (np.exp(-t0 / 0.15) - np.exp(-t1 / 0.15)) / dt)
    assert np.allclose([m[0] for m in means[3:]], exact, rtol=0, atol=1e-9)
    assert means[0] == (0.0, 0.0, 10.0, 0.0)                       # starts in equilibrium
    fit_mean, _ = lagged_force(np.array([c[0] for c in cmds]), dt, 0.15)
    assert np.allclose(fit_mean, [m[0] for m in means], rtol=0, atol=1e-9)
    assert R.ThrusterLag(0.0).step((1.0, 2.0, 3.0, 4.0), dt) == (1.0, 2.0, 3.0, 4.0)
    with pytest.raises(ParameterError, match="thruster_time_constant"):
        R.ThrusterLag(-0.1)


def test_run_currents_vary_by_seed(vehicle):
    a = R.run_currents(0.08, 30.0, 8, seed=1)
    assert a == R.run_currents(0.08, 30.0, 8, seed=1)               # seeded
    assert a != R.run_currents(0.08, 30.0, 8, seed=2)
    speeds = [np.hypot(*c) for c in a]
    assert np.allclose(speeds, 0.08)
    dirs = np.degrees(np.arctan2([c[1] for c in a], [c[0] for c in a]))
    off = (dirs - 30.0 + 180.0) % 360.0 - 180.0
    assert np.all(np.abs(off) <= 90.0) and np.ptp(off) > 20.0     # varied, around the given direction
    with pytest.raises(ParameterError, match="current.speed"):
        R.run_currents(-0.1, 0.0, 2, seed=1)


def test_flown_in_a_current_the_vehicle_drifts_with_the_water(vehicle):
    run = R.ident_runs(vehicle, hold=5, coast=3, levels=(1.0,))[2]      # heave: no surge/sway thrust
    flown = R.fly_run(run, vehicle, NavigationNoise(), seed=1, current_ned=(0.06, -0.03),
                      thruster_time_constant=0.15)
    assert np.allclose(flown.truth[:, 5], 0.06) and np.allclose(flown.truth[:, 6], -0.03)
    assert np.max(np.abs(flown.truth[:, 7])) > 0.3                      # heave still moves
