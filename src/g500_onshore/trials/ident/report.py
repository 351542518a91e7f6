"""Identification outputs: the table beside Table 2, the coefficients YAML, the JSON summary
and the validation figures (article Figs. 4-6: measured against simulated with previous-work,
current-work and estimated coefficients, on a fitted run and on a held-out one).

Nothing here imports rospy.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ...records import json_safe
from ...params import CONFIG_DIR, HydroCoefficients, VehicleParams, load_coefficients
from .fit import damping_curve_error
from .identify import IdentificationResult
from .model import DOFS, DofRecord, restoring_force, rigid_inertia, simulate_dof

# --------------------------------------------------------------------------- outputs

def reference_sets() -> dict[str, dict[str, float]]:
    """Table 2's two columns, from ``config/coefficients_{previous,current}.yaml``."""
    return {"previous": load_coefficients(CONFIG_DIR / "coefficients_previous.yaml").as_dict(),
            "current": load_coefficients(CONFIG_DIR / "coefficients_current.yaml").as_dict()}


def _truth_from_manifest(paths: Sequence[str | Path]) -> dict[str, float] | None:
    """The truth coefficients of ``g500 ident-data`` bags (manifest.json beside them), if any."""
    for p in paths:
        m = Path(p).parent / "manifest.json"
        if m.is_file():
            try:
                data = json.loads(m.read_text(encoding="utf-8"))
                c = data.get("coefficients")
                if isinstance(c, dict) and set(HydroCoefficients.keys()) <= set(c):
                    return {k: float(c[k]) for k in HydroCoefficients.keys()}
            except (OSError, ValueError, TypeError):
                return None
    return None


def manifest_truth(paths: Sequence[str | Path]) -> dict[str, Any] | None:
    """What ``g500 ident-data`` flew (manifest.json beside the bags): ``coefficients``,
    ``currents`` (bag stem -> (V_N, V_E)) and ``thruster_time_constant``; None without one."""
    for p in paths:
        m = Path(p).parent / "manifest.json"
        if m.is_file():
            try:
                data = json.loads(m.read_text(encoding="utf-8"))
                runs = data.get("runs", [])
                cur = {Path(r["bag"]).stem: (float(r["current_ned"][0]), float(r["current_ned"][1]))
                       for r in runs if isinstance(r, dict) and "current_ned" in r}
                tc = data.get("thruster_time_constant")
                return {"coefficients": _truth_from_manifest([p]), "currents": cur,
                        "thruster_time_constant": None if tc is None else float(tc)}
            except (OSError, ValueError, TypeError, KeyError, IndexError):
                return None
    return None


def _current_dict(cur: Mapping[str, tuple[float, float]], se: Mapping[str, tuple[float, float]]) -> dict:
    out = {}
    for run, (vn, ve) in sorted(cur.items()):
        s = se.get(run, (math.nan, math.nan))
        out[run] = {"north": vn, "east": ve, "north_se": s[0], "east_se": s[1],
                    "speed": math.hypot(vn, ve), "direction_deg": math.degrees(math.atan2(ve, vn)) % 360.0}
    return out


def _lag_dict(result: IdentificationResult) -> dict[str, Any]:
    """The thruster lag in the JSON: ``value`` the estimate, ``reported`` the lag the data
    support (the estimate when it is told from zero, ``lag_z`` se; 0 otherwise; the fixed
    value when fixed), ``distinguishable`` (None when fixed)."""
    dist = result.lag_distinguishable()
    tc, se = result.time_constant, result.time_constant_se
    out: dict[str, Any] = {"value": tc, "se": se, "estimated": se is not None}
    if se is not None:
        z = result.settings.lag_z
        out.update(distinguishable=dist, interval=[tc - z * se, tc + z * se], reported=tc if dist else 0.0)
    return out


def summary(result: IdentificationResult, truth: Mapping[str, float] | None = None,
            flown: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The ``--json`` object: coefficients (12 keys, null if not identified), standard errors,
    fit % per DOF and run (``fit``: fitted runs, ``validation``: held-out runs), the currents
    and the thruster time constant with their standard errors, Table 2 columns, flags, and
    (with ``truth``, and ``flown`` from :func:`manifest_truth`) the errors."""
    ref = reference_sets()
    coeffs = result.coefficients()
    ses = result.standard_errors()
    fit = {f"{DOFS[d].label}/{run}": v for d, est in result.estimates.items() for run, v in est.fit_percent.items()}
    rel = {k: (ses[k] / abs(v) if v not in (None, 0.0) and ses[k] is not None else None) for k, v in coeffs.items()}
    out: dict[str, Any] = {
        "coefficients": coeffs,
        "standard_errors": ses,
        "relative_standard_errors": rel,
        "fit": fit,
        "verdict": "unfit" if (result.unfit or result.flagged()) else "fit",
        "unfit": {DOFS[d].label: why for d, why in result.unfit.items()},
        "flagged": result.flagged(),
        "poorly_determined": result.poorly_determined(),
        "at_bound": [k for est in result.estimates.values() for k in est.at_bound],
        "missing": result.missing_coefficients(),
        "not_identified": {DOFS[d].label: why for d, why in result.missing.items()},
        "runs": result.runs,
        "notes": list(result.notes),
        "table2": ref,
        "dofs": {DOFS[d].label: {"runs": list(est.runs), "samples": est.samples,
                                 "residual_sigma": est.residual_sigma, "apparent_inertia": est.mass,
                                 "speed_range": list(est.speed_range), "initial_velocity": est.initial,
                                 "correlation": est.correlation, "evaluations": est.nfev}
                 for d, est in result.estimates.items()},
        "currents": _current_dict(result.currents, result.current_se),
        "thruster_time_constant": _lag_dict(result),
        "validation": {f"{DOFS[d].label}/{run}": v for d, runs in result.validation.items()
                       for run, v in runs.items()},
        "validation_currents": _current_dict(result.validation_currents, {}),
        "elapsed": result.elapsed,
    }
    if truth is not None:
        out["truth"] = dict(truth)
        out["relative_error"] = {k: ((coeffs[k] - truth[k]) / abs(truth[k]) if coeffs[k] is not None
                                     and truth[k] != 0.0 else None) for k in coeffs}
        out["damping_curve_error"] = {DOFS[d].label: damping_curve_error(coeffs, truth, d, est.speed_range)
                                      for d, est in result.estimates.items()}
    if flown:
        cur = flown.get("currents") or {}
        out["current_error"] = {run: math.hypot(vn - cur[run][0], ve - cur[run][1])
                                for run, (vn, ve) in result.currents.items() if run in cur}
        tc = flown.get("thruster_time_constant")
        if tc is not None:
            out["thruster_time_constant"]["truth"] = tc
            out["thruster_time_constant"]["error"] = result.time_constant - tc
    return out


def format_table(result: IdentificationResult, truth: Mapping[str, float] | None = None) -> str:
    """The coefficient table beside Table 2's two columns (text)."""
    ref = reference_sets()
    coeffs, ses = result.coefficients(), result.standard_errors()
    poor = set(result.poorly_determined())
    flagged = result.flagged()
    hdr = f"{'coeff':8s} {'previous':>10s} {'current':>10s} {'estimated':>11s} {'std.err':>9s} {'se/|x|':>7s}"
    if truth is not None:
        hdr += f" {'truth':>10s} {'error':>8s}"
    lines = [hdr, "-" * len(hdr)]
    for k in HydroCoefficients.keys():
        c, s = coeffs[k], ses[k]
        if c is None:
            row = f"{k:8s} {ref['previous'][k]:10.3f} {ref['current'][k]:10.3f} {'--':>11s} {'--':>9s} {'':>7s}"
        else:
            rel = f"{100 * s / abs(c):6.1f}%" if c != 0 else "   inf"
            row = f"{k:8s} {ref['previous'][k]:10.3f} {ref['current'][k]:10.3f} {c:11.3f} {s:9.3f} {rel:>7s}"
        if truth is not None:
            err = (f"{100 * (c - truth[k]) / abs(truth[k]):+7.2f}%" if c is not None and truth[k] != 0
                   else f"{(c - truth[k]) if c is not None else float('nan'):+8.3f}")
            row += f" {truth[k]:10.3f} {err:>8s}"
        if k in poor:
            row += "  poorly determined"
        if c is None:
            row += "  NOT IDENTIFIED"
        if k in flagged and k not in {n for d in result.unfit for n in (DOFS[d].linear, DOFS[d].added,
                                                                       DOFS[d].quadratic)}:
            row += f"  FLAGGED: {flagged[k]}"
        lines.append(row)
    lines.append("")
    for d, est in result.estimates.items():
        fits = ", ".join(f"{run} {v:.1f} %" for run, v in est.fit_percent.items())
        lines.append(f"{DOFS[d].label:5s} fit (NRMSE): {fits}; residual sigma {est.residual_sigma:.4g} "
                     f"{DOFS[d].unit}; speeds {est.speed_range[0]:.3f}-{est.speed_range[1]:.3f} {DOFS[d].unit}")
    for d, runs in sorted(result.validation.items(), key=lambda kv: list(DOFS).index(kv[0])):
        held = ", ".join(f"{run} {v:.1f} %" for run, v in runs.items())
        lines.append(f"{DOFS[d].label:5s} held-out (NRMSE): {held}")
    tse = result.time_constant_se
    if not result.estimates:
        lines.append("thruster time constant: not estimated (nothing fitted)")
    elif tse is None:
        lines.append(f"thruster time constant: {result.time_constant:.3f} s (fixed)")
    elif result.lag_distinguishable():
        lines.append(f"thruster time constant: {result.time_constant:.3f} s +- {tse:.3f} s (estimated; "
                     f"{result.settings.lag_z:g} se from zero)")
    else:
        lines.append(f"thruster time constant: not told from zero ({result.time_constant:.3f} +- {tse:.3f} s; "
                     f"the interval of {result.settings.lag_z:g} se includes 0): no lag reported")
    for run, c in _current_dict(result.currents, result.current_se).items():
        lines.append(f"current {run}: north {c['north']:+.4f} +- {c['north_se']:.4f}, east {c['east']:+.4f} "
                     f"+- {c['east_se']:.4f} m/s ({c['speed']:.3f} m/s towards {c['direction_deg']:.0f} deg)")
    for d, why in result.missing.items():
        lines.append(f"{DOFS[d].label:5s} NOT IDENTIFIED: {why}; missing "
                     f"{DOFS[d].linear}, {DOFS[d].added}, {DOFS[d].quadratic}")
    for d, why in result.unfit.items():
        lines.append(f"{DOFS[d].label:5s} UNFIT: {why}; not identified: "
                     f"{DOFS[d].linear}, {DOFS[d].added}, {DOFS[d].quadratic}")
    for note in result.notes:
        lines.append(f"note: {note}")
    if flagged:
        lines.append(f"verdict: UNFIT, {len(flagged)} coefficient(s) flagged ({', '.join(flagged)}); "
                     + ("coefficients.yaml loads only with --accept-flagged" if result.estimates
                        else "nothing fitted, no coefficients.yaml"))
    return "\n".join(lines)


def coefficients_yaml(result: IdentificationResult, prior: Mapping[str, float] | None = None,
                      name: str = "estimated") -> str:
    """A coefficients YAML of the same shape as ``config/coefficients_current.yaml``
    (``name``, ``coefficients``), plus ``standard_errors``. Coefficients not identified take
    the ``prior`` value (default current work) and are listed under ``not_identified``;
    ``params.load_coefficients`` loads the file."""
    import yaml

    prior = dict(prior) if prior is not None else reference_sets()["current"]
    coeffs, ses = result.coefficients(), result.standard_errors()
    table = {k: float(coeffs[k]) if coeffs[k] is not None else float(prior[k]) for k in HydroCoefficients.keys()}
    data: dict[str, Any] = {"name": name, "coefficients": table,
                            "standard_errors": {k: float(v) for k, v in ses.items() if v is not None}}
    missing = result.missing_coefficients()
    if missing:
        data["not_identified"] = missing
    poor = result.poorly_determined()
    if poor:
        data["poorly_determined"] = poor
    flagged = result.flagged()
    if flagged:
        data["flagged"] = flagged
    if result.unfit:
        data["unfit"] = {DOFS[d].label: why for d, why in result.unfit.items()}
    lag = _lag_dict(result)
    data["thruster_time_constant"] = float(lag.get("reported", result.time_constant))
    if result.time_constant_se is not None:
        data["thruster_time_constant_estimate"] = float(result.time_constant)
        data["thruster_time_constant_se"] = float(result.time_constant_se)
    head = ("# Hydrodynamic coefficients estimated by `g500 identify` (Eq. 12, bounded NLS).\n"
            "# Units as config/coefficients_current.yaml. standard_errors: 1 sigma.\n"
            "# Loads as a plant (g500 simulate --coefficients FILE) and as the controller's model\n"
            "# (VehicleParams.with_coefficients(params.load_coefficients(FILE))).\n")
    if missing:
        head += "# not_identified: not identified (no run excited them, or unfit); the values are the prior.\n"
    if flagged:
        head += ("# flagged: these coefficients are not trustworthy (why beside each); the file loads as a\n"
                 "# plant or model only with --accept-flagged (plant.accept_flagged: true in a scenario).\n")
    if result.lag_distinguishable() is False:
        head += "# thruster_time_constant: 0, the data cannot tell the estimated lag from zero.\n"
    return head + yaml.safe_dump(data, sort_keys=False)


def _segments(t: np.ndarray, vals: np.ndarray) -> list[tuple[float, float, float]]:
    """Runs of equal consecutive values: (t_start, t_end, value)."""
    if len(t) == 0:
        return []
    out = []
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or abs(vals[i] - vals[start]) > 1e-9:
            end = t[i] if i < len(t) else t[-1]
            out.append((float(t[start]), float(end), float(vals[start])))
            start = i
    return out


def _window(rec: DofRecord, pick: str, rank: int = 0) -> tuple[float, float, float] | None:
    """A plotting window around the ``rank``-th strongest positive/negative constant segment
    (plus the zero-thrust coast that follows)."""
    segs = _segments(rec.t_cmd, rec.tau_cmd)
    cand = [s for s in segs if (s[2] > 0 if pick == "pos" else s[2] < 0)]
    levels = sorted({round(abs(s[2]), 6) for s in cand}, reverse=True)
    if rank >= len(levels):
        return None
    lvl = levels[rank]
    for i, s in enumerate(segs):
        if s in cand and round(abs(s[2]), 6) == lvl:
            end = s[1]
            if i + 1 < len(segs) and abs(segs[i + 1][2] - (segs[i - 1][2] if i else 0.0)) < 1e-9:
                end = segs[i + 1][1]
            sp = s[2]
            if rec.setpoint_cmd is not None:
                j = int(np.searchsorted(rec.t_cmd, s[0], side="left"))
                sp = float(rec.setpoint_cmd[min(j, len(rec.t_cmd) - 1)])
            return (s[0] - 3.0, end, sp)
    return None


def _model_sets(result: IdentificationResult) -> dict[str, dict[str, float]]:
    ref = reference_sets()
    est = {k: (v if v is not None else ref["current"][k]) for k, v in result.coefficients().items()}
    return {"previous work": ref["previous"], "current work": ref["current"], "estimated": est}


def _sim_with(rec: DofRecord, coeffs: Mapping[str, float], vehicle: VehicleParams, y0: float,
              time_constant: float = 0.0, current: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    spec = DOFS[rec.dof]
    return simulate_dof(rec, rigid_inertia(vehicle, rec.dof) - coeffs[spec.added], coeffs[spec.linear],
                        coeffs[spec.quadratic], restoring_force(vehicle, rec.dof), y0,
                        time_constant=time_constant, current=current)


_STYLES = {"previous work": dict(color="tab:red", ls="--", lw=1.2),
           "current work": dict(color="tab:green", ls="-.", lw=1.2),
           "estimated": dict(color="tab:blue", ls="-", lw=1.4)}


class _Case:
    """One record drawn in a figure: fitted or held out, with its nuisance parameters and NRMSE."""

    def __init__(self, rec: DofRecord, held_out: bool, result: IdentificationResult) -> None:
        self.rec = rec
        self.held_out = held_out
        if held_out:
            self.y0 = result.validation_initial.get((rec.run, rec.dof), float(rec.y[0]))
            self.current = result.validation_currents.get(rec.run, (0.0, 0.0))
            self.nrmse = result.validation.get(rec.dof, {}).get(rec.run, math.nan)
        else:
            est = result.estimates.get(rec.dof)
            self.y0 = est.initial.get(rec.run, float(rec.y[0])) if est else float(rec.y[0])
            self.current = result.currents.get(rec.run, (0.0, 0.0))
            self.nrmse = est.fit_percent.get(rec.run, math.nan) if est else math.nan
        if rec.dof not in ("X", "Y"):
            self.current = (0.0, 0.0)

    @property
    def tag(self) -> str:
        return f"{'held out' if self.held_out else 'fitted'}, NRMSE {self.nrmse:.1f} %"


def _cases(result: IdentificationResult, dof: str, pair: str | None = None) -> list[_Case]:
    """The first fitted and the first held-out excited record of ``dof`` (of a run that also
    excites ``pair``, when given)."""
    out = []
    for held, recs in ((False, result.records), (True, result.validation_records)):
        runs_with_pair = {r.run for r in recs if r.excited and r.dof == pair} if pair else None
        for r in recs:
            if r.dof == dof and r.excited and (runs_with_pair is None or r.run in runs_with_pair):
                out.append(_Case(r, held, result))
                break
    return out


def _partner(result: IdentificationResult, case: _Case, dof: str) -> _Case | None:
    recs = result.validation_records if case.held_out else result.records
    rec = next((r for r in recs if r.run == case.rec.run and r.dof == dof and r.excited), None)
    return _Case(rec, case.held_out, result) if rec is not None else None


def write_figures(result: IdentificationResult, out: str | Path, vehicle: VehicleParams) -> list[str]:
    """Validation figures (Figs. 4-6): measured vs simulated with previous-work, current-work
    and estimated coefficients (with the run's estimated current and the thruster lag), a
    fitted run on the left and a held-out run on the right when there is one. Returns the
    files written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir = Path(out)
    sets = _model_sets(result)
    tc = result.time_constant
    written: list[str] = []

    def panel(ax, case: _Case, window: tuple[float, float] | None, ylabel: str, title: str) -> None:
        rec = case.rec
        m = np.ones(len(rec.t), bool) if window is None else (rec.t >= window[0]) & (rec.t <= window[1])
        t0 = rec.t[0]
        ax.plot(rec.t[m] - t0, rec.y[m], ".", color="0.4", ms=2, label="measured")
        for name, c in sets.items():
            ax.plot(rec.t[m] - t0, _sim_with(rec, c, vehicle, case.y0, tc, case.current)[m], label=name,
                    **_STYLES[name])
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title} ({case.tag})", fontsize=9)
        ax.grid(True, alpha=0.3)

    # Fig. 4: the zig-zag (surge + yaw) and its commanded wrench.
    cases = _cases(result, "X", pair="N")
    if cases:
        fig, axs = plt.subplots(3, len(cases), figsize=(9 * len(cases), 9), sharex="col", squeeze=False)
        for col, cx in enumerate(cases):
            cn = _partner(result, cx, "N")
            panel(axs[0, col], cx, None, "u [m/s]", f"(a) Surge, {cx.rec.run}")
            if cn is not None:
                panel(axs[1, col], cn, None, "r [rad/s]", "(b) Yaw rate")
            tcmd = cx.rec.t_cmd - cx.rec.t[0]
            axs[2, col].step(tcmd, cx.rec.tau_cmd, where="post", label="tau_X [N]")
            if cn is not None:
                axs[2, col].step(tcmd, cn.rec.tau_cmd * 10.0, where="post", label="10 x tau_N [N m]")
            axs[2, col].set_ylabel("thrust")
            axs[2, col].set_xlabel("t [s]")
            axs[2, col].set_title("(c) Commanded wrench from the thruster setpoints", fontsize=9)
            axs[2, col].legend(fontsize=8)
            axs[2, col].grid(True, alpha=0.3)
        axs[1, 0].legend(loc="best", fontsize=8)
        fig.tight_layout()
        f = outdir / "fig4_zigzag.png"
        fig.savefig(f, dpi=100)
        plt.close(fig)
        written.append(str(f))
    for dof, fname, picks, ylab, titles in (
            ("Y", "fig5_sway.png", (("pos", 0), ("neg", 0)), "v [m/s]", ("(a) Sway, right side", "(b) Sway, left side")),
            ("Z", "fig6_heave.png", (("pos", 1), ("pos", 0)), "w [m/s]", ("(a) Heave, down", "(b) Heave, down"))):
        cases = _cases(result, dof)
        if not cases:
            continue
        fig, axs = plt.subplots(len(picks), len(cases), figsize=(9 * len(cases), 7), squeeze=False)
        for col, case in enumerate(cases):
            rec = case.rec
            for row, ((pick, rank), title) in enumerate(zip(picks, titles)):
                w = _window(rec, pick, rank) or _window(rec, pick, 0)
                label = "" if not w else (f", setpoints {w[2]:+.2f}" if rec.setpoint_cmd is not None
                                          else f", tau = {w[2]:.1f} N")
                panel(axs[row, col], case, (w[0], w[1]) if w else None, ylab, f"{title}{label}, {rec.run}")
                axs[row, col].set_xlabel("t [s]")
        axs[0, 0].legend(loc="best", fontsize=8)
        fig.tight_layout()
        f = outdir / fname
        fig.savefig(f, dpi=100)
        plt.close(fig)
        written.append(str(f))
    return written


def write_outputs(result: IdentificationResult, out: str | Path, vehicle: VehicleParams,
                  truth: Mapping[str, float] | None = None, figures: bool = True,
                  flown: Mapping[str, Any] | None = None) -> list[str]:
    """coefficients.yaml, identification.json, table.txt and the figures in ``out`` (no
    coefficients.yaml and no figures when nothing could be fitted: every DOF unfit)."""
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    files = []
    stale = outdir / "coefficients.yaml"
    if result.estimates:
        stale.write_text(coefficients_yaml(result), encoding="utf-8")
        files.append(str(stale))
    else:                       # an earlier run's files must not pass for this one's
        for f in [stale, *outdir.glob("fig*_*.png")]:
            if f.exists():
                f.unlink()
    summ = summary(result, truth, flown)
    (outdir / "identification.json").write_text(json.dumps(json_safe(summ), indent=1), encoding="utf-8")
    files.append(str(outdir / "identification.json"))
    (outdir / "table.txt").write_text(format_table(result, truth) + "\n", encoding="utf-8")
    files.append(str(outdir / "table.txt"))
    if figures and result.estimates:
        files += write_figures(result, outdir, vehicle)
    return files
