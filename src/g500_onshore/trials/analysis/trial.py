"""The indicators of one trial bag: :func:`analyse_trial` (the rules are in
:mod:`g500_onshore.trials.analysis`) and :func:`metrics`.

Sections of the result, in order: cross-track error (Table 4, Eq. 16; headline, ``nav_*``,
``truth_*``, ``tracking_*``), yaw error, mission timing and waypoints, depth error, coverage
completeness, thrusters, the navigation stream's health, what happened (interruptions,
navigation gaps, joystick time), the bag itself, and the figure ``"series"``.
"""
from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from ...params import MissionSpec, parse_mission
from ..bagio import TELEOP_FRAMES, BagError, NavSeries, TrialData
from ..indicators import ARTICLE_TABLE4, DEPTH_REACHED_TOLERANCE, depth_indicators, table4
from .coverage import coverage_completeness, coverage_rectangle
from .events import describe_interval, interruptions, intervals, navigation_gaps, waypoint_events
from ...geometry import wrap_angle
from .legs import Plan, mission_plan, one_series

__all__ = ["analyse_trial", "metrics", "indicators", "SATURATION_LEVEL"]

SATURATION_LEVEL = 0.999


def indicators(err: np.ndarray) -> dict[str, float]:
    """Table 4's RMSE, MAE, SD (population) and max |e| of an error series, with its count."""
    x = np.asarray(err, dtype=float).ravel()
    return table4(x[np.isfinite(x)])


def analyse_trial(data: TrialData, mission: MissionSpec | None = None, *, include_turning: bool = True,
                  depth_tolerance: float = DEPTH_REACHED_TOLERANCE, gap_threshold: float = 0.5,
                  nav_timeout: float | None = None, replay: bool = False,
                  t0: float | None = None, history: TrialData | None = None) -> dict[str, Any]:
    """Indicators and figure series of a trial (rules in :mod:`g500_onshore.trials.analysis`).

    ``nav_timeout``: the bridge's navigation timeout [s] that a listed navigation gap exceeds
    (None: ``config/bridge.yaml``'s).

    ``mission``: needed for coverage completeness and, when the bag has no progress records,
    for the offline leg replay; when it is None, the mission the bag recorded on its mission
    topic (bridge and simulator bags) is used. ``replay`` (``g500 analyse --mission``): the
    legs, phases and mission timing are replayed from ``mission`` even when the bag has
    progress records (those then give only the interruptions); the result says so.
    ``t0``: the bag time that output times count from (default: the first navigation
    message's; :func:`~.window.window_trial` keeps the whole bag's). ``history``: the whole
    trial when ``data`` is a time window of it (a replay then runs from the mission start on
    the whole trial). Returns a flat dict of indicators plus ``"series"``.
    """
    nav = data.navigation
    if len(nav) == 0:
        raise BagError(f"bag {data.path}: no navigation samples to analyse")
    warnings = list(data.warnings)
    full = data
    if replay:
        if mission is None:
            raise ValueError("replay needs the mission to replay")
        from dataclasses import replace as _replace

        if data.progress is not None and len(data.progress):
            warnings.append(f"legs replayed from the given mission ({mission.origin or 'given'}) with the bridge's "
                            f"switching logic; the bag's own mission progress ({len(data.progress)} records) is "
                            f"used only for interruptions")
        data = _replace(data, progress=None, mission_json=None)
        if history is not None:
            history = _replace(history, progress=None, mission_json=None)
    mission_source = "given" if mission is not None else "none"
    if mission is None and data.mission_json:
        try:
            mission = parse_mission(json.loads(data.mission_json), origin=f"{data.path} (mission topic)")
            mission_source = "bag"
        except (ValueError, TypeError) as exc:   # ParameterError and JSON errors are ValueErrors
            warnings.append(f"the bag's recorded mission is unusable ({exc}); analysed without it")
    has_progress = data.progress is not None and len(data.progress) > 0
    plan = None
    if not has_progress:
        plan = mission_plan(mission, data)
    t0 = float(nav.t[0]) if t0 is None else float(t0)

    hist = (history, history.navigation) if history is not None else None
    nv = one_series(data, nav, "navigation", plan, warnings, include_turning, hist)
    gt = data.ground_truth if data.ground_truth is not None and len(data.ground_truth) else None
    hist_gt = (history, history.ground_truth) if history is not None and history.ground_truth is not None else None
    tv = one_series(data, gt, "ground_truth", plan, warnings, include_turning, hist_gt) if gt is not None else None

    res = _cross_track_figures(nv, tv, include_turning)
    res["leg_source"] = "mission_progress" if has_progress else f"replay of {plan[3]}"  # type: ignore[index]
    if replay:
        res["leg_source"] += " (given with --mission: overrides the bag's own mission and progress)"
    res["mission_source"] = mission_source
    res.update(_yaw_figures(nv, nav))
    timing, (t_start, t_end, started) = _mission_timing(data, nav, nv["legs"], plan, t0)
    res.update(timing)

    # which position is "actual" (truth when present)
    act = gt if gt is not None else nav
    act_s = tv if tv is not None else nv
    in_mission = (act.t >= t_start) & (act.t <= t_end) & act_s["valid"] if started else act_s["valid"]
    res.update(_depth_figures(act, act_s, t0, depth_tolerance))

    cov = mission.coverage if mission is not None else None
    if cov is not None:
        res["coverage_completeness"] = coverage_completeness(cov, act.north[in_mission], act.east[in_mission])
        res["coverage_radius"] = cov.radius
    else:
        res["coverage_completeness"] = None

    thrusters, teleop_sp = _thruster_figures(full, t_start, t_end, started)
    res.update(thrusters)
    res.update(_stream_health(nav, nv["valid"], gap_threshold))
    # a mission that did not complete: what stopped it (e.g. a latched safety stop) runs on
    # past the last autonomy record, to the end of the bag
    t_what = t_end if timing["completed"] else math.inf
    res.update(_what_happened(full, t0, t_start, t_what, started, teleop_sp, nav_timeout, warnings))

    res.update({"bag": data.path, "navigation_topic": data.navigation_topic, "t0_abs": t0,
                "duration": float(nav.t[-1] - nav.t[0]), "messages": data.messages, "recovered": data.recovered,
                "has_ground_truth": gt is not None, "warnings": warnings,
                "article_table4": dict(ARTICLE_TABLE4)})
    res["series"] = _series(data, mission, plan, nv, tv, t0)
    return res


def metrics(result: dict[str, Any]) -> dict[str, Any]:
    """The indicators of :func:`analyse_trial` without the figure series (JSON-ready)."""
    return {k: v for k, v in result.items() if k != "series"}


# --------------------------------------------------------------------------- the sections

def _cross_track_figures(nv: dict[str, Any], tv: dict[str, Any] | None, include_turning: bool) -> dict[str, Any]:
    """Table 4 of the cross-track error: the headline (truth when present), ``nav_*``,
    ``truth_*`` and the tracking-only ``tracking_*``."""
    res: dict[str, Any] = {}
    nav_ind = indicators(nv["e"][nv["counted"]])
    if tv is not None:
        truth_ind = indicators(tv["e"][tv["counted"]])
        res.update(truth_ind)
        res["basis"] = "ground_truth"
    else:
        truth_ind = None
        res.update(nav_ind)
        res["basis"] = "navigation"
    for k, v in nav_ind.items():
        res[f"nav_{k}"] = v
    if truth_ind is not None:
        for k, v in truth_ind.items():
            res[f"truth_{k}"] = v
    head = tv if tv is not None else nv
    tr_only = head["counted"] & (head["legs"].phase == "tracking")
    for k, v in indicators(head["e"][tr_only]).items():
        res[f"tracking_{k}"] = v
    res["include_turning"] = include_turning
    return res


#: below this speed over ground [m/s] the course over ground is not told (its noise dominates)
_COURSE_MIN_SPEED = 0.1


def _yaw_figures(nv: dict[str, Any], nav: NavSeries) -> dict[str, Any]:
    """Yaw error (psi - psi_d) over the counted navigation samples, and over autonomy samples;
    on the legs alone (tracking phase, the turns left out) the yaw error and the course error:
    the course over ground chi = psi + atan2(v, u) (u, v the DVL's velocity over ground) minus
    psi_d. In a current the heading crabs into it by beta = chi - psi, so that the course, not
    the heading, follows psi_d: there the yaw error is about the crab angle and the course
    error is small (issue 22: the harsh run's yaw error is the crab, not a tracking fault)."""
    legs = nv["legs"]
    ye = nv["yaw_err"]
    auto = nv["valid"] & (legs.source == "autonomy") & np.isfinite(ye)
    yi = indicators(np.degrees(ye[nv["counted"] & np.isfinite(ye)]))
    ya = indicators(np.degrees(ye[auto]))
    tracking = nv["counted"] & (legs.phase == "tracking") & np.isfinite(ye)
    yt = indicators(np.degrees(ye[tracking]))
    moving = tracking & (np.hypot(nav.u, nav.v) > _COURSE_MIN_SPEED)
    course_err = wrap_angle(nav.yaw[moving] + np.arctan2(nav.v[moving], nav.u[moving]) - legs.psi_d[moving])
    ct = indicators(np.degrees(course_err[np.isfinite(course_err)]))
    return {"yaw_rmse_deg": yi["rmse"], "yaw_mae_deg": yi["mae"], "yaw_sd_deg": yi["sd"],
            "yaw_max_abs_deg": yi["max_abs"], "yaw_rmse_deg_all_phases": ya["rmse"],
            "yaw_rmse_deg_tracking": yt["rmse"], "course_rmse_deg_tracking": ct["rmse"]}


def _mission_timing(data: TrialData, nav: NavSeries, legs: Any, plan: Plan | None,
                    t0: float) -> tuple[dict[str, Any], tuple[float, float, bool]]:
    """Mission timing and waypoint events (from the progress records themselves when present),
    and (start, end, started?) in bag time."""
    pr = data.progress
    if pr is not None and len(pr):
        ev_t, ev_phase, ev_wp, ev_source = pr.t, pr.phase, np.where(np.isfinite(pr.active_waypoint),
                                                                    pr.active_waypoint, -1).astype(int), pr.source
        ev_done = (ev_phase == "done") | (pr.mission_state == "completed")
        n_wp = int(np.nanmax(pr.n_waypoints)) if np.isfinite(pr.n_waypoints).any() else None
    else:
        ev_t, ev_phase, ev_wp, ev_source = nav.t, legs.phase, legs.active, legs.source
        ev_done = ev_phase == "done"
        n_wp = len(plan[0])  # type: ignore[index]
    auto_ev = np.flatnonzero(ev_source == "autonomy")
    done_ev = np.flatnonzero(ev_done)
    if auto_ev.size:
        t_start = float(ev_t[auto_ev[0]])
        after = done_ev[done_ev >= auto_ev[0]] if done_ev.size else done_ev
        t_end = float(ev_t[after[0]]) if after.size else float(ev_t[auto_ev[-1]])
        completed = bool(after.size)
    else:
        t_start = t_end = math.nan
        completed = False
    events = waypoint_events(ev_t, ev_phase, ev_wp, t0)
    arrived = [e["waypoint"] for e in events if e["waypoint"] >= 0]
    if completed and n_wp:
        reached = n_wp
    elif auto_ev.size:
        reached = 1 + max(arrived, default=0)     # the start waypoint, then each arrival
    else:
        reached = 0
    res: dict[str, Any] = {"completed": completed, "mission_time": t_end - t_start, "mission_start": t_start - t0,
                           "mission_end": t_end - t0, "n_waypoints": n_wp,
                           "waypoints_reached": reached,
                           "turn_time_total": float(sum(e["turn_time"] or 0.0 for e in events)),
                           "waypoint_events": events}
    if pr is not None and len(pr):
        aborted = np.flatnonzero((pr.mission_state == "aborted") | (pr.source == "safety"))
        if aborted.size:
            res["abort_reasons"] = sorted({str(r) for r in pr.reason[aborted] if r})
    return res, (t_start, t_end, bool(auto_ev.size))


def _depth_figures(act: NavSeries, act_s: dict[str, Any], t0: float, depth_tolerance: float) -> dict[str, Any]:
    """Depth error after first reaching the mission depth (``trials/indicators.py``)."""
    al = act_s["legs"]
    derr = act.depth - al.target[:, 2]
    dmask = act_s["valid"] & (al.source == "autonomy") & np.isfinite(derr)
    res = dict(depth_indicators(act.t[dmask] - t0, derr[dmask], depth_tolerance))
    if res["depth_reached"]:
        tail = derr[dmask][np.flatnonzero(np.abs(derr[dmask]) <= depth_tolerance)[0]:]
        res["depth_max_abs"] = float(np.max(np.abs(tail)))
    else:
        res["depth_max_abs"] = math.nan
    return res


def _thruster_figures(data: TrialData, t_start: float, t_end: float,
                      started: bool) -> tuple[dict[str, Any], np.ndarray]:
    """Saturation share, setpoint rate and frames; and which setpoint messages were teleoperation."""
    res: dict[str, Any] = {}
    sp = data.setpoints
    if sp is not None and len(sp):
        teleop_sp = np.array([f in TELEOP_FRAMES for f in sp.frame_id], dtype=bool)
        window = (sp.t >= t_start) & (sp.t <= t_end) if started else np.ones(len(sp), bool)
        a = window & ~teleop_sp
        vals = np.nan_to_num(np.abs(sp.values), nan=0.0)
        sat = np.any(vals >= SATURATION_LEVEL, axis=1)
        res["saturation_share"] = float(np.mean(sat[a])) if a.any() else math.nan
        res["setpoint_rate_hz"] = float((len(sp) - 1) / (sp.t[-1] - sp.t[0])) if len(sp) > 1 and sp.t[-1] > sp.t[0] else math.nan
        res["setpoint_frames"] = sorted({str(f) for f in sp.frame_id})
    else:
        res["saturation_share"] = None
        teleop_sp = np.zeros(0, bool)
    pr = data.progress
    if pr is not None and len(pr):
        pa = pr.source == "autonomy"
        res["progress_saturated_share"] = float(np.mean(pr.saturated[pa])) if pa.any() else math.nan
    return res, teleop_sp


def _stream_health(nav: NavSeries, valid: np.ndarray, gap_threshold: float) -> dict[str, Any]:
    """The navigation stream: rate, gaps, order, latency (bag time - stamp), invalid samples."""
    dt = np.diff(nav.t)
    ds = np.diff(nav.stamp)
    lat = nav.t - nav.stamp
    return {"nav_messages": len(nav),
            "nav_rate_hz": float(dt.size / (nav.t[-1] - nav.t[0])) if dt.size and nav.t[-1] > nav.t[0] else math.nan,
            "nav_max_gap": float(dt.max()) if dt.size else math.nan,
            "nav_gaps_over": int(np.sum(dt > gap_threshold)),
            "nav_gap_threshold": gap_threshold,
            "nav_out_of_order": int(np.sum(ds <= 0)),
            "nav_latency_median": float(np.median(lat)) if lat.size else math.nan,
            "nav_invalid": int((~valid).sum())}


def _what_happened(data: TrialData, t0: float, t_start: float, t_end: float, started: bool, teleop_sp: np.ndarray,
                   nav_timeout: float | None, warnings: list[str]) -> dict[str, Any]:
    """Interruptions of autonomy, navigation gaps beyond the bridge's timeout (each also a
    warning), and the joystick override intervals."""
    if nav_timeout is None:
        from ...params.bridge import load_bridge

        nav_timeout = load_bridge().arbiter.nav_timeout
    res: dict[str, Any] = {}
    nav, pr, sp = data.navigation, data.progress, data.setpoints
    has_progress = pr is not None and len(pr) > 0
    if has_progress and started:
        res["interruptions"] = interruptions(pr.t, pr.source, pr.reason, t0, t_start, t_end)
    elif sp is not None and len(sp) and started:
        res["interruptions"] = [{"kind": "joystick override", "start": a, "end": b, "duration": b - a,
                                 "reason": "setpoints with a teleoperation frame id", "reasons": []}
                                for a, b in intervals(sp.t, teleop_sp, t0)]
    else:
        res["interruptions"] = []
    res["nav_timeout"] = float(nav_timeout)
    res["nav_gaps"] = navigation_gaps(nav.t, float(nav_timeout), t0, nav.stamp)
    counts: dict[str, int] = {}
    for iv in res["interruptions"]:
        counts[iv["kind"]] = counts.get(iv["kind"], 0) + 1
        warnings.append(describe_interval(iv))
    res["interruption_counts"] = counts
    for g in res["nav_gaps"]:
        warnings.append(f"navigation gap {g['start']:.1f}-{g['end']:.1f} s ({g['duration']:.2f} s > the bridge's "
                        f"navigation timeout {nav_timeout:g} s) on {data.navigation_topic or 'the navigation topic'}")
    if has_progress:
        res["joystick_intervals"] = intervals(pr.t, pr.source == "joystick", t0)
    elif sp is not None and len(sp):
        res["joystick_intervals"] = intervals(sp.t, teleop_sp, t0)
    else:
        res["joystick_intervals"] = []
    res["joystick_time"] = float(sum(b - a for a, b in res["joystick_intervals"]))
    return res


def _series(data: TrialData, mission: MissionSpec | None, plan: Plan | None, nv: dict[str, Any],
            tv: dict[str, Any] | None, t0: float) -> dict[str, Any]:
    """The figure series of ``report.py`` (NumPy arrays, times relative to ``t0``)."""
    nav, gt, sp = data.navigation, data.ground_truth, data.setpoints
    legs = nv["legs"]
    cov = mission.coverage if mission is not None else None
    waypoints = None
    if plan is not None:
        waypoints = np.asarray(plan[0], dtype=float)
    elif mission is not None:
        from ...gnc.coverage import mission_waypoints

        waypoints = np.asarray(mission_waypoints(mission), dtype=float)
    elif data.waypoints is not None:
        waypoints = data.waypoints
    series: dict[str, Any] = {
        "t": nav.t - t0, "north": nav.north, "east": nav.east, "depth": nav.depth, "yaw": nav.yaw,
        "ref": legs.target, "psi_d": legs.psi_d, "e": nv["e"], "counted": nv["counted"], "yaw_err": nv["yaw_err"],
        "source": legs.source, "waypoints": waypoints,
        "rectangle": coverage_rectangle(cov) if cov is not None else None,
    }
    if gt is not None and len(gt) and tv is not None:
        series["truth"] = {"t": gt.t - t0, "north": gt.north, "east": gt.east, "depth": gt.depth, "yaw": gt.yaw,
                           "e": tv["e"], "counted": tv["counted"]}
    if sp is not None and len(sp):
        series["setpoints"] = {"t": sp.t - t0, "values": sp.values}
    return series
