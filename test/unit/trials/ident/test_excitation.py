"""The excitation check (trials/ident/excitation.py, issue 22): the article's step runs pass,
closed-loop commands, steps in two DOFs at once and a single level do not; flags and the lag test."""
from __future__ import annotations

import numpy as np
import pytest

from g500_onshore.params import load_vehicle
from g500_onshore.trials import ident as E
from g500_onshore.trials.ident import runs as R
from g500_onshore.trials.ident.excitation import check_excitation
from g500_onshore.trials.ident.fit import load_settings
from g500_onshore.vehicle.thrusters import ThrusterModel


def _record(run, dof, t_cmd, tau, sp=None):
    t = np.arange(0.0, float(t_cmd[-1]) + 0.1, 0.05)
    return E.DofRecord(run, dof, t, np.zeros(len(t)), 0.05, np.zeros(len(t) - 1), t_cmd, tau, sp)


def test_the_article_runs_pass():
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    recs = []
    for run in R.ident_runs(veh, hold=6.0, coast=4.0, levels=(0.5, 1.0), zigzag_hold=5.0, zigzag_cycles=1):
        fl = R.fly_run(run, veh, R.REALISTIC_NOISE, seed=1)
        recs += E.records_from_samples(run.name, fl.nav, fl.commands, tm)
    chk = check_excitation(recs)
    assert chk.unfit == {}
    assert all(r.reason is None for r in chk.runs.values())
    assert chk.runs[("ident_sway", "Y")].steps >= 4 and chk.runs[("ident_sway", "Y")].hold_fraction > 0.95
    assert chk.runs[("ident_zigzag", "N")].steps >= 2          # the yaw moment switched, surge held


def test_closed_loop_commands_are_unfit():
    t = np.arange(0.0, 60.0, 0.1)
    rng = np.random.default_rng(3)
    recs = [_record("mission", "X", t, 50 + 20 * rng.standard_normal(len(t))),
            _record("mission", "N", t, 3 * rng.standard_normal(len(t)))]
    chk = check_excitation(recs)
    assert set(chk.unfit) == {"X", "N"}
    assert "0 % of the run" in chk.unfit["X"] and "closed-loop" in chk.unfit["X"]
    assert not chk.passes(recs[0])


def test_steps_in_two_dofs_at_once_and_a_single_level():
    t = np.arange(0.0, 60.0, 0.1)
    step = np.where((t >= 10) & (t < 30), 80.0, 0.0)
    both = check_excitation([_record("r", "X", t, step), _record("r", "Y", t, step)])
    assert set(both.unfit) == {"X", "Y"} and "another DOF" in both.unfit["Y"]
    one = check_excitation([_record("r", "X", t, step)])
    assert "1 distinct held surge thrust level" in one.unfit["X"]
    weak = check_excitation([_record("r", "X", t, step - np.where(t >= 40, 40.0, 0.0), sp=0.1 + 0 * t)])
    assert "below 0.25" in weak.unfit["X"]
    two = check_excitation([_record("r", "X", t, step - np.where(t >= 40, 40.0, 0.0), sp=0.6 + 0 * t)])
    assert two.unfit == {}


def test_identify_records_refuses_unfit_dofs_and_keeps_the_rest():
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    run = R.ident_runs(veh, hold=8.0, coast=5.0, levels=(0.5, 1.0))[1]               # sway
    fl = R.fly_run(run, veh, R.REALISTIC_NOISE, seed=4)
    recs = E.records_from_samples(run.name, fl.nav, fl.commands, tm)
    t = np.arange(0.0, 60.0, 0.1)
    noisy = np.random.default_rng(1).standard_normal(len(t))
    recs.append(_record("loop", "N", t, 3 * noisy))
    res = E.identify_records(recs, veh, settings=E.FitSettings())
    assert set(res.estimates) == {"Y"} and set(res.unfit) == {"N"}
    assert res.coefficients()["N_r"] is None and res.coefficients()["Y_vv"] is not None
    flagged = res.flagged()
    assert {"N_r", "N_rdot", "N_rr"} <= set(flagged)
    assert not {"Y_vv", "Y_vdot"} & set(flagged)
    text = E.format_table(res)
    assert "yaw   UNFIT" in text and "verdict: UNFIT" in text
    summ = E.summary(res)
    assert summ["verdict"] == "unfit" and "yaw" in summ["unfit"]
    # no lag in the plant: the estimate is not told from zero, none reported
    assert res.lag_distinguishable() is False
    assert summ["thruster_time_constant"]["reported"] == 0.0
    assert summ["thruster_time_constant"]["interval"][0] <= 0.0


def test_correlation_and_se_bounds_flag(monkeypatch):
    veh = load_vehicle()
    tm = ThrusterModel(veh.thrusters)
    run = R.ident_runs(veh, hold=8.0, coast=5.0, levels=(0.5, 1.0))[1]
    fl = R.fly_run(run, veh, R.REALISTIC_NOISE, seed=4)
    recs = E.records_from_samples(run.name, fl.nav, fl.commands, tm)
    strict = E.identify_records(recs, veh, settings=E.FitSettings(max_correlation=0.5, poor_relative_se=0.001))
    f = strict.flagged()
    assert "correlation" in f["Y_vv"] and "relative standard error" in f["Y_v"]
    yaml_text = E.coefficients_yaml(strict)
    assert "flagged:" in yaml_text and "--accept-flagged" in yaml_text
    loose = E.identify_records(recs, veh, settings=E.FitSettings())
    # a short sway run pins Y_|v|v and Y_vdot, not the small Y_v beside them (SPEC 8): flagged
    assert set(loose.flagged()) == {"Y_v"} and E.summary(loose)["verdict"] == "unfit"


def test_settings_bounds_are_checked(tmp_path):
    from g500_onshore.params import ParameterError

    s = load_settings()
    assert (s.max_correlation, s.lag_z, s.min_hold, s.min_levels) == (0.99, 1.96, 3.0, 2)
    p = tmp_path / "i.yaml"
    p.write_text("max_correlation: 1.5\n")
    with pytest.raises(ParameterError, match="identification.max_correlation"):
        load_settings(p)
    p.write_text("min_levels: 1.5\n")
    with pytest.raises(ParameterError, match="identification.min_levels"):
        load_settings(p)
