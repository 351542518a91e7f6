"""Benchmark figures of the identification (``g500_onshore.trials.ident``, SPEC 8, issue 16).

* time of ``identify_bags`` on the four full-length ``ident-data`` bags (bag reading
  included): still water, bar <= 30 s; in a 0.08 m/s current with a 0.15 s thruster lag
  (current and lag estimated), bar <= 60 s (SPEC 8, 2 cores);
* for the current-work, previous-work and a perturbed set with realistic noise, in still water
  and in the current with lag: the worst added-mass error (bar 10 %), quadratic-damping error
  (5 %) and damping-curve RMS (3 %); with current and lag also the worst current error (bar
  0.02 m/s) and the time-constant error (0.05 s), and the held-out NRMSE beside the fitted one;
* closed loop: the default mission flown with the identified model as the controller's and
  the truth as the plant, RMSE against flying with the true model (bar: within 10 %);
* coverage of +-2 standard errors over ``calibration_seeds`` seeds x 12 coefficients
  (shorter runs): 0.90-0.99 around the nominal 95 %.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..params import CONFIG_DIR, HydroCoefficients, VehicleParams, load_coefficients, load_vehicle
from ..trials import ident as I
from ..vehicle.thrusters import ThrusterModel
from .figure import Bar, Figure

AREA = "ident"
ADDED = ("X_udot", "Y_vdot", "Z_wdot", "N_rdot")
QUAD = ("X_uu", "Y_vv", "Z_ww", "N_rr")
LINEAR = ("X_u", "Y_v", "Z_w", "N_r")
#: every coefficient moved (some by +-50 %), still physical (<= 0)
PERTURBATION = (1.5, 0.7, 1.2, 2.0, 0.8, 1.3, 0.6, 1.25, 0.8, 1.4, 0.6, 1.2)


def _fig(name: str, value: float, unit: str, bar: Bar | None = None, condition: bool = True,
         note: str = "") -> Figure:
    return Figure(name, value, unit, bar, condition, note, area=AREA)


def coefficient_sets() -> dict[str, HydroCoefficients]:
    cur = load_coefficients(CONFIG_DIR / "coefficients_current.yaml")
    prev = load_coefficients(CONFIG_DIR / "coefficients_previous.yaml")
    pert = HydroCoefficients(**{k: v * f for (k, v), f in zip(cur.as_dict().items(), PERTURBATION)})
    return {"current": cur, "previous": prev, "perturbed": pert}


#: issue 16's conditions: a 0.08 m/s current (direction varied per run) and a 0.15 s thruster lag
CURRENT_SPEED, CURRENT_DIRECTION, TIME_CONSTANT = 0.08, 30.0, 0.15


def fly_and_identify(coeffs: HydroCoefficients, seed: int, current: bool = False, validation: bool = False,
                     **kw: Any) -> tuple[VehicleParams, I.IdentificationResult, dict[str, tuple[float, float]]]:
    """Fly the runs with realistic noise (in issue 16's current and lag when ``current``) and
    identify; returns the vehicle, the result and each run's true current."""
    veh = load_vehicle(coefficients=coeffs)
    tm = ThrusterModel(veh.thrusters)
    runs = I.ident_runs(veh, **kw)
    held = I.validation_runs(veh) if validation else []
    cur = (I.run_currents(CURRENT_SPEED, CURRENT_DIRECTION, len(runs) + len(held), seed) if current
           else [(0.0, 0.0)] * (len(runs) + len(held)))
    tc = TIME_CONSTANT if current else 0.0
    recs: list[I.DofRecord] = []
    vrecs: list[I.DofRecord] = []
    for i, run in enumerate(runs + held):
        fl = I.fly_run(run, veh, I.REALISTIC_NOISE, seed=seed * 1000 + i + 1, current_ned=cur[i],
                       thruster_time_constant=tc)
        (recs if i < len(runs) else vrecs).extend(I.records_from_samples(run.name, fl.nav, fl.commands, tm))
    res = I.identify_records(recs, veh, settings=I.FitSettings(), validation=vrecs)
    return veh, res, {r.name: c for r, c in zip(runs + held, cur)}


def accuracy(res: I.IdentificationResult, truth: dict[str, float], veh: VehicleParams) -> dict[str, float]:
    """Worst relative errors: added mass (N_rdot = 0 relative to I_z), quadratic, curve, linear."""
    est = res.coefficients()
    return {
        "added": max(abs(est[k] - truth[k]) / (abs(truth[k]) if truth[k] else veh.inertia_z) for k in ADDED),
        "quadratic": max(abs(est[k] - truth[k]) / abs(truth[k]) for k in QUAD),
        "curve": max(I.damping_curve_error(est, truth, d, e.speed_range) for d, e in res.estimates.items()),
        "linear": max(abs(est[k] - truth[k]) / abs(truth[k]) for k in LINEAR),
    }


def _timing() -> list[Figure]:
    """Both timings after a warm-up identification (imports and the bag reader's first use)."""
    out = []
    with tempfile.TemporaryDirectory() as d:
        I.write_ident_data(d, None, "realistic", seed=1, validation=False,
                           runs=I.ident_runs(load_vehicle(), hold=6.0, coast=4.0, levels=(1.0,))[1:2])
        I.identify_bags(sorted(Path(d).glob("*.bag")), settings=I.FitSettings())
    for label, kw, bar in (("still water", {}, 30.0),
                           (f"{CURRENT_SPEED} m/s current, {TIME_CONSTANT} s lag, both estimated",
                            {"current": (CURRENT_SPEED, CURRENT_DIRECTION), "thruster_time_constant": TIME_CONSTANT},
                            60.0)):
        with tempfile.TemporaryDirectory() as d:
            I.write_ident_data(d, None, "realistic", seed=1, validation=False, **kw)
            t0 = time.perf_counter()
            I.identify_bags(sorted(Path(d).glob("ident_*.bag")), settings=I.FitSettings())
            el = time.perf_counter() - t0
        out.append(_fig(f"identify: all four runs from bags, {label}", el, "s", Bar("<=", bar)))
    return out


def _closed_loop(res: I.IdentificationResult, truth: VehicleParams) -> list[Figure]:
    from ..params import load_mission, load_scenario
    from ..sim.loop import simulate_mission

    identified = truth.with_coefficients(load_coefficients(_yaml_roundtrip(res)))
    out = []
    for name in ("paper", "harsh"):
        sc = load_scenario(name)
        ref = simulate_mission(load_mission(), sc, vehicle=truth, plant=truth).summary
        got = simulate_mission(load_mission(), sc, vehicle=identified, plant=truth).summary
        ratio = got["rmse"] / ref["rmse"]
        out.append(_fig(f"identify -> {name} mission: |RMSE(identified model) / RMSE(true model) - 1|",
                        100 * abs(ratio - 1.0), "%", Bar("<=", 10.0), bool(got["completed"]),
                        note=f"{got['rmse']:.4f} m vs {ref['rmse']:.4f} m"))
    return out


def _yaml_roundtrip(res: I.IdentificationResult) -> Path:
    d = Path(tempfile.mkdtemp())
    f = d / "coefficients.yaml"
    f.write_text(I.coefficients_yaml(res), encoding="utf-8")
    return f


def figures(calibration_seeds: int = 20) -> list[Figure]:
    out = _timing()
    for label, coeffs in coefficient_sets().items():
        veh, res, _ = fly_and_identify(coeffs, seed=11)
        acc = accuracy(res, coeffs.as_dict(), veh)
        out += [
            _fig(f"identify {label}: worst added-mass error", 100 * acc["added"], "%", Bar("<=", 10.0)),
            _fig(f"identify {label}: worst quadratic-damping error", 100 * acc["quadratic"], "%", Bar("<=", 5.0)),
            _fig(f"identify {label}: worst damping-curve RMS error", 100 * acc["curve"], "%", Bar("<=", 3.0)),
            _fig(f"identify {label}: worst linear-damping error (informative)", 100 * acc["linear"], "%"),
        ]
    for label, coeffs in coefficient_sets().items():
        veh, res, cur = fly_and_identify(coeffs, seed=11, current=True, validation=True)
        acc = accuracy(res, coeffs.as_dict(), veh)
        cerr = max(float(np.hypot(res.currents[r][0] - cur[r][0], res.currents[r][1] - cur[r][1]))
                   for r in res.currents)
        fitted = min(v for e in res.estimates.values() for v in e.fit_percent.values())
        held = min(v for runs in res.validation.values() for v in runs.values())
        tag = f"identify {label}, current + lag"
        out += [
            _fig(f"{tag}: worst added-mass error", 100 * acc["added"], "%", Bar("<=", 10.0)),
            _fig(f"{tag}: worst quadratic-damping error", 100 * acc["quadratic"], "%", Bar("<=", 5.0)),
            _fig(f"{tag}: worst damping-curve RMS error", 100 * acc["curve"], "%", Bar("<=", 3.0)),
            _fig(f"{tag}: worst current error", cerr, "m/s", Bar("<=", 0.02)),
            _fig(f"{tag}: time-constant error", abs(res.time_constant - TIME_CONSTANT), "s", Bar("<=", 0.05)),
            _fig(f"{tag}: worst fitted NRMSE (reference)", fitted, "%"),
            _fig(f"{tag}: worst held-out NRMSE (reference)", held, "%"),
        ]
        if label == "current":
            out += _closed_loop(res, veh)

    z: list[float] = []
    truth = coefficient_sets()["current"].as_dict()
    for seed in range(calibration_seeds):
        _, res, _ = fly_and_identify(coefficient_sets()["current"], seed=500 + seed, hold=15.0, coast=8.0,
                                     zigzag_hold=10.0)
        c, s = res.coefficients(), res.standard_errors()
        z += [abs((c[k] - truth[k]) / s[k]) for k in truth if s[k]]
    cov = float(np.mean(np.array(z) <= 2.0))
    name = f"identify: +-2 se coverage ({calibration_seeds} seeds x 12 coefficients)"
    out.append(_fig(name + ", at least", cov, "fraction", Bar(">=", 0.90), note="nominal 0.95"))
    out.append(_fig(name + ", at most", cov, "fraction", Bar("<=", 0.99), note="nominal 0.95"))
    return out
