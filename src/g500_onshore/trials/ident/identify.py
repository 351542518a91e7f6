"""From runs to a result: every DOF fitted in one problem (:mod:`.fit`), what could not be
identified and why, and validation on held-out runs.

Validation (:func:`validate`): held-out runs are simulated with the fitted coefficients and
time constant; only their nuisance parameters (their current and initial velocities) are
fitted on them. The held-out NRMSE is reported beside the fitted one.

Nothing here imports rospy.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ...params import HydroCoefficients, VehicleParams, load_vehicle
from .data import load_bag_records
from .excitation import check_with
from .fit import DofEstimate, FitSettings, dof_estimate, joint_fit, shared_parameters, load_settings, noise_sigma, nrmse_fit
from .model import DOFS, DofRecord, IdentificationError, restoring_force, rigid_inertia

__all__ = ["IdentificationResult", "identify_records", "identify_bags", "validate"]


@dataclass
class IdentificationResult:
    """All DOFs' estimates, the records they came from, and what could not be identified.

    ``currents``/``current_se``: run -> (V_N, V_E) [m/s] and their standard errors;
    ``time_constant``/``time_constant_se`` [s] (se None when fixed by the settings);
    ``validation``: DOF -> held-out run -> NRMSE fit % (see :func:`validate`), with the
    held-out records and their simulated samples in ``validation_records``/``validation_sim``.
    """

    estimates: dict[str, DofEstimate]
    records: list[DofRecord]
    missing: dict[str, str]                 # dof -> reason
    runs: dict[str, list[str]]              # run -> excited DOFs
    elapsed: float = 0.0
    notes: list[str] = field(default_factory=list)   # per-bag messages (no excitation, ...)
    currents: dict[str, tuple[float, float]] = field(default_factory=dict)
    current_se: dict[str, tuple[float, float]] = field(default_factory=dict)
    time_constant: float = 0.0
    time_constant_se: float | None = None
    validation: dict[str, dict[str, float]] = field(default_factory=dict)
    validation_records: list[DofRecord] = field(default_factory=list)
    validation_sim: list[np.ndarray] = field(default_factory=list)
    validation_currents: dict[str, tuple[float, float]] = field(default_factory=dict)
    validation_initial: dict[tuple[str, str], float] = field(default_factory=dict)
    #: DOF -> why the data cannot identify it (:mod:`.excitation`); its coefficients are None
    unfit: dict[str, str] = field(default_factory=dict)
    #: the settings the result was obtained with (flag bounds, lag test)
    settings: FitSettings = field(default_factory=FitSettings)

    def coefficients(self) -> dict[str, float | None]:
        out: dict[str, float | None] = {k: None for k in HydroCoefficients.keys()}
        for est in self.estimates.values():
            out.update(est.coefficients)
        return out

    def standard_errors(self) -> dict[str, float | None]:
        out: dict[str, float | None] = {k: None for k in HydroCoefficients.keys()}
        for est in self.estimates.values():
            out.update(est.standard_errors)
        return out

    def missing_coefficients(self) -> list[str]:
        return [k for k, v in self.coefficients().items() if v is None]

    def poorly_determined(self) -> list[str]:
        return [k for est in self.estimates.values() for k in est.poorly_determined]

    def flagged(self) -> dict[str, str]:
        """Coefficient -> why it is flagged: its DOF is unfit (:mod:`.excitation`), it sits on a
        bound, its relative standard error exceeds ``poor_relative_se`` or its correlation with
        another coefficient of its DOF exceeds ``max_correlation`` (config/identification.yaml)."""
        st = self.settings
        out: dict[str, str] = {}
        for d in DOFS:
            if d in self.unfit:
                for k in (DOFS[d].linear, DOFS[d].added, DOFS[d].quadratic):
                    out[k] = f"{DOFS[d].label} unfit (see unfit)"
        for d, est in self.estimates.items():
            names = (DOFS[d].added, DOFS[d].linear, DOFS[d].quadratic)     # the correlation's order
            for k in names:
                why = []
                if k in est.at_bound:
                    why.append("at its bound")
                v, se = est.coefficients[k], est.standard_errors[k]
                if k not in est.at_bound and se > st.poor_relative_se * max(abs(v), 1e-12):
                    rel = se / abs(v) if v != 0 else float("inf")
                    why.append(f"relative standard error {100 * rel:.3g} % > {100 * st.poor_relative_se:g} %")
                i = names.index(k)
                for jj, other in enumerate(names):
                    c = est.correlation[i][jj] if jj != i else 0.0
                    if abs(c) > st.max_correlation:
                        why.append(f"correlation {c:+.3f} with {other} beyond +-{st.max_correlation:g}")
                if why:
                    out[k] = "; ".join(why)
        return out

    def lag_distinguishable(self) -> bool | None:
        """Whether the estimated thruster lag is told from zero: estimate > ``lag_z`` standard
        errors (lag_z 1.96: the 95 % interval excludes 0); None when the lag was fixed."""
        if self.time_constant_se is None:
            return None
        return bool(self.time_constant > self.settings.lag_z * self.time_constant_se)


def identify_records(records: Sequence[DofRecord], vehicle: VehicleParams,
                     runs: Mapping[str, list[str]] | None = None, settings: FitSettings | None = None,
                     validation: Sequence[DofRecord] = ()) -> IdentificationResult:
    """Fit every DOF excited in ``records`` in one problem (see the module docstring); with
    ``validation`` records (held-out runs), their NRMSE with the fitted model too."""
    st = settings if settings is not None else load_settings()
    t0 = time.perf_counter()
    missing: dict[str, str] = {}
    excited = {r.dof for r in records if r.excited}
    for key, spec in DOFS.items():
        if key not in excited:
            missing[key] = f"{spec.label} ({key}) not excited in any run: no thruster moved it"
    if not excited:
        raise IdentificationError("nothing identifiable: no record excites any DOF")
    check = check_with(records, st)
    kept = [r for r in records if r.excited and check.passes(r)]
    kept_runs = {r.run for r in kept}
    kept += [r for r in records if not r.excited and r.run in kept_runs]
    notes = check.left_out()
    if not any(r.excited for r in kept):
        res = IdentificationResult({}, [], missing, dict(runs or {}), 0.0, notes, unfit=dict(check.unfit),
                                   settings=st)
        res.elapsed = time.perf_counter() - t0
        return res
    rigid = {d: rigid_inertia(vehicle, d) for d in DOFS}
    bias = {d: restoring_force(vehicle, d) for d in DOFS}
    j = joint_fit(kept, rigid, bias, st)
    estimates = {d: dof_estimate(j, d, rigid[d], st) for d in DOFS if d in j.layout.coef}
    tc, tc_se, cur, cur_se = shared_parameters(j, st.thruster_time_constant)
    res = IdentificationResult(estimates, list(j.layout.records), missing, dict(runs or {}), 0.0, notes,
                               cur, cur_se, tc, tc_se, unfit=dict(check.unfit), settings=st)
    if validation:
        validate(res, validation, vehicle, st, weights=j.weights)
    res.elapsed = time.perf_counter() - t0
    return res


def validate(result: IdentificationResult, records: Sequence[DofRecord], vehicle: VehicleParams,
             settings: FitSettings | None = None, weights: Mapping[str, float] | None = None) -> dict:
    """Held-out NRMSE per DOF and run: ``records`` simulated with the result's coefficients and
    time constant; only their currents and initial velocities are fitted on them. Stores the
    figures in ``result.validation`` (and returns them)."""
    st = settings if settings is not None else load_settings()
    fixed = {d: (est.mass, est.coefficients[DOFS[d].linear], est.coefficients[DOFS[d].quadratic])
             for d, est in result.estimates.items()}
    recs = [r for r in records if r.dof in fixed]
    out: dict[str, dict[str, float]] = {}
    if not recs:
        return out
    w = dict(weights or {})
    for d in {r.dof for r in recs}:
        if d not in w:
            w[d] = 1.0 / max(float(np.median([noise_sigma(r.y) for r in recs if r.dof == d])), 1e-9)
    rigid = {d: rigid_inertia(vehicle, d) for d in DOFS}
    bias = {d: restoring_force(vehicle, d) for d in DOFS}
    j = joint_fit(recs, rigid, bias, st, fixed=fixed, time_constant=result.time_constant, weights=w)
    result.validation_records = list(j.layout.records)
    result.validation_sim = list(j.sim)
    _, _, cur, _ = shared_parameters(j, result.time_constant)
    result.validation_currents = cur
    for k, rec in enumerate(j.layout.records):
        result.validation_initial[(rec.run, rec.dof)] = float(j.x[j.layout.y0[k]])
        if rec.excited:
            out.setdefault(rec.dof, {})[rec.run] = nrmse_fit(rec.y, j.sim[k])
    result.validation = out
    return out


def _load_runs(paths: Sequence[str | Path], veh: VehicleParams, tm: Any, recover: bool = False
               ) -> tuple[list[DofRecord], dict[str, list[str]], list[str]]:
    records: list[DofRecord] = []
    runs: dict[str, list[str]] = {}
    notes: list[str] = []
    for p in paths:
        recs, dofs, note = load_bag_records(p, veh, tm, recover=recover)
        runs[Path(p).stem] = dofs
        records.extend(recs)
        if note:
            notes.append(note)
    return records, runs, notes


def identify_bags(paths: Sequence[str | Path], vehicle: VehicleParams | None = None,
                  settings: FitSettings | None = None, validation: Sequence[str | Path] = (),
                  recover: bool = False) -> IdentificationResult:
    """Identify from bags (one run each), validate on the ``validation`` bags; raises
    IdentificationError if nothing is identifiable. ``recover``: a truncated bag gives what
    was written before the cut (a note says so) instead of a BagError."""
    veh = vehicle if vehicle is not None else load_vehicle()
    from ...vehicle.thrusters import ThrusterModel

    tm = ThrusterModel(veh.thrusters)
    t0 = time.perf_counter()
    records, runs, notes = _load_runs(paths, veh, tm, recover)
    if not any(r.excited for r in records):
        raise IdentificationError("nothing identifiable: " + "; ".join(notes or ["no data"]) +
                                  "; surge (X), sway (Y), heave (Z) and yaw (N) could not be identified")
    val, _, vnotes = _load_runs(validation, veh, tm, recover)
    res = identify_records(records, veh, runs, settings, val)
    res.notes = notes + res.notes + [f"validation {n}" for n in vnotes]
    res.elapsed = time.perf_counter() - t0
    return res
