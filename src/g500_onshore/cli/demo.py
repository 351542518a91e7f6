"""``g500 demo``: the harbour mission through ROS, recorded and analysed (``make demo``)."""
from __future__ import annotations

import argparse
from typing import Any

from .common import number_option


#: ``--time-factor`` of demo and soak: > 0, within ``config/limits.yaml commands.max_time_factor``
TIME_FACTOR = number_option("simulated seconds per wall second", lo=0.0, lo_open=True, limit="max_time_factor")


def register(subparsers: Any) -> argparse.ArgumentParser:
    m = subparsers.add_parser("demo", help="the harbour mission through ROS, analysed (what `make demo` runs)")
    m.add_argument("--scenario", default="harsh", metavar="NAME|FILE",
                   help="built-in scenario (paper, harsh) or a scenario YAML (default harsh)")
    m.add_argument("--out", metavar="DIR", help="run folder (default runs/<timestamp>)")
    m.add_argument("--time-factor", type=TIME_FACTOR, default=20.0,
                   help="simulated seconds per wall second (default 20)")
    m.set_defaults(run=run)
    return m


def run(args: argparse.Namespace) -> int:
    from ..params import load_scenario
    from ..ros.demo import run_demo

    load_scenario(args.scenario)        # a bad scenario is one line here, before ROS starts
    return run_demo(args.scenario, args.out, args.time_factor)
