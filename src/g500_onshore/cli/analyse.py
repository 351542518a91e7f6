"""``g500 analyse BAG``: Table 4 indicators and the report of a trial bag (several bags:
analysed in parallel, see :mod:`.analyse_bags`)."""
from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from .common import CommandError, emit_json, given_origin, number_option, parse_pair, workers_option

#: ``--from``/``--to`` [s]: from the bag start (its first navigation message), >= 0
_bag_seconds = number_option("seconds from the bag start", lo=0.0, unit="s")


def register(subparsers: Any) -> argparse.ArgumentParser:
    a = subparsers.add_parser("analyse", help="Table 4 indicators and report from a trial bag",
                              description="Analyse a trial bag (bridge, rosbag record on a vehicle, or simulator).")
    a.add_argument("bag", nargs="+", metavar="BAG",
                   help="one bag; several: analysed in parallel, one overlay report (--out needed)")
    a.add_argument("--mission", metavar="FILE",
                   help="mission YAML: the legs are replayed from it, overriding the bag's own mission and "
                        "progress (the report says so)")
    a.add_argument("--from", dest="t_from", type=_bag_seconds, metavar="T0",
                   help="analyse from T0 s after the bag start (its first navigation message)")
    a.add_argument("--to", dest="t_to", type=_bag_seconds, metavar="T1",
                   help="analyse up to T1 s after the bag start")
    a.add_argument("--origin", type=parse_pair, metavar="LAT,LON",
                   help="NED origin [deg] where the bag's NavSts.origin is unknown (lat/lon of --export), and for "
                        "a COLA2 .xml --mission (default: the bag's NavSts.origin)")
    a.add_argument("--out", metavar="DIR", help="write report.html, figures and metrics.json here")
    a.add_argument("--navigation-topic", default=None, help="NavSts topic (default from config/topics.yaml)")
    a.add_argument("--recover", action="store_true",
                   help="analyse what can be recovered from a truncated bag (the report says so)")
    a.add_argument("--workers", type=workers_option, metavar="N",
                   help="several bags: local worker processes (default and most: the CPUs)")
    a.add_argument("--json", action="store_true", help="print the indicators as one JSON object")
    a.add_argument("--export", choices=("csv", "mat"), metavar="csv|mat",
                   help="also write the time series (navigation, truth, setpoints, errors; lat/lon about the "
                        "bag's NavSts.origin) as CSV files with units in the header, or trial.mat "
                        "(scipy.io.savemat), into --out (default: the current folder); see README")
    a.set_defaults(run=run)
    return a


#: Beside the yaw figures of the summary (the report's YAW_NOTE says the same at length).
YAW_LEGS_NOTE = "a yaw error the course does not share is the crab into a current, not a tracking fault"


def summary_text(m: dict[str, Any]) -> str:
    """The human-readable summary of :func:`~g500_onshore.trials.analysis.metrics`."""
    def f(x: Any, unit: str = "", nd: int = 4) -> str:
        return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{nd}f}{unit}"

    basis = "true position (simulator ground truth)" if m["basis"] == "ground_truth" else "navigation"
    lines = [f"bag: {m['bag']}  ({m['messages']} messages, {m['duration']:.1f} s)",
             f"legs from: {m['leg_source']}",
             *([f"time window: {w['from']:g}-{'end' if w['to'] is None else format(w['to'], 'g')} s from the bag start"]
               if (w := m.get("window")) else []),
             f"cross-track error on the {basis}: RMSE {f(m['rmse'], ' m')}  MAE {f(m['mae'], ' m')}  "
             f"SD {f(m['sd'], ' m')}  max |e| {f(m['max_abs'], ' m')}  ({m['samples']} samples)"]
    if m["basis"] == "ground_truth":
        lines.append(f"  on the navigation: RMSE {f(m['nav_rmse'], ' m')}  MAE {f(m['nav_mae'], ' m')}  "
                     f"SD {f(m['nav_sd'], ' m')}  max |e| {f(m['nav_max_abs'], ' m')}")
    a = m["article_table4"]
    lines.append(f"  article Table 4 (Girona500 at sea): RMSE {a['rmse']} m  MAE {a['mae']} m  SD {a['sd']} m")
    lines.append(f"yaw error: RMS {f(m['yaw_rmse_deg'], ' deg', 2)}  max {f(m['yaw_max_abs_deg'], ' deg', 2)} "
                 f"(turns included); on the legs {f(m.get('yaw_rmse_deg_tracking'), ' deg', 2)}, course over ground "
                 f"{f(m.get('course_rmse_deg_tracking'), ' deg', 2)}: {YAW_LEGS_NOTE}")
    lines.append(f"mission: {'completed' if m['completed'] else 'NOT completed'} in {f(m['mission_time'], ' s', 1)}, "
                 f"{m['waypoints_reached']} of {m['n_waypoints']} waypoints reached")
    lines.append(f"depth error RMS {f(m['depth_rmse'], ' m', 3)}; saturation share {f(m['saturation_share'], '', 3)}; "
                 f"coverage {f(m['coverage_completeness'], ' %', 1)}")
    lines.append(f"navigation: {f(m['nav_rate_hz'], ' Hz', 1)}, max gap {f(m['nav_max_gap'], ' s', 2)}, "
                 f"{m['nav_gaps_over']} gaps > {m['nav_gap_threshold']} s; joystick {len(m['joystick_intervals'])} "
                 f"override(s), {m['joystick_time']:.1f} s")
    for w in m["warnings"]:
        lines.append(f"warning: {w}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """``g500 analyse BAG [--mission FILE] [--out DIR] [--json] [--navigation-topic T]``."""
    from ..params import load_mission
    from ..trials.analysis import analyse_window, metrics
    from ..trials.bagio import BagError, read_trial

    bags = args.bag if isinstance(args.bag, list) else [args.bag]
    if len(bags) > 1 and getattr(args, "export", None):
        raise CommandError("--export takes one bag (its time series); give the bags one at a time")
    if len(bags) > 1:                      # several bags: in parallel, one summary table
        from .analyse_bags import run as run_many

        return run_many(args)
    origin = given_origin(args)
    mfile = getattr(args, "mission", None)
    # a COLA2 .xml mission without --origin waits for the bag's NavSts.origin; any other is read first
    late = mfile is not None and origin is None and str(mfile).lower().endswith(".xml")
    mission = load_mission(mfile, origin) if mfile is not None and not late else None
    try:
        data = read_trial(bags[0], navigation_topic=getattr(args, "navigation_topic", None),
                          recover=bool(getattr(args, "recover", False)))
    except BagError as exc:
        raise CommandError(str(exc)) from None
    from ..trials.export import bag_origin

    own = bag_origin(data)
    if origin is not None and own is not None and max(abs(origin[0] - own[0]), abs(origin[1] - own[1])) > 1e-9:
        print(f"g500 analyse: warning: --origin {origin[0]:.7f},{origin[1]:.7f} differs from the bag's NavSts.origin "
              f"{own[0]:.7f},{own[1]:.7f}; the bag's is used for its lat/lon", file=sys.stderr)
    if late:
        mission = load_mission(mfile, own)
    try:
        result = analyse_window(data, mission, replay=mission is not None, t_from=getattr(args, "t_from", None),
                                t_to=getattr(args, "t_to", None))
    except BagError as exc:
        raise CommandError(str(exc)) from None
    m = metrics(result)
    out = getattr(args, "out", None)
    if out:
        from ..trials.report import write_report

        html = write_report(result, out)
        print(f"report: {html}", file=sys.stderr)
    if getattr(args, "export", None):
        from ..trials.export import export_trial

        for p in export_trial(result, data, args.export, out or ".", origin=origin):
            print(f"export: {p}", file=sys.stderr)
    if getattr(args, "json", False):
        emit_json(m)
    else:
        print(summary_text(m))
    return 0
