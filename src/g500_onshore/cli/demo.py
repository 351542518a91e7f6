"""``g500 demo``: the harbour mission through ROS, recorded and analysed (``make demo``)."""
from __future__ import annotations

import argparse
from typing import Any


def register(subparsers: Any) -> argparse.ArgumentParser:
    m = subparsers.add_parser("demo", help="the harbour mission through ROS, analysed (what `make demo` runs)")
    m.add_argument("--scenario", default="harsh", metavar="NAME|FILE",
                   help="built-in scenario (paper, harsh) or a scenario YAML (default harsh)")
    m.add_argument("--out", metavar="DIR", help="run folder (default runs/<timestamp>)")
    m.add_argument("--time-factor", type=float, default=20.0, help="simulated seconds per wall second")
    m.set_defaults(run=run)
    return m


def run(args: argparse.Namespace) -> int:
    from ..ros.demo import run_demo

    return run_demo(args.scenario, args.out, args.time_factor)
