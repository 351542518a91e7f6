"""``g500 soak``: a long survey through ROS in lockstep, as fast as the machine allows (``make soak``)."""
from __future__ import annotations

import argparse
from typing import Any

from .common import CommandError, finite_float, number_option
from .demo import TIME_FACTOR


def register(subparsers: Any) -> argparse.ArgumentParser:
    m = subparsers.add_parser("soak", help="a two-hour survey through ROS in lockstep: memory, latency, bag and "
                                           "track sizes (what `make soak` runs)")
    m.add_argument("--out", metavar="DIR", help="run folder (default runs/soak-<timestamp>)")
    m.add_argument("--lanes-length", type=number_option("a lane length", lo=0.0, lo_open=True, unit="m"), default=240.0,
                   help="lane length [m] (default 240)")
    m.add_argument("--width", type=finite_float, default=-180.0, help="signed survey width W [m] (default -180: 19 lanes)")
    m.add_argument("--scenario", default="harsh", metavar="NAME|FILE", help="scenario (default harsh)")
    m.add_argument("--time-factor", type=TIME_FACTOR, default=200.0,
                   help="the fastest simulated time may run (lockstep slows it to what the graph keeps up with)")
    m.add_argument("--wall-timeout", type=number_option("wall seconds", lo=0.0, lo_open=True, limit="max_wait", unit="s"),
                   default=3 * 3600.0, help="wall seconds at most (default 3 h)")
    m.set_defaults(run=run)
    return m


def run(args: argparse.Namespace) -> int:
    from ..params import load_scenario, parse_mission
    from ..ros.soak import run_soak, soak_mission

    if args.width == 0:
        raise CommandError("--width must be non-zero")
    parse_mission(soak_mission(args.lanes_length, args.width))   # sizes within config/limits.yaml, before ROS
    load_scenario(args.scenario)

    return run_soak(args.out, args.lanes_length, args.width, args.scenario, args.time_factor, args.wall_timeout)
