"""Benchmark figures of the identification (``g500_onshore.trials.ident``, SPEC 8).

* time of ``identify_bags`` on the four full-length ``ident-data`` bags (bag reading
  included): bar <= 30 s (SPEC 8, 2 cores);
* for the current-work, previous-work and a perturbed set with realistic noise: the worst
  added-mass error (bar 10 %), quadratic-damping error (5 %) and damping-curve RMS (3 %);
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


def fly_and_identify(coeffs: HydroCoefficients, seed: int, **kw: Any) -> tuple[VehicleParams, I.IdentificationResult]:
    veh = load_vehicle(coefficients=coeffs)
    tm = ThrusterModel(veh.thrusters)
    recs: list[I.DofRecord] = []
    for i, run in enumerate(I.ident_runs(veh, **kw)):
        fl = I.fly_run(run, veh, I.REALISTIC_NOISE, seed=seed * 1000 + i + 1)
        recs += I.records_from_samples(run.name, fl.nav, fl.commands, tm)
    return veh, I.identify_records(recs, veh)


def accuracy(res: I.IdentificationResult, truth: dict[str, float], veh: VehicleParams) -> dict[str, float]:
    """Worst relative errors: added mass (N_rdot = 0 relative to I_z), quadratic, curve, linear."""
    est = res.coefficients()
    return {
        "added": max(abs(est[k] - truth[k]) / (abs(truth[k]) if truth[k] else veh.inertia_z) for k in ADDED),
        "quadratic": max(abs(est[k] - truth[k]) / abs(truth[k]) for k in QUAD),
        "curve": max(I.damping_curve_error(est, truth, d, e.speed_range) for d, e in res.estimates.items()),
        "linear": max(abs(est[k] - truth[k]) / abs(truth[k]) for k in LINEAR),
    }


def figures(calibration_seeds: int = 20) -> list[Figure]:
    out: list[Figure] = []
    with tempfile.TemporaryDirectory() as d:
        I.write_ident_data(d, None, "realistic", seed=1)
        t0 = time.perf_counter()
        I.identify_bags(sorted(Path(d).glob("ident_*.bag")))
        el = time.perf_counter() - t0
    out.append(_fig("identify: all four runs from bags", el, "s", Bar("<=", 30.0)))

    for label, coeffs in coefficient_sets().items():
        veh, res = fly_and_identify(coeffs, seed=11)
        acc = accuracy(res, coeffs.as_dict(), veh)
        out += [
            _fig(f"identify {label}: worst added-mass error", 100 * acc["added"], "%", Bar("<=", 10.0)),
            _fig(f"identify {label}: worst quadratic-damping error", 100 * acc["quadratic"], "%", Bar("<=", 5.0)),
            _fig(f"identify {label}: worst damping-curve RMS error", 100 * acc["curve"], "%", Bar("<=", 3.0)),
            _fig(f"identify {label}: worst linear-damping error (informative)", 100 * acc["linear"], "%"),
        ]

    z: list[float] = []
    truth = coefficient_sets()["current"].as_dict()
    for seed in range(calibration_seeds):
        _, res = fly_and_identify(coefficient_sets()["current"], seed=500 + seed, hold=15.0, coast=8.0,
                                  zigzag_hold=10.0)
        c, s = res.coefficients(), res.standard_errors()
        z += [abs((c[k] - truth[k]) / s[k]) for k in truth if s[k]]
    cov = float(np.mean(np.array(z) <= 2.0))
    name = f"identify: +-2 se coverage ({calibration_seeds} seeds x 12 coefficients)"
    out.append(_fig(name + ", at least", cov, "fraction", Bar(">=", 0.90), note="nominal 0.95"))
    out.append(_fig(name + ", at most", cov, "fraction", Bar("<=", 0.99), note="nominal 0.95"))
    return out
