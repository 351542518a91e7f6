"""``g500 soak``: a long survey through ROS in lockstep, as fast as the machine allows (``make soak``)."""
from __future__ import annotations

import argparse
from typing import Any

from .common import CommandError


def register(subparsers: Any) -> argparse.ArgumentParser:
    m = subparsers.add_parser("soak", help="a two-hour survey through ROS in lockstep: memory, latency, bag and "
                                           "track sizes (what `make soak` runs)")
    m.add_argument("--out", metavar="DIR", help="run folder (default runs/soak-<timestamp>)")
    m.add_argument("--lanes-length", type=float, default=240.0, help="lane length [m] (default 240)")
    m.add_argument("--width", type=float, default=-180.0, help="signed survey width W [m] (default -180: 19 lanes)")
    m.add_argument("--scenario", default="harsh", metavar="NAME|FILE", help="scenario (default harsh)")
    m.add_argument("--time-factor", type=float, default=200.0,
                   help="the fastest simulated time may run (lockstep slows it to what the graph keeps up with)")
    m.add_argument("--wall-timeout", type=float, default=3 * 3600.0, help="wall seconds at most (default 3 h)")
    m.set_defaults(run=run)
    return m


def run(args: argparse.Namespace) -> int:
    if not args.lanes_length > 0 or args.width == 0 or not args.time_factor > 0:
        raise CommandError("--lanes-length and --time-factor must be positive and --width non-zero")
    from ..ros.soak import run_soak

    return run_soak(args.out, args.lanes_length, args.width, args.scenario, args.time_factor, args.wall_timeout)
