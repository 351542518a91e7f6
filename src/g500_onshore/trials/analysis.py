"""Trial-bag analysis: the article's Table 4 indicators and more (Section 4, Eq. 16).

:func:`analyse_trial` turns a :class:`~g500_onshore.trials.bagio.TrialData` into a flat dict
of indicators plus a ``"series"`` entry (NumPy arrays for the figures of ``report.py``);
:func:`metrics` strips the series (JSON-ready). ``g500 analyse`` is :mod:`g500_onshore.cli.analyse`.

Rules (documented here once; the report repeats them):

* **Active leg of each navigation sample.** With a ``mission_progress`` stream (the bridge's
  and the simulator's bags), a sample takes the leg (``start`` -> ``target``), ``phase`` and
  ``source`` (who drove) of the latest progress record at or before its bag time (both are stamped by the
  same recorder clock, immune to a vehicle/shore clock offset); a record older than 1 s leaves
  the sample without a leg. Without progress (a plain ``rosbag record`` on the vehicle:
  navigation, setpoints, maybe joy) the legs are replayed offline with the bridge's own
  cascade switching, :class:`~g500_onshore.gnc.guidance.PathGuidance` (Eq. 13-17), on the
  waypoints of ``--mission`` (else the bag's ``path`` topic with the mission defaults of
  ``config/mission_harbour.yaml`` for the radii and tolerances), fed with every valid sample
  from the mission start on. Who drove then comes from the setpoints: the latest setpoint
  message within 1 s with ``frame_id`` "open_loop"/"radio_open_loop" means joystick, any other
  frame autonomy, none within 1 s idle; no setpoint topic at all means autonomy throughout.
  The mission starts at the first autonomy sample.
* **Samples counted in Table 4.** Cross-track error e (Eq. 16) relative to the active leg,
  over the navigation samples under autonomy (source "autonomy") until the mission is done:
  the ``tracking`` and ``turning`` phases (while turning at waypoint k+1 the leg is still
  k -> k+1, as in the bridge and the headless simulator, so ``g500 analyse`` of a simulator
  bag agrees with ``g500 simulate``); ``include_turning=False`` counts tracking only, and
  ``tracking_rmse`` ... always give the tracking-only figures. Joystick override, safety,
  idle, paused, done and aborted are excluded. Non-finite samples and invalid navigation (latitude = longitude = 0, COLA2's mark)
  are excluded; if *every* sample has latitude = longitude = 0 the source simply does not
  fill the global position (e.g. a simulator) and the rule is not applied (a warning says so).
* **Which position.** ``rmse, mae, sd, max_abs, samples`` are the headline figures: on the
  simulator's true position when the bag has ground truth (SPEC section 7: what the sensor
  actually covered), else on the navigation. ``nav_*`` are always the navigation-based ones,
  ``truth_*`` the ground-truth-based ones (when present); ``basis`` names the headline's.
  SD is the population standard deviation (ddof = 0).
* Yaw error = wrap(psi - psi_d) with psi_d from the progress records (or the replay); depth
  error = D - the leg target's depth, RMS over autonomy samples from the first time |error|
  <= ``depth_tolerance`` (``depth_rmse``, ``depth_reached_at``, ``depth_error_mean`` as in
  ``trials/indicators.py``, shared with the simulator); saturation share = setpoint messages under autonomy with any
  |setpoint| >= 0.999; coverage completeness = share of a 0.25 m grid over the coverage
  rectangle within R_AUV of the actual track (mission start to end).

* **What happened** (``interruptions``): from the mission start on, every run of progress
  records whose driver is not autonomy, as an interval ``{kind, start, end, duration,
  reason}``: ``safety stop`` (source "safety"), ``supervisor abort`` (a safety stop whose
  reason is the safety supervisor's abort), ``operator stop`` (the stop button),
  ``joystick override``, ``autonomy off`` (idle: paused or aborted by a service). The reason
  is the bridge's own, from the interval's first record (the reasons seen after it, when they
  differ, are listed in ``reasons``). An interval ends at the first record with another
  driver (or the last record of it). Each one is also a warning. Without progress records,
  joystick overrides come from the setpoints' frame ids.
* **Navigation gaps** (``nav_gaps``): every gap between navigation messages longer than the
  bridge's navigation timeout (``timeouts.navigation`` of ``config/bridge.yaml``, 1 s), in bag
  time and in header stamps alike (a recorder that fell behind bunches bag times only), as
  ``{start, end, duration}`` in bag time; each one is also a warning.
* **Waypoints reached** counts as the operator does (the bridge's "waypoint k+1 of n"): the
  start waypoint once the mission started, then every waypoint arrived at; a completed mission
  reached all of them.

Times in the output are seconds relative to ``t0`` (the first navigation message's bag time)
unless named ``*_abs``.
"""
from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from ..params import CoverageSpec, MissionSpec, load_controller, load_mission, parse_mission
from .bagio import TELEOP_FRAMES, BagError, NavSeries, TrialData
from .indicators import ARTICLE_TABLE4, DEPTH_REACHED_TOLERANCE, depth_indicators, table4

__all__ = ["analyse_trial", "metrics", "cross_track", "indicators", "coverage_rectangle",
           "coverage_completeness", "ARTICLE_TABLE4"]

SATURATION_LEVEL = 0.999
PROGRESS_MAX_AGE = 1.0      # s: a progress record older than this gives no leg
SETPOINT_MAX_AGE = 1.0      # s: no setpoint this recent -> idle
_GRID = 0.25                # m: coverage grid


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2.0 * np.pi) - np.pi


def cross_track(n: np.ndarray, e: np.ndarray, start: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Eq. 16: e = -(N - N_k) sin chi_p + (E - E_k) cos chi_p, chi_p = atan2(dE, dN) (Eq. 14).

    ``start``/``target``: (n, 2+) leg end points per sample. Legs with no horizontal extent
    give NaN. Positive e: the vehicle is on the right of the leg.
    """
    dn = target[:, 0] - start[:, 0]
    de = target[:, 1] - start[:, 1]
    chi = np.arctan2(de, dn)
    out = -(n - start[:, 0]) * np.sin(chi) + (e - start[:, 1]) * np.cos(chi)
    out[np.hypot(dn, de) < 1e-9] = np.nan
    return out


def indicators(err: np.ndarray) -> dict[str, float]:
    """Table 4's RMSE, MAE, SD (population) and max |e| of an error series, with its count."""
    x = np.asarray(err, dtype=float).ravel()
    return table4(x[np.isfinite(x)])


def coverage_rectangle(spec: CoverageSpec) -> np.ndarray:
    """The four (N, E) corners of the coverage rectangle as an array (``gnc.coverage``)."""
    from ..gnc.coverage import coverage_rectangle as corners

    return np.array(corners(spec), dtype=float)


def coverage_completeness(spec: CoverageSpec, north: np.ndarray, east: np.ndarray,
                          grid: float = _GRID) -> float:
    """Percentage of the rectangle within R_AUV (horizontally) of the track points."""
    from scipy.spatial import cKDTree

    corners = coverage_rectangle(spec)
    c1 = corners[0]
    along = corners[1] - c1
    across = corners[3] - c1
    la, lw = np.linalg.norm(along), np.linalg.norm(across)
    sa = (np.arange(max(1, int(np.ceil(la / grid)))) + 0.5) * (la / max(1, int(np.ceil(la / grid))))
    sw = (np.arange(max(1, int(np.ceil(lw / grid)))) + 0.5) * (lw / max(1, int(np.ceil(lw / grid))))
    A, W = np.meshgrid(sa / la, sw / lw, indexing="ij")
    pts = c1 + A.reshape(-1, 1) * along + W.reshape(-1, 1) * across
    track = np.column_stack([north, east])
    track = track[np.all(np.isfinite(track), axis=1)]
    if track.shape[0] == 0:
        return 0.0
    dist, _ = cKDTree(track).query(pts, k=1, distance_upper_bound=spec.radius * (1 + 1e-9))
    return float(100.0 * np.mean(np.isfinite(dist)))


# --------------------------------------------------------------------------- legs

def _valid_mask(nav: NavSeries, warnings: list[str], label: str) -> np.ndarray:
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


class _Legs:
    """Per-sample leg, phase, who drove (source), psi_d and active waypoint of one position series."""

    def __init__(self, n: int) -> None:
        self.start = np.full((n, 3), np.nan)
        self.target = np.full((n, 3), np.nan)
        self.phase = np.full(n, "", dtype=object)
        self.source = np.full(n, "", dtype=object)
        self.psi_d = np.full(n, np.nan)
        self.active = np.full(n, -1, dtype=np.int64)


def _legs_from_progress(data: TrialData, t: np.ndarray) -> _Legs:
    pr = data.progress
    assert pr is not None
    legs = _Legs(t.size)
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


def _sources_from_setpoints(data: TrialData, t: np.ndarray) -> np.ndarray:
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


def _mission_plan(mission: MissionSpec | None, data: TrialData) -> tuple[list, list, list, str]:
    from ..gnc.coverage import mission_tolerances, mission_waypoints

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


def _legs_from_replay(data: TrialData, t: np.ndarray, n: np.ndarray, e: np.ndarray, d: np.ndarray,
                      psi: np.ndarray, valid: np.ndarray, plan: tuple[list, list, list, str]) -> _Legs:
    from ..gnc.guidance import PathGuidance

    wps, radii, tols, _ = plan
    legs = _Legs(t.size)
    source = _sources_from_setpoints(data, t)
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


def _events(t: np.ndarray, phase: np.ndarray, active: np.ndarray, t0: float) -> list[dict]:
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


def _intervals(t: np.ndarray, flag: np.ndarray, t0: float, max_gap: float = 1.0) -> list[list[float]]:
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
    times; output relative to ``t0``), split at record gaps > ``max_gap`` (see the module text)."""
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
    import re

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


def _one_series(data: TrialData, nav: NavSeries, label: str, plan: Any, warnings: list[str],
                include_turning: bool) -> dict[str, Any]:
    valid = _valid_mask(nav, warnings, label)
    t = nav.t
    if data.progress is not None and len(data.progress):
        legs = _legs_from_progress(data, t)
    else:
        legs = _legs_from_replay(data, t, nav.north, nav.east, nav.depth, nav.yaw, valid, plan)
    err = cross_track(nav.north, nav.east, legs.start, legs.target)
    phases = ("tracking", "turning") if include_turning else ("tracking",)
    counted = valid & (legs.source == "autonomy") & np.isin(legs.phase, phases) & np.isfinite(err)
    yaw_err = _wrap(nav.yaw - legs.psi_d)
    return {"valid": valid, "legs": legs, "e": err, "counted": counted, "yaw_err": yaw_err}


def analyse_trial(data: TrialData, mission: MissionSpec | None = None, *, include_turning: bool = True,
                  depth_tolerance: float = DEPTH_REACHED_TOLERANCE, gap_threshold: float = 0.5,
                  nav_timeout: float | None = None) -> dict[str, Any]:
    """Indicators and figure series of a trial (rules in the module text).

    ``nav_timeout``: the bridge's navigation timeout [s] that a listed navigation gap exceeds
    (None: ``config/bridge.yaml``'s).

    ``mission``: needed for coverage completeness and, when the bag has no progress records,
    for the offline leg replay; when it is None, the mission the bag recorded on its mission
    topic (bridge and simulator bags) is used. Returns a flat dict of indicators plus
    ``"series"``.
    """
    nav = data.navigation
    if len(nav) == 0:
        raise BagError(f"bag {data.path}: no navigation samples to analyse")
    warnings = list(data.warnings)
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
        plan = _mission_plan(mission, data)
    t0 = float(nav.t[0])

    nv = _one_series(data, nav, "navigation", plan, warnings, include_turning)
    gt = data.ground_truth if data.ground_truth is not None and len(data.ground_truth) else None
    tv = _one_series(data, gt, "ground_truth", plan, warnings, include_turning) if gt is not None else None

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
    res["leg_source"] = "mission_progress" if has_progress else f"replay of {plan[3]}"  # type: ignore[index]
    res["mission_source"] = mission_source

    # yaw error (psi - psi_d), over the counted navigation samples and over autonomy samples
    legs = nv["legs"]
    ye = nv["yaw_err"]
    auto = nv["valid"] & (legs.source == "autonomy") & np.isfinite(ye)
    yi = indicators(np.degrees(ye[nv["counted"] & np.isfinite(ye)]))
    res.update({"yaw_rmse_deg": yi["rmse"], "yaw_mae_deg": yi["mae"], "yaw_sd_deg": yi["sd"],
                "yaw_max_abs_deg": yi["max_abs"]})
    ya = indicators(np.degrees(ye[auto]))
    res["yaw_rmse_deg_all_phases"] = ya["rmse"]

    # mission timing and waypoint events (from the progress records themselves when present)
    if has_progress:
        pr = data.progress
        assert pr is not None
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
    completed = bool(done_ev.size)
    if auto_ev.size:
        t_start = float(ev_t[auto_ev[0]])
        after = done_ev[done_ev >= auto_ev[0]] if done_ev.size else done_ev
        t_end = float(ev_t[after[0]]) if after.size else float(ev_t[auto_ev[-1]])
        completed = bool(after.size)
    else:
        t_start = t_end = math.nan
        completed = False
    events = _events(ev_t, ev_phase, ev_wp, t0)
    arrived = [e["waypoint"] for e in events if e["waypoint"] >= 0]
    if completed and n_wp:
        reached = n_wp
    elif auto_ev.size:
        reached = 1 + max(arrived, default=0)     # the start waypoint, then each arrival
    else:
        reached = 0
    res.update({"completed": completed, "mission_time": t_end - t_start, "mission_start": t_start - t0,
                "mission_end": t_end - t0, "n_waypoints": n_wp,
                "waypoints_reached": reached,
                "turn_time_total": float(sum(e["turn_time"] or 0.0 for e in events)),
                "waypoint_events": events})
    if has_progress:
        pr = data.progress
        aborted = np.flatnonzero((pr.mission_state == "aborted") | (pr.source == "safety"))  # type: ignore[union-attr]
        if aborted.size:
            res["abort_reasons"] = sorted({str(r) for r in data.progress.reason[aborted] if r})  # type: ignore[union-attr]

    # which position is "actual" (truth when present)
    act = gt if gt is not None else nav
    act_s = tv if tv is not None else nv
    in_mission = (act.t >= t_start) & (act.t <= t_end) & act_s["valid"] if auto_ev.size else act_s["valid"]

    # depth error after first reaching the mission depth
    al = act_s["legs"]
    derr = act.depth - al.target[:, 2]
    dmask = act_s["valid"] & (al.source == "autonomy") & np.isfinite(derr)
    di = depth_indicators(act.t[dmask] - t0, derr[dmask], depth_tolerance)
    res.update(di)
    if di["depth_reached"]:
        tail = derr[dmask][np.flatnonzero(np.abs(derr[dmask]) <= depth_tolerance)[0]:]
        res["depth_max_abs"] = float(np.max(np.abs(tail)))
    else:
        res["depth_max_abs"] = math.nan

    # coverage completeness
    cov = mission.coverage if mission is not None else None
    if cov is not None:
        res["coverage_completeness"] = coverage_completeness(cov, act.north[in_mission], act.east[in_mission])
        res["coverage_radius"] = cov.radius
    else:
        res["coverage_completeness"] = None

    # thrusters
    sp = data.setpoints
    if sp is not None and len(sp):
        teleop_sp = np.array([f in TELEOP_FRAMES for f in sp.frame_id], dtype=bool)
        window = (sp.t >= t_start) & (sp.t <= t_end) if auto_ev.size else np.ones(len(sp), bool)
        a = window & ~teleop_sp
        vals = np.nan_to_num(np.abs(sp.values), nan=0.0)
        sat = np.any(vals >= SATURATION_LEVEL, axis=1)
        res["saturation_share"] = float(np.mean(sat[a])) if a.any() else math.nan
        res["setpoint_rate_hz"] = float((len(sp) - 1) / (sp.t[-1] - sp.t[0])) if len(sp) > 1 and sp.t[-1] > sp.t[0] else math.nan
        res["setpoint_frames"] = sorted({str(f) for f in sp.frame_id})
    else:
        res["saturation_share"] = None
        teleop_sp = np.zeros(0, bool)
    if has_progress:
        pa = data.progress.source == "autonomy"  # type: ignore[union-attr]
        res["progress_saturated_share"] = float(np.mean(data.progress.saturated[pa])) if pa.any() else math.nan  # type: ignore[union-attr]

    # navigation stream health
    dt = np.diff(nav.t)
    res["nav_messages"] = len(nav)
    res["nav_rate_hz"] = float(dt.size / (nav.t[-1] - nav.t[0])) if dt.size and nav.t[-1] > nav.t[0] else math.nan
    res["nav_max_gap"] = float(dt.max()) if dt.size else math.nan
    res["nav_gaps_over"] = int(np.sum(dt > gap_threshold))
    res["nav_gap_threshold"] = gap_threshold
    ds = np.diff(nav.stamp)
    res["nav_out_of_order"] = int(np.sum(ds <= 0))
    lat = nav.t - nav.stamp
    res["nav_latency_median"] = float(np.median(lat)) if lat.size else math.nan
    res["nav_invalid"] = int((~nv["valid"]).sum())

    # what happened: interruptions of autonomy, navigation gaps beyond the bridge's timeout
    if nav_timeout is None:
        from ..params.bridge import load_bridge

        nav_timeout = load_bridge().arbiter.nav_timeout
    if has_progress and auto_ev.size:
        pr = data.progress
        assert pr is not None
        res["interruptions"] = interruptions(pr.t, pr.source, pr.reason, t0, t_start, t_end)
    elif sp is not None and len(sp) and auto_ev.size:
        res["interruptions"] = [{"kind": "joystick override", "start": a, "end": b, "duration": b - a,
                                 "reason": "setpoints with a teleoperation frame id", "reasons": []}
                                for a, b in _intervals(sp.t, teleop_sp, t0)]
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

    # joystick override intervals
    if has_progress:
        res["joystick_intervals"] = _intervals(data.progress.t, data.progress.source == "joystick", t0)  # type: ignore[union-attr]
    elif sp is not None and len(sp):
        res["joystick_intervals"] = _intervals(sp.t, teleop_sp, t0)
    else:
        res["joystick_intervals"] = []
    res["joystick_time"] = float(sum(b - a for a, b in res["joystick_intervals"]))

    res.update({"bag": data.path, "navigation_topic": data.navigation_topic, "t0_abs": t0,
                "duration": float(nav.t[-1] - t0), "messages": data.messages, "recovered": data.recovered,
                "has_ground_truth": gt is not None, "warnings": warnings,
                "article_table4": dict(ARTICLE_TABLE4)})

    waypoints = None
    if plan is not None:
        waypoints = np.asarray(plan[0], dtype=float)
    elif mission is not None:
        from ..gnc.coverage import mission_waypoints

        waypoints = np.asarray(mission_waypoints(mission), dtype=float)
    elif data.waypoints is not None:
        waypoints = data.waypoints
    series: dict[str, Any] = {
        "t": nav.t - t0, "north": nav.north, "east": nav.east, "depth": nav.depth, "yaw": nav.yaw,
        "ref": legs.target, "psi_d": legs.psi_d, "e": nv["e"], "counted": nv["counted"], "yaw_err": ye,
        "source": legs.source, "waypoints": waypoints,
        "rectangle": coverage_rectangle(cov) if cov is not None else None,
    }
    if gt is not None and tv is not None:
        series["truth"] = {"t": gt.t - t0, "north": gt.north, "east": gt.east, "depth": gt.depth, "yaw": gt.yaw,
                           "e": tv["e"], "counted": tv["counted"]}
    if sp is not None and len(sp):
        series["setpoints"] = {"t": sp.t - t0, "values": sp.values}
    res["series"] = series
    return res


def metrics(result: dict[str, Any]) -> dict[str, Any]:
    """The indicators of :func:`analyse_trial` without the figure series (JSON-ready)."""
    return {k: v for k, v in result.items() if k != "series"}
