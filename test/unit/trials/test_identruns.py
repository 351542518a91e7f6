"""Identification runs flown by the simulator (trials/identruns.py)."""
from __future__ import annotations


import numpy as np
import pytest

from g500_onshore.params import NavigationNoise, ParameterError, load_vehicle
from g500_onshore.trials import identruns as R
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
