"""Parameter estimation (Eq. 12) and model validation (trials/ident)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from g500_onshore.params import HydroCoefficients, NavigationNoise, ParameterError, load_coefficients, load_vehicle
from g500_onshore.trials import ident as E
from g500_onshore.trials import ident as R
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


# --------------------------------------------------------------------------- current and lag

from g500_onshore.trials.ident import model as M  # noqa: E402


def fly_records(coeffs, noise, seed=1, currents=None, tc=0.0, runs=None, **kw):
    veh = load_vehicle(coefficients=coeffs)
    tm = ThrusterModel(veh.thrusters)
    runs = runs if runs is not None else R.ident_runs(veh, **kw)
    currents = currents or [(0.0, 0.0)] * len(runs)
    recs = []
    for i, run in enumerate(runs):
        fl = R.fly_run(run, veh, noise, seed=seed * 1000 + i + 1, current_ned=currents[i], thruster_time_constant=tc)
        recs += E.records_from_samples(run.name, fl.nav, fl.commands, tm)
    return veh, recs


def test_model_reproduces_the_plant_in_a_current_with_lag():
    """The fit's 1-DOF model is the simulator's: water-relative damping, DVL over ground, lag."""
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    runs = R.ident_runs(veh, hold=8.0, coast=5.0, levels=(0.5, 1.0), zigzag_hold=6.0, zigzag_cycles=1)
    c = CURRENT
    for i, run in enumerate(runs):
        fl = R.fly_run(run, veh, NavigationNoise(), seed=1, current_ned=(0.06, -0.05), thruster_time_constant=0.15)
        for rec in E.records_from_samples(run.name, fl.nav, fl.commands, tm):
            spec = E.DOFS[rec.dof]
            y = E.simulate_dof(rec, E.rigid_inertia(veh, rec.dof) - getattr(c, spec.added), getattr(c, spec.linear),
                               getattr(c, spec.quadratic), E.restoring_force(veh, rec.dof),
                               time_constant=0.15, current=(0.06, -0.05))
            truth = fl.truth[:, 5 + "XYZN".index(rec.dof)]
            assert np.max(np.abs(y - truth)) < 2e-5, (run.name, rec.dof)
            if not rec.excited:
                assert rec.dof in "XY"
        # without the current, the drift is missed
    y0 = E.simulate_dof(rec, 400.0, -20.0, -200.0)
    assert np.max(np.abs(y0 - fl.truth[:, 5 + "XYZN".index(rec.dof)])) > 1e-3


def test_sensitivities_are_the_derivatives_and_the_fast_path_matches_the_readable_one():
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    run = R.ident_runs(veh, hold=6.0, coast=4.0, levels=(0.5, 1.0), zigzag_hold=5.0, zigzag_cycles=1)[3]
    fl = R.fly_run(run, veh, R.REALISTIC_NOISE, seed=2, current_ned=(0.05, 0.03), thruster_time_constant=0.2)
    rec = E.records_from_samples(run.name, fl.nav, fl.commands, tm)[0]          # surge of the zig-zag
    p = np.array([400.0, -20.0, -200.0, 0.01, 0.2, 0.05, 0.03])

    def sim(q):
        return M.simulate_with_sensitivities(rec, q[0], q[1], q[2], 0.0, q[3], q[4], (q[5], q[6]))

    y, J = sim(p)
    for k in range(7):
        e = np.zeros(7)
        e[k] = 1e-6 * max(abs(p[k]), 1e-2)
        fd = (sim(p + e)[0] - sim(p - e)[0]) / (2 * e[k])
        assert np.max(np.abs(fd - J[:, k])) <= 1e-5 * np.max(np.abs(J[:, k])), M.SENSITIVITIES[k]
    F, dF = M.lagged_force(rec.force, rec.h, 0.2)
    pn, pe = M.current_projection("X", rec.yaw, len(rec.force))
    ys, ss = M._rk4_sens(0.01, F.tolist(), dF.tolist(), pn.tolist(), pe.tolist(), 0.05, 0.03, rec.h, 400.0, -20.0,
                         -200.0)
    assert np.allclose(np.interp(rec.t, rec.grid, ys), y, rtol=0, atol=1e-12)
    ref = np.column_stack([np.interp(rec.t, rec.grid, np.asarray(ss)[:, k]) for k in range(7)])
    assert np.allclose(ref, J, rtol=1e-9, atol=1e-12 * np.max(np.abs(ref)))


def test_noise_free_recovery_in_a_current_with_lag():
    currents = R.run_currents(0.08, 40.0, 4, seed=5)
    veh, recs = fly_records(PERTURBED, NavigationNoise(), currents=currents, tc=0.15, **SHORT)
    res = E.identify_records(recs, veh, settings=E.FitSettings())
    est, truth = res.coefficients(), PERTURBED.as_dict()
    for k, v in truth.items():
        assert est[k] == pytest.approx(v, rel=0.005), k
    assert res.time_constant == pytest.approx(0.15, abs=1e-3)
    for run, c in zip(("ident_surge", "ident_sway", "ident_heave", "ident_zigzag"), currents):
        assert res.currents[run] == pytest.approx(c, abs=1e-3), run


def test_noisy_runs_in_a_current_with_lag_meet_the_bars():
    """Issue 16's bars on full-length runs: realistic noise, 0.08 m/s current, 0.15 s lag."""
    currents = R.run_currents(0.08, 30.0, 4, seed=7)
    veh, recs = fly_records(CURRENT, R.REALISTIC_NOISE, seed=7, currents=currents, tc=0.15)
    res = E.identify_records(recs, veh, settings=E.FitSettings())
    est, truth = res.coefficients(), CURRENT.as_dict()
    for k in ADDED:
        assert abs(est[k] - truth[k]) <= 0.10 * abs(truth[k]), k
    for k in QUAD:
        assert abs(est[k] - truth[k]) <= 0.05 * abs(truth[k]), k
    for d, e in res.estimates.items():
        assert E.damping_curve_error(est, truth, d, e.speed_range) <= 0.03, d
    assert abs(res.time_constant - 0.15) <= 0.05 and 0 < res.time_constant_se < 0.05
    for run, c in zip(("ident_surge", "ident_sway", "ident_heave", "ident_zigzag"), currents):
        assert np.hypot(*np.subtract(res.currents[run], c)) <= 0.02, run
        assert all(0 < s < 0.01 for s in res.current_se[run])


def test_ignoring_the_current_and_lag_biases_the_estimate():
    """The failure issue 16 reports: a still-water fit without lag on such runs is far off."""
    currents = R.run_currents(0.08, 30.0, 4, seed=7)
    veh, recs = fly_records(CURRENT, NavigationNoise(), currents=currents, tc=0.15, **SHORT)
    naive = E.identify_records(recs, veh, settings=E.FitSettings(thruster_time_constant=0.0, estimate_current=False))
    full = E.identify_records(recs, veh, settings=E.FitSettings())
    t = CURRENT.as_dict()
    worst = lambda r: max(abs(r.coefficients()[k] - t[k]) / abs(t[k]) for k in ADDED + QUAD)  # noqa: E731
    assert worst(naive) > 0.05 > 0.005 > worst(full)


def test_fixed_time_constant_and_settings_file(tmp_path):
    veh, recs = fly_records(CURRENT, NavigationNoise(), tc=0.1, **SHORT)
    res = E.identify_records(recs, veh, settings=E.FitSettings(thruster_time_constant=0.1))
    assert res.time_constant == 0.1 and res.time_constant_se is None
    assert res.coefficients()["X_udot"] == pytest.approx(CURRENT.X_udot, rel=0.005)
    assert E.load_settings() == E.FitSettings()                      # config/identification.yaml: estimate both
    f = tmp_path / "i.yaml"
    f.write_text("thruster_time_constant: 0.2\nestimate_current: false\n")
    assert E.load_settings(f) == E.FitSettings(0.2, False)
    for text, key in (("thruster_time_constant: -1\n", "identification.thruster_time_constant"),
                      ("estimate_current: maybe\n", "identification.estimate_current"),
                      ("lag: 1\n", "identification.lag")):
        f.write_text(text)
        with pytest.raises(ParameterError, match=key):
            E.load_settings(f)


def test_validation_on_held_out_runs():
    veh = load_vehicle()
    currents = R.run_currents(0.08, 30.0, 8, seed=3)
    _, recs = fly_records(CURRENT, R.REALISTIC_NOISE, seed=3, currents=currents[:4], tc=0.15, **SHORT)
    val_runs = R.validation_runs(veh)
    _, vrecs = fly_records(CURRENT, R.REALISTIC_NOISE, seed=4, currents=currents[4:], tc=0.15, runs=val_runs)
    res = E.identify_records(recs, veh, settings=E.FitSettings(), validation=vrecs)
    assert set(res.validation) == {"X", "Y", "Z", "N"}
    assert set(res.validation["X"]) == {"val_surge", "val_zigzag"} and set(res.validation["N"]) == {"val_zigzag"}
    for d, runs in res.validation.items():
        for run, v in runs.items():
            assert v > 80.0, (d, run, v)
            assert v <= max(res.estimates[d].fit_percent.values()) + 2.0
    for run, c in zip((r.name for r in val_runs), currents[4:]):
        assert np.hypot(*np.subtract(res.validation_currents[run], c)) <= 0.02
    # a wrong model validates worse: the previous-work coefficients on the same held-out runs
    wrong = E.identify_records(recs, veh, settings=E.FitSettings())
    prev = PREVIOUS.as_dict()
    for d, est in wrong.estimates.items():
        spec = E.DOFS[d]
        est.coefficients.update({spec.added: prev[spec.added], spec.linear: prev[spec.linear],
                                 spec.quadratic: prev[spec.quadratic]})
        object.__setattr__(est, "mass", E.rigid_inertia(veh, d) - prev[spec.added])
    E.validate(wrong, vrecs, veh, E.FitSettings())
    assert all(wrong.validation[d][run] < res.validation[d][run] - 5.0 for d in ("X", "Y") for run in wrong.validation[d])
