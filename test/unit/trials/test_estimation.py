"""Parameter estimation (Eq. 12) and model validation (trials/estimation.py)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from g500_onshore.params import HydroCoefficients, NavigationNoise, load_coefficients, load_vehicle
from g500_onshore.trials import estimation as E
from g500_onshore.trials import identruns as R
from g500_onshore.vehicle.thrusters import ThrusterModel

CURRENT = load_coefficients("config/coefficients_current.yaml")
PREVIOUS = load_coefficients("config/coefficients_previous.yaml")
# A perturbed set: every coefficient moved (some by +-50 %), still physical (<= 0).
PERTURBED = HydroCoefficients(**{k: v * f for (k, v), f in zip(
    CURRENT.as_dict().items(), (1.5, 0.7, 1.2, 2.0, 0.8, 1.3, 0.6, 1.25, 0.8, 1.4, 0.6, 1.2))})
ADDED = ("X_udot", "Y_vdot", "Z_wdot", "N_rdot")
QUAD = ("X_uu", "Y_vv", "Z_ww", "N_rr")


def fly_and_identify(coeffs, noise, seed=1, **kw):
    veh = load_vehicle(coefficients=coeffs)
    tm = ThrusterModel(veh.thrusters)
    recs = []
    for i, run in enumerate(R.ident_runs(veh, **kw)):
        fl = R.fly_run(run, veh, noise, seed=seed * 1000 + i + 1)
        recs += E.records_from_samples(run.name, fl.nav, fl.commands, tm)
    return veh, E.identify_records(recs, veh)


SHORT = dict(hold=12.0, coast=8.0, zigzag_hold=10.0, zigzag_cycles=1)


@pytest.mark.parametrize("coeffs", [CURRENT, PREVIOUS, PERTURBED], ids=["current", "previous", "perturbed"])
def test_noise_free_recovery(coeffs):
    _, res = fly_and_identify(coeffs, NavigationNoise(), **SHORT)
    est, truth = res.coefficients(), coeffs.as_dict()
    for k, v in truth.items():
        if v == 0.0:   # previous work N_rdot = 0: the bound, recovered exactly
            assert abs(est[k]) < 1e-3, k
        else:
            assert est[k] == pytest.approx(v, rel=0.005), k
    assert all(f > 99.9 for e in res.estimates.values() for f in e.fit_percent.values())


@pytest.mark.parametrize("coeffs", [CURRENT, PREVIOUS, PERTURBED], ids=["current", "previous", "perturbed"])
def test_noisy_runs_meet_spec_bars(coeffs):
    """SPEC 8 on full-length ident-data runs with realistic noise."""
    _, res = fly_and_identify(coeffs, R.REALISTIC_NOISE, seed=7)
    est, truth = res.coefficients(), coeffs.as_dict()
    for k in ADDED:
        tol = 0.10 * abs(truth[k]) if truth[k] != 0.0 else 0.10 * 40.7   # N_rdot = 0: 10 % of I_z
        assert abs(est[k] - truth[k]) <= tol, (k, est[k], truth[k])
    for k in QUAD:
        assert abs(est[k] - truth[k]) <= 0.05 * abs(truth[k]), (k, est[k], truth[k])
    for d, e in res.estimates.items():
        assert E.damping_curve_error(est, truth, d, e.speed_range) <= 0.03, d
        assert all(f > 85.0 for f in e.fit_percent.values()), (d, e.fit_percent)
    assert not res.missing


def test_standard_errors_are_calibrated_across_seeds():
    """20 seeds of a short surge run: the truth within +-2 se for >= 80 % (95 % in benchmarks)."""
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    run = R.ident_runs(veh, hold=12.0, coast=8.0)[0]
    truth = veh.coefficients.as_dict()
    z = []
    for seed in range(20):
        fl = R.fly_run(run, veh, R.REALISTIC_NOISE, seed=100 + seed)
        est = E.fit_dof(E.records_from_samples(run.name, fl.nav, fl.commands, tm), veh.mass)
        z += [(est.coefficients[k] - truth[k]) / est.standard_errors[k] for k in ("X_u", "X_udot", "X_uu")]
    z = np.abs(np.array(z))
    assert np.mean(z <= 2.0) >= 0.80
    assert np.mean(z <= 0.5) < 0.70          # not absurdly wide either


def test_poorly_determined_linear_term_reported_honestly():
    """Sway with few, fast steps and a noisy DVL: Y_v (-6.2 beside Y_|v|v -485.5) is flagged."""
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    run = R.ident_runs(veh, hold=10.0, coast=4.0, levels=(1.0,))[1]
    fl = R.fly_run(run, veh, NavigationNoise(velocity=0.05), seed=5)
    est = E.fit_dof(E.records_from_samples(run.name, fl.nav, fl.commands, tm), veh.mass)
    assert "Y_v" in est.poorly_determined
    assert "Y_vv" not in est.poorly_determined
    se = est.standard_errors["Y_v"]
    assert se > 0.25 * 6.192                                     # honest: large
    assert abs(est.coefficients["Y_v"] - (-6.192)) <= 3.0 * se   # and consistent with the truth


def test_excitation_detection():
    assert E.excited_dofs(np.zeros((50, 4))) == []
    w = np.zeros((50, 4))
    w[:, 2] = 81.35                  # constant hover thrust: not an excitation
    w[25:, 0] = 100.0                # surge step
    w[10:20, 3] = 3.0                # yaw moment
    assert E.excited_dofs(w) == ["X", "N"]
    with pytest.raises(E.IdentificationError, match="wrench"):
        E.records_from_arrays("r", np.arange(30.0), {"u": np.zeros(30)}, np.arange(3.0), np.zeros((3, 5)))


def test_simulate_dof_matches_plant_and_nrmse():
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    run = R.ident_runs(veh, hold=8.0, coast=4.0, levels=(0.5, 1.0))[2]        # heave, with buoyancy
    fl = R.fly_run(run, veh, NavigationNoise(), seed=1)
    rec = E.records_from_samples(run.name, fl.nav, fl.commands, tm)[0]
    c = CURRENT
    y = E.simulate_dof(rec, veh.mass - c.Z_wdot, c.Z_w, c.Z_ww, E.restoring_force(veh, "Z"))
    assert np.max(np.abs(y - fl.truth[:, 7])) < 1e-9
    assert E.nrmse_fit(rec.y, y) == pytest.approx(100.0)
    assert E.nrmse_fit(rec.y, np.full(len(y), rec.y.mean())) == pytest.approx(0.0)
    assert math.isnan(E.nrmse_fit(np.ones(5), np.ones(5)))
