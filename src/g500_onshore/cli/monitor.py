"""``g500 monitor``: a live one-screen summary of a running bridge (see :mod:`g500_onshore.ros.monitor`)."""
from __future__ import annotations

import argparse
from typing import Any

from .common import CommandError, number_option


def register(subparsers: Any) -> argparse.ArgumentParser:
    mo = subparsers.add_parser("monitor", help="live one-screen summary of a running bridge (from the ROS graph)",
                               description="Follow a running bridge at $ROS_MASTER_URI: who drives, waypoint k/n, "
                                           "errors, ETA, navigation age and rate, setpoint rate, link loss, "
                                           "saturation, safety.")
    mo.add_argument("--json", action="store_true", help="one JSON object per line instead of the screen")
    mo.add_argument("--period", type=number_option("seconds between refreshes", lo=0.0, lo_open=True, limit="max_wait",
                                                   unit="s"),
                    default=1.0, help="seconds between refreshes (default 1)")
    mo.add_argument("--count", type=number_option("a number of refreshes", lo=1, whole=True, limit="max_refreshes"),
                    default=None, help="stop after this many refreshes (default: Ctrl-C)")
    mo.add_argument("--navigation-topic", default=None, help="the navigation the bridge receives "
                    "(default from config/topics.yaml)")
    mo.add_argument("--setpoints-topic", default=None, help="the setpoints the bridge sends (default from config/topics.yaml)")
    mo.set_defaults(run=run)
    return mo


def run(args: argparse.Namespace) -> int:
    from ..ros.monitor import MasterUnreachable, run_monitor

    try:
        run_monitor(json_lines=args.json, period=args.period, count=args.count,
                    navigation_topic=args.navigation_topic, setpoints_topic=args.setpoints_topic)
    except MasterUnreachable as exc:
        raise CommandError(str(exc)) from None
    return 0
