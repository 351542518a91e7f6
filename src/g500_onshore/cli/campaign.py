"""``g500 campaign FILE.yaml [--workers N] [--scheduler ADDRESS [--connect-timeout S]] [--out DIR] [--json]``.

A grid of headless missions (SPEC section 10) on a local process pool (``--workers``, default
the number of CPUs) or on a running Dask cluster (``--scheduler tcp://HOST:PORT``). Exit
status: 0 every run passed, 1 some run failed, 2 bad input, 130 interrupted (every finished
row is kept; the same ``--out`` resumes).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from .common import CommandError, emit_json

__all__ = ["register", "run"]


def _workers(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of workers, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1 worker, got {n}")
    return n


def _seconds(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not (v > 0.0 and v < float("inf")):
        raise argparse.ArgumentTypeError(f"expected a finite number of seconds > 0, got {text!r}")
    return v


def register(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser("campaign", help="a grid of headless missions on a process pool or a Dask cluster",
                              description="Monte Carlo sweep of headless missions over a grid of scenario "
                                          "values and seeds (SPEC section 10).")
    p.add_argument("file", metavar="FILE.yaml", help="campaign file (name, scenario, grid, seeds, bars)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_workers, metavar="N", help="local worker processes (default: the CPUs)")
    where.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--connect-timeout", type=_seconds, default=10.0, metavar="S",
                   help="with --scheduler: how long to try reaching it (default 10 s)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/campaign-<name>-<timestamp>); "
                                                "an existing one is resumed")
    p.add_argument("--json", action="store_true", help="print one JSON summary with every run's results")
    p.set_defaults(run=run)
    return p


def run(args: argparse.Namespace) -> int:
    from ..sim.campaign import DaskCluster, LocalPool, default_workers, load_campaign, run_campaign, summary
    from ..sim.campaign.runs import warm_up

    spec = load_campaign(args.file)
    out = Path(args.out) if args.out else Path("runs") / f"campaign-{spec.name}-{time.strftime('%Y%m%d-%H%M%S')}"
    if args.scheduler:
        try:
            executor: Any = DaskCluster(args.scheduler, timeout=args.connect_timeout)
        except (ConnectionError, ValueError) as exc:
            raise CommandError(str(exc)) from None
    else:
        warm_up(fly_once=True)         # config/ read and code warmed here: the forked workers inherit it
        executor = LocalPool(args.workers or default_workers(), initializer=warm_up)
    print(f"campaign {spec.name}: {spec.runs} runs on a {executor.description}, results in {out}", file=sys.stderr)
    try:
        outcome = run_campaign(spec, executor, out, clock=time.perf_counter, progress=True)
    finally:
        executor.close()
    s = summary(outcome)
    if args.json:
        emit_json(s)
    else:
        print(f"campaign {s['name']}: {s['finished']} of {s['runs']} runs finished, {s['completed']} completed, "
              f"{s['passed']} passed, {len(s['failed'])} failed ({s['wall_time']:.1f} s)")
        for f in s["failed"][:10]:
            print("  failed: " + " ".join(f"{k}={v}" for k, v in f.items() if k != "reason") + f": {f['reason']}")
        print(f"  results: {out / 'results.csv'}\n  report:  {out / 'report.html'}")
    if outcome.interrupted:
        print(f"g500 campaign: interrupted: {s['finished']} of {s['runs']} runs kept in {out}; "
              f"run again with --out {out} to fly the rest", file=sys.stderr)
        return 130
    return 0 if s["passed"] == s["runs"] else 1
