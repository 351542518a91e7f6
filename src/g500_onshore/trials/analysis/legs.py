"""The active leg of each navigation sample (the rules in :mod:`g500_onshore.trials.analysis`:
"Active leg of each navigation sample", "Samples counted in Table 4").

With ``mission_progress`` records a sample takes the leg, phase, driver and psi_d of the
latest record at most :data:`PROGRESS_MAX_AGE` old; without them the legs are replayed with
the bridge's own :class:`~g500_onshore.gnc.guidance.PathGuidance` (Eq. 13-17) and the driver
comes from the setpoints' frame ids. :func:`one_series` adds the Eq. 16 cross-track error,
the yaw error and the samples Table 4 counts.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...geometry import cross_track_error, wrap_angle
from ...params import MissionSpec, load_controller, load_mission
from ..bagio import TELEOP_FRAMES, BagError, NavSeries, TrialData

__all__ = ["Legs", "Plan", "valid_mask", "legs_from_progress", "sources_from_setpoints", "mission_plan",
           "legs_from_replay", "one_series", "PROGRESS_MAX_AGE", "SETPOINT_MAX_AGE"]

PROGRESS_MAX_AGE = 1.0      # s: a progress record older than this gives no leg
SETPOINT_MAX_AGE = 1.0      # s: no setpoint this recent -> idle

#: (waypoints, acceptance radii, yaw tolerances, where they came from) of a replayed mission
Plan = tuple[list, list, list, str]


def valid_mask(nav: NavSeries, warnings: list[str], label: str) -> np.ndarray:
    ok = np.isfinite(nav.north) & np.isfinite(nav.east) & np.isfinite(nav.depth) & np.isfinite(nav.yaw)
    nonfinite = int((~ok).sum())
    if nonfinite:
        warnings.append(f"{label}: {nonfinite} samples with non-finite position/yaw excluded")
    zero = (nav.latitude == 0.0) & (nav.longitude == 0.0)
    if zero.all():
        if len(nav) and label == "navigation":
            warnings.append("navigation: latitude = longitude = 0 in every sample (global position not filled); "
                            "COLA2's invalid-navigation rule not applied")
    elif zero.any():
        warnings.append(f"{label}: {int(zero.sum())} samples marked invalid (latitude = longitude = 0) excluded")
        ok &= ~zero
    return ok


class Legs:
    """Per-sample leg, phase, who drove (source), psi_d and active waypoint of one position series."""

    def __init__(self, n: int) -> None:
        self.start = np.full((n, 3), np.nan)
        self.target = np.full((n, 3), np.nan)
        self.phase = np.full(n, "", dtype=object)
        self.source = np.full(n, "", dtype=object)
        self.psi_d = np.full(n, np.nan)
        self.active = np.full(n, -1, dtype=np.int64)


def legs_from_progress(data: TrialData, t: np.ndarray) -> Legs:
    pr = data.progress
    assert pr is not None
    legs = Legs(t.size)
    idx = np.searchsorted(pr.t, t, side="right") - 1
    ok = idx >= 0
    ok[ok] &= (t[ok] - pr.t[idx[ok]]) <= PROGRESS_MAX_AGE
    j = idx[ok]
    legs.start[ok] = pr.start[j]
    legs.target[ok] = pr.target[j]
    legs.phase[ok] = pr.phase[j]
    legs.source[ok] = pr.source[j]
    legs.psi_d[ok] = pr.psi_d[j]
    aw = pr.active_waypoint[j]
    legs.active[ok] = np.where(np.isfinite(aw), aw, -1).astype(np.int64)
    return legs


def sources_from_setpoints(data: TrialData, t: np.ndarray) -> np.ndarray:
    sp = data.setpoints
    if sp is None or len(sp) == 0:
        return np.full(t.size, "autonomy", dtype=object)
    idx = np.searchsorted(sp.t, t, side="right") - 1
    out = np.full(t.size, "idle", dtype=object)
    ok = idx >= 0
    ok[ok] &= (t[ok] - sp.t[idx[ok]]) <= SETPOINT_MAX_AGE
    teleop = np.array([f in TELEOP_FRAMES for f in sp.frame_id], dtype=bool)
    j = idx[ok]
    out[ok] = np.where(teleop[j], "joystick", "autonomy")
    return out


def mission_plan(mission: MissionSpec | None, data: TrialData) -> Plan:
    from ...gnc.coverage import mission_tolerances, mission_waypoints

    if mission is not None:
        wps = mission_waypoints(mission)
        radii, tols = mission_tolerances(mission)
        return wps, radii, tols, f"mission {mission.origin or '(given)'}"
    if data.waypoints is not None and len(data.waypoints) >= 2:
        default = load_mission()
        wps = [tuple(map(float, w)) for w in data.waypoints]
        return (wps, [default.acceptance_radius] * len(wps), [math.radians(default.yaw_tolerance_deg)] * len(wps),
                "the bag's path topic (default radii/tolerances)")
    raise BagError("the bag has no mission_progress and no path topic: pass --mission FILE (the mission flown) "
                   "so the active leg can be replayed")


def legs_from_replay(data: TrialData, t: np.ndarray, n: np.ndarray, e: np.ndarray, d: np.ndarray,
                      psi: np.ndarray, valid: np.ndarray, plan: Plan) -> Legs:
    from ...gnc.guidance import PathGuidance

    wps, radii, tols, _ = plan
    legs = Legs(t.size)
    source = sources_from_setpoints(data, t)
    legs.source[:] = source
    auto = np.flatnonzero(valid & (source == "autonomy"))
    if auto.size == 0:
        return legs
    g = PathGuidance(wps, load_controller().los, radii, tols)
    first = int(auto[0])
    g.start((float(n[first]), float(e[first]), float(d[first])), float(t[first]))
    done = False
    for i in np.flatnonzero(valid)[np.flatnonzero(valid) >= first]:
        if done:
            legs.phase[i] = "done"
            legs.source[i] = "idle"
            continue
        out = g.update(float(t[i]), float(n[i]), float(e[i]), float(d[i]), float(psi[i]))
        legs.start[i] = out.start
        legs.target[i] = out.target
        legs.phase[i] = out.phase
        legs.psi_d[i] = out.psi_d
        legs.active[i] = out.active_waypoint
        if out.phase == "done":
            done = True
            legs.source[i] = "idle"
    return legs


def _rows(legs: Legs, keep: np.ndarray) -> Legs:
    out = Legs(int(keep.sum()))
    for k in ("start", "target", "phase", "source", "psi_d", "active"):
        setattr(out, k, getattr(legs, k)[keep])
    return out


def one_series(data: TrialData, nav: NavSeries, label: str, plan: Any, warnings: list[str],
                include_turning: bool, history: tuple[TrialData, NavSeries] | None = None) -> dict[str, Any]:
    """Legs, cross-track and yaw errors and the counted samples of one position series.
    ``history``: (the whole trial, its series of this stream) when ``nav`` is a time window
    of it (:mod:`.window`): a replay then runs on the whole series from the mission start, and
    the window's rows are taken from it."""
    valid = valid_mask(nav, warnings, label)
    t = nav.t
    if data.progress is not None and len(data.progress):
        legs = legs_from_progress(data, t)
    elif history is not None and len(t):
        hd, hn = history
        hv = valid_mask(hn, [], label)
        full = legs_from_replay(hd, hn.t, hn.north, hn.east, hn.depth, hn.yaw, hv, plan)
        legs = _rows(full, (hn.t >= t[0]) & (hn.t <= t[-1]))
        if len(legs.phase) != len(t):
            raise BagError(f"{label}: the window's samples do not match the whole series")
    else:
        legs = legs_from_replay(data, t, nav.north, nav.east, nav.depth, nav.yaw, valid, plan)
    err = cross_track_error(nav.north, nav.east, legs.start, legs.target)
    phases = ("tracking", "turning") if include_turning else ("tracking",)
    counted = valid & (legs.source == "autonomy") & np.isin(legs.phase, phases) & np.isfinite(err)
    yaw_err = wrap_angle(nav.yaw - legs.psi_d)
    return {"valid": valid, "legs": legs, "e": err, "counted": counted, "yaw_err": yaw_err}
