"""What happened during a trial, from per-sample or per-record series: waypoint arrivals and
turns, the intervals where something other than autonomy drove (``interruptions``), the
navigation gaps beyond the bridge's timeout, and one line describing an interval.

The rules are in :mod:`g500_onshore.trials.analysis` ("What happened", "Navigation gaps").
Times in: bag times; out: seconds relative to ``t0``.
"""
from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

__all__ = ["waypoint_events", "intervals", "interruptions", "navigation_gaps", "describe_interval"]


def waypoint_events(t: np.ndarray, phase: np.ndarray, active: np.ndarray, t0: float) -> list[dict]:
    """Waypoint arrivals (entering the sphere: phase -> turning/done) and turn durations."""
    out: list[dict] = []
    cur: dict | None = None
    prev_phase = ""
    for ti, ph, wp in zip(t.tolist(), phase.tolist(), active.tolist()):
        if ph in ("turning", "done") and prev_phase not in ("turning", "done"):
            cur = {"waypoint": int(wp), "arrival": ti - t0, "turn_time": 0.0 if ph == "done" else None}
            out.append(cur)
        elif ph == "tracking" and prev_phase == "turning" and cur is not None and cur["turn_time"] is None:
            cur["turn_time"] = ti - t0 - cur["arrival"]
        if ph:
            prev_phase = ph
    return out


def intervals(t: np.ndarray, flag: np.ndarray, t0: float, max_gap: float = 1.0) -> list[list[float]]:
    """[start, end] (relative to t0) of runs where ``flag`` holds (split at gaps > max_gap)."""
    idx = np.flatnonzero(flag)
    if idx.size == 0:
        return []
    tt = t[idx]
    breaks = np.flatnonzero((np.diff(idx) > 1) | (np.diff(tt) > max_gap))
    starts = np.r_[0, breaks + 1]
    ends = np.r_[breaks, idx.size - 1]
    return [[float(tt[a] - t0), float(tt[b] - t0)] for a, b in zip(starts, ends)]


#: Progress driver (the bridge's command source) -> interruption kind.
#: An interruption without records: the bridge published no progress for longer than ``max_gap``.
SILENT = "bridge silent"

_INTERRUPTION_KINDS = {"safety": "safety stop", "stop": "operator stop", "joystick": "joystick override",
                       "idle": "autonomy off"}


def _kind(source: str, reason: str) -> str | None:
    kind = _INTERRUPTION_KINDS.get(source)
    if kind == "safety stop" and "supervisor" in reason and "abort" in reason:
        return "supervisor abort"
    if kind == "autonomy off" and reason in ("mission completed", ""):
        return None
    return kind


def interruptions(t: np.ndarray, source: np.ndarray, reason: np.ndarray, t0: float, t_start: float,
                  t_end: float = math.inf, max_gap: float = 1.0) -> list[dict[str, Any]]:
    """Intervals where something other than autonomy drove, from ``t_start`` to ``t_end`` (bag
    times; output relative to ``t0``), split at record gaps > ``max_gap`` (see the module text);
    a gap itself (no progress for longer than ``max_gap``: a bridge that crashed and was
    restarted, issue 21) is an interval of kind :data:`SILENT`."""
    out: list[dict[str, Any]] = []
    cur: dict[str, Any] | None = None
    last_t = -math.inf
    for ti, src, why in zip(t.tolist(), source.tolist(), reason.tolist()):
        if ti < t_start or ti > t_end:
            continue
        why = str(why or "")
        kind = _kind(str(getattr(src, "value", src)), why)     # a Driver or its text
        if cur is not None and (kind != cur["kind"] or ti - last_t > max_gap):
            cur["end"] = (ti if kind != cur["kind"] and ti - last_t <= max_gap else last_t) - t0
            cur["duration"] = cur["end"] - cur["start"]
            cur = None
        if ti - last_t > max_gap and math.isfinite(last_t):
            # no progress at all: the bridge was down (a crash and its restart) or cut off
            out.append({"kind": SILENT, "start": last_t - t0, "end": ti - t0, "duration": ti - last_t,
                        "reason": "no mission progress (the bridge was down or cut off)", "reasons": []})
        if kind is not None and cur is None:
            cur = {"kind": kind, "start": ti - t0, "end": ti - t0, "duration": 0.0, "reason": why, "reasons": []}
            out.append(cur)
        elif cur is not None and why and why != cur["reason"] and len(cur["reasons"]) < 5 \
                and _strip_numbers(why) not in {_strip_numbers(r) for r in [cur["reason"], *cur["reasons"]]}:
            cur["reasons"].append(why)
        last_t = ti
    if cur is not None:
        cur["end"] = last_t - t0
        cur["duration"] = cur["end"] - cur["start"]
    return out


def _strip_numbers(text: str) -> str:
    return re.sub(r"[-+]?\d+(\.\d+)?", "#", text)


def navigation_gaps(t: np.ndarray, timeout: float, t0: float, stamp: np.ndarray | None = None) -> list[dict[str, float]]:
    """Gaps between consecutive navigation messages longer than ``timeout`` [s] in bag time
    (relative to t0) and, when ``stamp`` is given, in their stamps too: a recorder that fell
    behind bunches bag times without navigation having stopped."""
    if t.size < 2:
        return []
    dt = np.diff(t)
    over = dt > timeout
    if stamp is not None and stamp.shape == t.shape:
        ds = np.diff(stamp)
        over &= ~np.isfinite(ds) | (ds > timeout)
    idx = np.flatnonzero(over)
    return [{"start": float(t[i] - t0), "end": float(t[i + 1] - t0), "duration": float(dt[i])} for i in idx]


def describe_interval(iv: dict[str, Any]) -> str:
    """One line: "safety stop 12.3-13.4 s (1.1 s): navigation stale (1.03 s > 1 s)"."""
    text = f"{iv['kind']} {iv['start']:.1f}-{iv['end']:.1f} s ({iv['duration']:.1f} s)"
    if iv.get("reason"):
        text += f": {iv['reason']}"
    if iv.get("reasons"):
        text += "; then " + "; ".join(iv["reasons"])
    return text
