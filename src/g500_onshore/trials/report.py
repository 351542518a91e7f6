"""Trial report: the article's figures (Section 4) and a self-contained ``report.html``.

Figures (matplotlib, Agg backend, 1000 x 600 px PNG each):

* ``fig_ned.png`` — Fig. 11/15: North, East, Down and yaw against time, with the references
  (the active leg's target waypoint; psi_d of Eq. 13);
* ``fig_errors.png`` — Fig. 12/16: cross-track error e(t) (Eq. 16) and yaw error, with the
  waypoint arrivals marked by their number (1..n, README "Waypoint numbering");

on both, every interruption of autonomy (safety stop, supervisor abort, operator stop,
joystick override, autonomy off) is a shaded band coloured by its kind, and every navigation
gap longer than the bridge's timeout a hatched one; the report lists them in a table with
their reasons ("What happened");
* ``fig_track.png`` — Fig. 14: 3-D and 2-D track against the coverage path and rectangle;
* ``fig_setpoints.png`` — the five thruster setpoints, joystick overrides shaded.

:func:`write_report` writes them, ``metrics.json`` and ``report.html`` (figures embedded as
base64 PNG, the indicator table beside the article's Table 4).
"""
from __future__ import annotations

import base64
import html
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..records import json_safe, waypoint_number

__all__ = ["write_report", "FIG_SIZE_PX", "render_figures", "write_overlay", "TRACK_FILE"]

#: the track a report keeps beside its figures, for :func:`write_overlay` (NumPy .npz:
#: ``north, east, depth`` of the actual track [m], ``waypoints`` (k, 3), ``rectangle`` (4, 2) or empty)
TRACK_FILE = "track.npz"

FIG_SIZE_PX = (1000, 600)
_DPI = 100
_THRUSTERS = ("surge port", "surge starboard", "heave bow", "heave stern", "sway")


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _new(plt: Any, rows: int, **kw: Any) -> tuple[Any, Any]:
    return plt.subplots(rows, 1, figsize=(FIG_SIZE_PX[0] / _DPI, FIG_SIZE_PX[1] / _DPI), dpi=_DPI,
                        sharex=True, **kw)


#: Band colour of each interruption kind (``analysis.events.interruptions``).
KIND_COLOURS = {"joystick override": "orange", "safety stop": "red", "supervisor abort": "purple",
                "operator stop": "0.4", "autonomy off": "tab:blue"}


def _shade(ax: Any, intervals: list[list[float]]) -> None:
    for i, (a, b) in enumerate(intervals):
        ax.axvspan(a, b, color="orange", alpha=0.2, label="joystick" if i == 0 else None)


def _shade_events(ax: Any, r: dict) -> None:
    """Bands for the interruptions (by kind) and the navigation gaps (hatched); one legend entry each."""
    seen: set[str] = set()
    for iv in r.get("interruptions", []):
        kind = iv["kind"]
        a, b = iv["start"], max(iv["end"], iv["start"] + 0.1)   # a one-record stop stays visible
        ax.axvspan(a, b, color=KIND_COLOURS.get(kind, "0.6"), alpha=0.2,
                   label=kind if kind not in seen else None)
        seen.add(kind)
    for g in r.get("nav_gaps", []):
        ax.axvspan(g["start"], g["end"], facecolor="none", edgecolor="k", hatch="//", lw=0.0,
                   label="navigation gap" if "gap" not in seen else None)
        seen.add("gap")


def _fig_ned(plt: Any, r: dict, path: Path) -> None:
    s = r["series"]
    fig, (a, b) = _new(plt, 2)
    t = s["t"]
    for key, col, lab in (("north", "C0", "N"), ("east", "C1", "E"), ("depth", "C2", "D")):
        a.plot(t, s[key], color=col, lw=1.2, label=f"{lab} (navigation)")
    if "truth" in s:
        tr = s["truth"]
        for key, col in (("north", "C0"), ("east", "C1"), ("depth", "C2")):
            a.plot(tr["t"], tr[key], color=col, lw=0.8, ls=":", alpha=0.8)
    for k, (col, lab) in enumerate((("C0", "N ref"), ("C1", "E ref"), ("C2", "D ref"))):
        a.plot(t, s["ref"][:, k], color=col, lw=0.9, ls="--", label=lab)
    a.set_ylabel("position [m]")
    a.legend(ncol=3, fontsize=7, loc="best")
    a.grid(alpha=0.3)
    _shade_events(a, r)
    _shade_events(b, r)
    a.legend(ncol=3, fontsize=7, loc="best")
    b.plot(t, np.degrees(s["yaw"]), lw=1.2, label="yaw")
    b.plot(t, np.degrees(s["psi_d"]), lw=0.9, ls="--", label="desired yaw psi_d")
    b.set_ylabel("yaw [deg]")
    b.set_xlabel("time [s]")
    b.legend(fontsize=7)
    b.grid(alpha=0.3)
    a.set_title("Fig. 11/15 - tracking in NED: (a) North, East, Down, (b) yaw")
    fig.tight_layout()
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)


def _mark_waypoints(ax: Any, events: list[dict]) -> None:
    ymax = ax.get_ylim()[1]
    for ev in events:
        ax.axvline(ev["arrival"], color="k", lw=0.6, ls=":")
        ax.text(ev["arrival"], ymax, _waypoint(ev["waypoint"]), fontsize=7, ha="center", va="bottom")


def _waypoint(index: int) -> str:
    """A waypoint event's waypoint as numbered for people, 1..n (README "Waypoint numbering");
    the events hold the 0-based index (-1: unknown)."""
    return str(waypoint_number(index)) if index >= 0 else "?"


#: What the yaw error figure holds, beside it in the report (issue 22). Measured on the default
#: mission (``g500 simulate --scenario paper|harsh --bag``, then ``g500 analyse``; 19 December
#: 2026): paper (no current) 15.7 deg RMS, on the legs 0.16 deg, course 0.27 deg: the turns;
#: harsh (0.2 m/s current) 13.7 deg, on the legs 11.0 deg, course 2.3 deg: the crab.
YAW_NOTE = ("psi - psi_d over the counted samples: the turns at the waypoints are included, where psi_d steps to "
            "the next leg's course (tens of degrees for a few seconds), and in a current the heading differs "
            "from the path's course by the crab angle that holds the path (on the legs, the course over ground "
            "psi + atan2(v, u) then follows psi_d while the heading does not); neither is a tracking fault "
            "(the cross-track error is the tracking figure)")


def _fig_errors(plt: Any, r: dict, path: Path) -> None:
    s = r["series"]
    fig, (a, b) = _new(plt, 2)
    t = s["t"]
    e = np.where(s["counted"], s["e"], np.nan)
    a.plot(t, s["e"], color="0.7", lw=0.6, label="e(t), not counted (turning, override, ...)")
    a.plot(t, e, color="C0", lw=1.0, label="e(t), navigation (counted)")
    if "truth" in s:
        tr = s["truth"]
        a.plot(tr["t"], np.where(tr["counted"], tr["e"], np.nan), color="C3", lw=0.8, label="e(t), true position")
    a.axhline(0.0, color="k", lw=0.5)
    a.set_ylabel("cross-track error [m]")
    a.legend(fontsize=7, loc="best")
    a.grid(alpha=0.3)
    _mark_waypoints(a, r["waypoint_events"])
    b.plot(t, np.degrees(s["yaw_err"]), color="C1", lw=0.9)
    b.set_ylabel("yaw error [deg]")
    b.set_xlabel("time [s]")
    b.grid(alpha=0.3)
    _shade_events(a, r)
    _shade_events(b, r)
    a.legend(fontsize=7, loc="best")
    _mark_waypoints(b, r["waypoint_events"])
    a.set_title("Fig. 12/16 - (a) cross-track error (Eq. 16), (b) yaw error; waypoints by number", pad=14)
    fig.tight_layout()
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)


def _fig_track(plt: Any, r: dict, path: Path) -> None:
    s = r["series"]
    fig = plt.figure(figsize=(FIG_SIZE_PX[0] / _DPI, FIG_SIZE_PX[1] / _DPI), dpi=_DPI)
    a = fig.add_subplot(1, 2, 1, projection="3d")
    b = fig.add_subplot(1, 2, 2)
    act = s.get("truth", s)
    wps = s.get("waypoints")
    if wps is not None and len(wps):
        a.plot(wps[:, 1], wps[:, 0], wps[:, 2], "r-", lw=1.2, label="coverage path")
        b.plot(wps[:, 1], wps[:, 0], "r-", lw=1.2, label="coverage path")
        for k, w in enumerate(wps):
            b.annotate(str(k), (w[1], w[0]), fontsize=7, color="r", xytext=(3, 3), textcoords="offset points")
    a.plot(act["east"], act["north"], act["depth"], "b-", lw=0.9, label="AUV")
    b.plot(act["east"], act["north"], "b-", lw=0.9, label="AUV (true)" if "truth" in s else "AUV")
    rect = s.get("rectangle")
    if rect is not None:
        rr = np.vstack([rect, rect[:1]])
        b.plot(rr[:, 1], rr[:, 0], "g--", lw=0.8, label="coverage area")
    a.invert_zaxis()
    a.set_xlabel("E [m]")
    a.set_ylabel("N [m]")
    a.set_zlabel("D [m]")
    b.set_xlabel("E [m]")
    b.set_ylabel("N [m]")
    b.set_aspect("equal", adjustable="datalim")
    b.grid(alpha=0.3)
    b.legend(fontsize=7)
    a.set_title("Fig. 14 (a) 3-D")
    b.set_title("(b) 2-D")
    fig.tight_layout()
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)


def _fig_setpoints(plt: Any, r: dict, path: Path) -> None:
    s = r["series"]
    fig, a = _new(plt, 1)
    sp = s.get("setpoints")
    if sp is not None:
        for k in range(sp["values"].shape[1]):
            a.plot(sp["t"], sp["values"][:, k], lw=0.8, label=_THRUSTERS[k] if k < len(_THRUSTERS) else f"#{k}")
        a.legend(fontsize=7, ncol=5)
    else:
        a.text(0.5, 0.5, "no thruster setpoints in the bag", ha="center", transform=a.transAxes)
    _shade(a, r["joystick_intervals"])
    a.set_ylim(-1.05, 1.05)
    a.set_ylabel("setpoint [-1, 1]")
    a.set_xlabel("time [s]")
    a.grid(alpha=0.3)
    a.set_title("Thruster setpoints (COLA2 order)")
    fig.tight_layout()
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)


def render_figures(result: dict[str, Any], out_dir: str | os.PathLike[str]) -> dict[str, Path]:
    """Write the four PNG figures into ``out_dir``; returns name -> path."""
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {"ned": out / "fig_ned.png", "errors": out / "fig_errors.png", "track": out / "fig_track.png",
             "setpoints": out / "fig_setpoints.png"}
    _fig_ned(plt, result, files["ned"])
    _fig_errors(plt, result, files["errors"])
    _fig_track(plt, result, files["track"])
    _fig_setpoints(plt, result, files["setpoints"])
    return files


def _fmt(x: Any, nd: int = 4) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.{nd}f}"
    return html.escape(str(x))


def _html(result: dict[str, Any], figs: dict[str, Path]) -> str:
    m = {k: v for k, v in result.items() if k != "series"}
    a = m["article_table4"]
    truth = m["basis"] == "ground_truth"
    rows = []
    head = "true position (simulator ground truth)" if truth else "navigation"
    rows.append(f"<tr><td>this trial, on the {head}</td><td>{_fmt(m['rmse'])}</td><td>{_fmt(m['mae'])}</td>"
                f"<td>{_fmt(m['sd'])}</td><td>{_fmt(m['max_abs'])}</td><td>{m['samples']}</td></tr>")
    if truth:
        rows.append(f"<tr><td>this trial, on the navigation</td><td>{_fmt(m['nav_rmse'])}</td>"
                    f"<td>{_fmt(m['nav_mae'])}</td><td>{_fmt(m['nav_sd'])}</td><td>{_fmt(m['nav_max_abs'])}</td>"
                    f"<td>{m['nav_samples']}</td></tr>")
    rows.append(f"<tr><td>article Table 4, Girona500 at sea</td><td>{a['rmse']}</td><td>{a['mae']}</td>"
                f"<td>{a['sd']}</td><td>-</td><td>-</td></tr>")
    other = [
        ("legs from", m["leg_source"]), ("turning phase counted", m["include_turning"]),
        ("mission completed", m["completed"]), ("mission time [s]", m["mission_time"]),
        ("waypoints reached", f"{m['waypoints_reached']} of {m['n_waypoints']}"),
        ("time spent turning [s]", m["turn_time_total"]),
        ("yaw error RMS / max [deg]", f"{_fmt(m['yaw_rmse_deg'], 2)} / {_fmt(m['yaw_max_abs_deg'], 2)} ({YAW_NOTE})"),
        ("on the legs (turns left out): yaw error / course error RMS [deg]",
         f"{_fmt(m.get('yaw_rmse_deg_tracking'), 2)} / {_fmt(m.get('course_rmse_deg_tracking'), 2)}"),
        ("depth error RMS / max after reaching depth [m]", f"{_fmt(m['depth_rmse'], 3)} / {_fmt(m['depth_max_abs'], 3)}"),
        ("coverage completeness [%]", m["coverage_completeness"]),
        ("thruster saturation share", m["saturation_share"]),
        ("navigation rate [Hz]", m["nav_rate_hz"]), ("navigation max gap [s]", m["nav_max_gap"]),
        (f"navigation gaps > {m['nav_gap_threshold']} s", m["nav_gaps_over"]),
        ("navigation out-of-order stamps", m["nav_out_of_order"]),
        ("joystick overrides [s from start]", ", ".join(f"{x:.1f}-{y:.1f}" for x, y in m["joystick_intervals"]) or "none"),
    ]
    orows = "".join(f"<tr><td>{html.escape(k)}</td><td>{_fmt(v, 3)}</td></tr>" for k, v in other)
    ev = "".join(f"<tr><td>{_waypoint(e['waypoint'])}</td><td>{_fmt(e['arrival'], 1)}</td><td>{_fmt(e['turn_time'], 1)}</td></tr>"
                 for e in m["waypoint_events"])
    warn = "".join(f"<li>{html.escape(w)}</li>" for w in m["warnings"]) or "<li>none</li>"
    happened = [(iv["kind"], iv["start"], iv["end"], iv["duration"],
                 "; ".join([iv.get("reason") or "", *iv.get("reasons", [])]).strip("; "))
                for iv in m.get("interruptions", [])]
    happened += [("navigation gap", g["start"], g["end"], g["duration"],
                  f"no navigation for longer than the bridge's timeout ({_fmt(m.get('nav_timeout'), 1)} s)")
                 for g in m.get("nav_gaps", [])]
    happened.sort(key=lambda x: x[1])
    hrows = "".join(f"<tr><td>{html.escape(k)}</td><td>{_fmt(a, 1)}</td><td>{_fmt(b, 1)}</td><td>{_fmt(d, 1)}</td>"
                    f"<td style=\"text-align:left\">{html.escape(why)}</td></tr>" for k, a, b, d, why in happened)
    happened_html = (f"<table><tr><th>what</th><th>from [s]</th><th>to [s]</th><th>duration [s]</th><th>reason</th></tr>"
                     f"{hrows}</table>" if happened else
                     "<p>Autonomy drove from the mission start to its end: no safety stop, supervisor abort, "
                     "operator stop, joystick override or navigation gap longer than the bridge's timeout.</p>")
    imgs = "".join(
        f'<figure><img alt="{k}" src="data:image/png;base64,{base64.b64encode(p.read_bytes()).decode()}">'
        f"</figure>" for k, p in figs.items())
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>g500 trial report - {html.escape(Path(m['bag']).name)}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1100px}}table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right}}td:first-child{{text-align:left}}
img{{max-width:100%}}</style></head><body>
<h1>Trial report</h1>
<p>Bag <code>{html.escape(m['bag'])}</code>: {m['messages']} messages, {m['duration']:.1f} s, navigation on
<code>{html.escape(m['navigation_topic'])}</code>.</p>
<h2>Cross-track error indicators (Table 4, Eq. 16) [m]</h2>
<p>Headline figures are on the <b>{head}</b>. Counted: navigation samples under autonomy in the tracking
phase{' and the turning phase' if m['include_turning'] else ' (turning at waypoints excluded)'}; SD is the
population standard deviation.</p>
<table><tr><th></th><th>RMSE</th><th>MAE</th><th>SD</th><th>max |e|</th><th>samples</th></tr>{''.join(rows)}</table>
<h2>Mission</h2><table>{orows}</table>
<h2>What happened</h2>{happened_html}
<h2>Waypoints</h2><table><tr><th>waypoint</th><th>arrival [s]</th><th>turn time [s]</th></tr>{ev}</table>
<h2>Warnings</h2><ul>{warn}</ul>
<h2>Figures</h2>{imgs}
</body></html>
"""


def write_report(result: dict[str, Any], out_dir: str | os.PathLike[str]) -> Path:
    """Write figures, ``metrics.json`` and ``report.html`` into ``out_dir``; return the HTML's path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    figs = render_figures(result, out)
    m = {k: v for k, v in result.items() if k != "series"}
    (out / "metrics.json").write_text(json.dumps(json_safe(m), indent=2, allow_nan=False) + "\n", encoding="utf-8")
    _save_track(result, out / TRACK_FILE)
    p = out / "report.html"
    p.write_text(_html(result, figs), encoding="utf-8")
    return p


def _save_track(result: dict[str, Any], path: Path) -> None:
    s = result["series"]
    act = s.get("truth", s)
    wps, rect = s.get("waypoints"), s.get("rectangle")
    np.savez_compressed(path, north=np.asarray(act["north"], float), east=np.asarray(act["east"], float),
                        depth=np.asarray(act["depth"], float),
                        waypoints=np.zeros((0, 3)) if wps is None else np.asarray(wps, float).reshape(-1, 3),
                        rectangle=np.zeros((0, 2)) if rect is None else np.asarray(rect, float).reshape(-1, 2))


#: the overlay table's columns: (summary key, heading, decimals)
_OVERLAY_COLUMNS = (("rmse", "RMSE [m]", 4), ("mae", "MAE [m]", 4), ("sd", "SD [m]", 4), ("max_abs", "max |e| [m]", 4),
                    ("samples", "samples", 0), ("basis", "basis", 0), ("completed", "completed", 0),
                    ("mission_time", "mission time [s]", 1), ("waypoints_reached", "waypoints", 0),
                    ("depth_rmse", "depth RMS [m]", 3), ("coverage_completeness", "coverage [%]", 1))


def write_overlay(rows: list[dict[str, Any]], out_dir: str | os.PathLike[str]) -> Path:
    """Several trials in one report (``g500 analyse A.bag B.bag --out DIR``): ``DIR/report.html``
    with one table row per bag (the summary rows of ``sim.campaign.batch``, their ``report``
    folders holding :data:`TRACK_FILE`) beside the article's Table 4, and ``DIR/fig_overlay.png``,
    the 2-D tracks overlaid on each distinct mission path. Returns the HTML's path."""
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(FIG_SIZE_PX[0] / _DPI, FIG_SIZE_PX[1] / _DPI), dpi=_DPI)
    paths: list[np.ndarray] = []
    rects: list[np.ndarray] = []
    drawn = 0
    for k, r in enumerate(rows):
        if r.get("error") or not r.get("report"):
            continue
        f = Path(r["report"]).parent / TRACK_FILE
        if not f.is_file():
            continue
        with np.load(f) as tr:
            ax.plot(tr["east"], tr["north"], lw=0.9, color=f"C{k % 10}", label=Path(r["bag"]).name)
            drawn += 1
            w = tr["waypoints"]
            if len(w) and not any(p.shape == w.shape and np.allclose(p, w) for p in paths):
                paths.append(w)
                ax.plot(w[:, 1], w[:, 0], "k--", lw=0.8, label="mission path" if len(paths) == 1 else None)
            rect = tr["rectangle"]
            if len(rect) and not any(q.shape == rect.shape and np.allclose(q, rect) for q in rects):
                rects.append(rect)
                rr = np.vstack([rect, rect[:1]])
                ax.plot(rr[:, 1], rr[:, 0], "g:", lw=0.8, label="coverage area" if len(rects) == 1 else None)
    ax.set_xlabel("E [m]")
    ax.set_ylabel("N [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(f"{drawn} of {len(rows)} trials overlaid (true position where the bag has it)")
    fig.tight_layout()
    fig_path = out / "fig_overlay.png"
    fig.savefig(fig_path, dpi=_DPI)
    plt.close(fig)

    def cell(v: Any, nd: int) -> str:
        return _fmt(v, nd) if not isinstance(v, int) or isinstance(v, bool) else str(v)

    head = "".join(f"<th>{html.escape(h)}</th>" for _, h, _ in _OVERLAY_COLUMNS)
    body = []
    for r in rows:
        name = html.escape(Path(r["bag"]).name)
        link = (f'<a href="{html.escape(os.path.relpath(r["report"], out))}">{name}</a>' if r.get("report") else name)
        if r.get("error"):
            body.append(f"<tr><td>{link}</td><td colspan=\"{len(_OVERLAY_COLUMNS)}\" style=\"text-align:left\">"
                        f"not analysed: {html.escape(str(r['error']))}</td></tr>")
        else:
            body.append(f"<tr><td>{link}</td>" + "".join(f"<td>{cell(r.get(k), nd)}</td>" for k, _, nd in _OVERLAY_COLUMNS)
                        + "</tr>")
    from .indicators import ARTICLE_TABLE4 as a
    body.append(f"<tr><td>article Table 4, Girona500 at sea</td><td>{a['rmse']}</td><td>{a['mae']}</td>"
                f"<td>{a['sd']}</td>" + "<td>-</td>" * (len(_OVERLAY_COLUMNS) - 3) + "</tr>")
    img = base64.b64encode(fig_path.read_bytes()).decode()
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>g500 trials overlaid ({len(rows)})</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1100px}}table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right}}td:first-child{{text-align:left}}
img{{max-width:100%}}</style></head><body>
<h1>{len(rows)} trials</h1>
<p>One row per bag (each links to its own report); cross-track indicators of Table 4 (Eq. 16) on the
basis named in the row (true position when the bag has the simulator's ground truth).</p>
<table><tr><th>bag</th>{head}</tr>{''.join(body)}</table>
<h2>Tracks overlaid</h2><figure><img alt="overlay" src="data:image/png;base64,{img}"></figure>
</body></html>
"""
    p = out / "report.html"
    p.write_text(page, encoding="utf-8")
    return p


