"""A time window of a trial (``g500 analyse --from T0 --to T1``).

``T0``/``T1`` are seconds from the bag start, the first navigation message's bag time (the
time origin of every figure of the report). :func:`window_trial` keeps the messages of every
stream whose bag time lies in ``[start + T0, start + T1]``; the analysis of the window then
counts only those (Table 4, mission timing, saturation, interruptions), and its times still
count from the whole bag's start. A replayed leg sequence (a bag without progress, or
``--mission``) starts at the window's first sample under autonomy, from the mission's first
waypoint, as a recording that started there would.

Nothing here imports rospy.
"""
from __future__ import annotations

import math
from dataclasses import fields, is_dataclass, replace
from typing import Any

import numpy as np

from ..bagio import BagError, TrialData

__all__ = ["window_trial"]


def _cut(series: Any, lo: float, hi: float) -> Any:
    """The series' rows with bag time in [lo, hi] (every array or list as long as ``t``)."""
    if series is None or not is_dataclass(series):
        return series
    t = np.asarray(series.t, dtype=float)
    keep = (t >= lo) & (t <= hi)
    idx = np.flatnonzero(keep)
    changes: dict[str, Any] = {}
    for f in fields(series):
        v = getattr(series, f.name)
        if isinstance(v, np.ndarray) and v.ndim >= 1 and len(v) == len(t):
            changes[f.name] = v[keep]
        elif isinstance(v, list) and len(v) == len(t) and len(t):
            changes[f.name] = [v[i] for i in idx]
    return replace(series, **changes)


def window_trial(data: TrialData, t_from: float | None = None, t_to: float | None = None) -> tuple[TrialData, float]:
    """(the trial restricted to [t_from, t_to] s from its start, the start's bag time).

    Raises BagError when the window is empty or reversed (the message names the bag's span)."""
    nav = data.navigation
    if len(nav) == 0:
        raise BagError(f"bag {data.path}: no navigation samples to analyse")
    start = float(nav.t[0])
    span = float(nav.t[-1]) - start
    a = 0.0 if t_from is None else float(t_from)
    b = math.inf if t_to is None else float(t_to)
    if not (math.isfinite(a) and (math.isfinite(b) or t_to is None)) or a < 0 or b <= a:
        raise BagError(f"time window --from {t_from} --to {t_to}: needs 0 <= FROM < TO [s from the bag start]")
    lo, hi = start + a, start + b
    out = replace(data, **{f.name: _cut(getattr(data, f.name), lo, hi) for f in fields(data)
                           if f.name in ("navigation", "ground_truth", "setpoints", "progress", "cross_track",
                                         "desired_yaw", "joy")})
    if len(out.navigation) == 0:
        raise BagError(f"bag {data.path}: no navigation in the window {a:g}-{b:g} s; the bag's navigation spans "
                       f"0-{span:.1f} s from its start")
    shown = f"{a:g}-{b:g}" if math.isfinite(b) else f"{a:g}-end ({span:.1f})"
    out = replace(out, warnings=[*data.warnings, f"time window {shown} s from the bag start (its first navigation "
                                                 f"message): {len(out.navigation)} of {len(nav)} navigation samples"])
    return out, start


def analyse_window(data: TrialData, mission: Any = None, *, replay: bool = False, t_from: float | None = None,
                   t_to: float | None = None) -> dict[str, Any]:
    """``g500 analyse``'s analysis of one trial: ``mission`` replayed over the bag's own
    progress when ``replay`` (``--mission``), within the window ``t_from``-``t_to`` s from
    the bag start (``--from``/``--to``); the result's ``window`` says which (None: whole bag)."""
    from .trial import analyse_trial

    if t_from is None and t_to is None:
        res = analyse_trial(data, mission, replay=replay)
        res["window"] = None
        return res
    cut, start = window_trial(data, t_from, t_to)
    res = analyse_trial(cut, mission, replay=replay, t0=start, history=data)
    res["window"] = {"from": 0.0 if t_from is None else float(t_from), "to": None if t_to is None else float(t_to)}
    return res
