"""Is a run an identification experiment? The excitation check before the fit (issue 22).

The article's runs (Section 2.3) hold constant thruster setpoints of 0.25-1.00 in one DOF at a
time, each long enough for the speed to settle, with zero-thrust coasts between them (the
zig-zag switches the yaw moment while the surge thrust holds). A closed-loop mission changes
every thruster at every control cycle: the velocities then follow the commands through the
controller, and a fit of Eq. 12 on such data returns numbers that look precise and are not
(issue 22: Y_|v|v -329 for -486, a 0.2 s lag for a plant without one).

The test, per run and excited DOF (a :class:`DofRecord` with ``excited``), on the recorded
commanded wrench (tau = T f of each setpoint message):

* *holds*: the stretches where the commanded wrench of every DOF the run excites stays
  constant for at least ``min_hold`` seconds; they must cover at least ``min_hold_fraction``
  of the run;
* *steps*: a change of this DOF's wrench (by its :attr:`DofSpec.threshold`) into a hold, with
  no other excited DOF of the run changing at the same message (one DOF at a time); the run
  needs at least one.

Then per DOF, over its runs that pass: at least ``min_levels`` distinct non-zero held levels
(two speeds, or both signs, separate the linear from the quadratic damping) and a held
thruster setpoint of at least ``min_setpoint`` in magnitude (the article's 0.25). Thresholds:
``config/identification.yaml``. A run that fails is left out of the fit, named with its
reason; a DOF with no run left is *unfit* (``g500 identify`` exits 3).

Nothing here imports rospy.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from .model import DOFS, DofRecord

__all__ = ["ExcitationCheck", "RunExcitation", "check_excitation", "ARTICLE_RUNS"]

#: what the article's runs are, quoted in every unfit reason
ARTICLE_RUNS = "the article's runs hold setpoint steps of 0.25-1.00 in one DOF at a time"


@dataclass(frozen=True)
class RunExcitation:
    """One run's excitation of one DOF: the fraction of the run in holds, the single-DOF
    steps into holds, the distinct held levels (wrench units) and the largest held |setpoint|."""

    run: str
    dof: str
    hold_fraction: float
    steps: int
    levels: tuple[float, ...]
    max_setpoint: float | None
    reason: str | None          # None: the run passes for this DOF


@dataclass
class ExcitationCheck:
    """The verdict on a set of records: per (run, DOF) and per DOF (``unfit``: DOF -> reason)."""

    runs: dict[tuple[str, str], RunExcitation] = field(default_factory=dict)
    unfit: dict[str, str] = field(default_factory=dict)

    def passes(self, rec: DofRecord) -> bool:
        r = self.runs.get((rec.run, rec.dof))
        return rec.dof not in self.unfit and (r is None or r.reason is None)

    def left_out(self) -> list[str]:
        """Runs left out of a DOF that stays identified (one line each)."""
        return [f"{r.run} left out of {DOFS[r.dof].label}: {r.reason}" for r in self.runs.values()
                if r.reason is not None and r.dof not in self.unfit]


def _segments(t: np.ndarray, w: np.ndarray, tol: np.ndarray) -> list[tuple[int, int, float]]:
    """Stretches of constant commanded wrench: (first message, end message (excl.), duration [s])."""
    n = len(t)
    if n == 0:
        return []
    change = np.any(np.abs(np.diff(w, axis=0)) > tol[None, :], axis=1) if n > 1 else np.zeros(0, bool)
    starts = np.concatenate(([0], np.flatnonzero(change) + 1))
    ends = np.concatenate((starts[1:], [n]))
    dt = float(np.median(np.diff(t))) if n > 1 else 0.0
    out = []
    for a, b in zip(starts, ends):
        stop = t[b] if b < n else t[-1] + dt
        out.append((int(a), int(b), float(stop - t[a])))
    return out


def _run_check(recs: Sequence[DofRecord], min_hold: float) -> dict[str, tuple[float, int, list[float], float | None]]:
    """Per excited DOF of one run: (hold fraction, single-DOF steps, held non-zero levels, max held |setpoint|)."""
    base = recs[0]
    t = np.asarray(base.t_cmd, dtype=float)
    usable = [r for r in recs if len(r.tau_cmd) == len(t)]
    if len(t) < 2 or not usable:
        return {r.dof: (0.0, 0, [], None) for r in recs}
    w = np.column_stack([np.asarray(r.tau_cmd, dtype=float) for r in usable])
    thr = np.array([DOFS[r.dof].threshold for r in usable])
    segs = _segments(t, w, 0.01 * thr)
    span = float(t[-1] - t[0]) + (float(np.median(np.diff(t))))
    held = [s for s in segs if s[2] >= min_hold]
    frac = sum(s[2] for s in held) / span if span > 0 else 0.0
    out: dict[str, tuple[float, int, list[float], float | None]] = {}
    for j, rec in enumerate(usable):
        steps, levels, sp = 0, [], None
        for k, (a, b, dur) in enumerate(segs):
            if dur < min_hold:
                continue
            lvl = float(w[a, j])
            if abs(lvl) >= thr[j]:
                levels.append(lvl)
                if rec.setpoint_cmd is not None and len(rec.setpoint_cmd) == len(t):
                    s = float(np.max(np.abs(rec.setpoint_cmd[a:b])))
                    sp = s if sp is None else max(sp, s)
            if k == 0:
                continue
            dw = np.abs(w[a] - w[a - 1])
            if dw[j] >= thr[j] and all(dw[i] < thr[i] for i in range(len(usable)) if i != j):
                steps += 1
        out[rec.dof] = (frac, steps, levels, sp)
    for r in recs:
        out.setdefault(r.dof, (0.0, 0, [], None))
    return out


def check_excitation(records: Sequence[DofRecord], min_hold: float = 3.0, min_hold_fraction: float = 0.5,
                     min_levels: int = 2, min_setpoint: float = 0.25) -> ExcitationCheck:
    """The check of the module docstring on the excited records (drift records are not judged)."""
    res = ExcitationCheck()
    by_run: dict[str, list[DofRecord]] = {}
    for r in records:
        if r.excited:
            by_run.setdefault(r.run, []).append(r)
    for run, recs in by_run.items():
        for dof, (frac, steps, levels, sp) in _run_check(recs, min_hold).items():
            label = DOFS[dof].label
            if frac < min_hold_fraction:
                why = (f"the commanded thrust holds a level for {min_hold:g} s or more during only "
                       f"{100 * frac:.0f} % of the run (at least {100 * min_hold_fraction:.0f} % needed; "
                       f"closed-loop control changes it every cycle)")
            elif steps == 0:
                why = f"no step of the {label} thrust alone (every change moves another DOF too)"
            else:
                why = None
            thr = DOFS[dof].threshold
            lv = tuple(sorted({round(v / thr) * thr for v in levels}))
            res.runs[(run, dof)] = RunExcitation(run, dof, frac, steps, lv, sp, why)
    for dof in DOFS:
        mine = [r for r in res.runs.values() if r.dof == dof]
        if not mine:
            continue
        good = [r for r in mine if r.reason is None]
        label = DOFS[dof].label
        if not good:
            res.unfit[dof] = "; ".join(f"{r.run}: {r.reason}" for r in mine) + f" ({ARTICLE_RUNS})"
            continue
        levels = {v for r in good for v in r.levels}
        sps = [r.max_setpoint for r in good if r.max_setpoint is not None]
        if len(levels) < min_levels:
            res.unfit[dof] = (f"{len(levels)} distinct held {label} thrust level(s), {min_levels} needed to "
                              f"separate linear from quadratic damping ({ARTICLE_RUNS})")
        elif sps and max(sps) < min_setpoint:
            res.unfit[dof] = (f"the largest held {label} setpoint is {max(sps):.2f}, below {min_setpoint:.2f} "
                              f"({ARTICLE_RUNS})")
    return res


def check_with(records: Sequence[DofRecord], settings: Mapping[str, float] | object) -> ExcitationCheck:
    """:func:`check_excitation` with the thresholds of a :class:`~.fit.FitSettings`."""
    g = (lambda k: settings[k]) if isinstance(settings, Mapping) else (lambda k: getattr(settings, k))
    return check_excitation(records, float(g("min_hold")), float(g("min_hold_fraction")), int(g("min_levels")),
                            float(g("min_setpoint")))
