"""``g500 campaign FILE.yaml [--workers N] [--scheduler ADDRESS [--connect-timeout S]] [--out DIR] [--force] [--json]
[--engine fast|readable]``.

A grid of headless missions (SPEC section 10) on a local process pool (``--workers``, default
the number of CPUs; more than the CPUs are clamped to them, with a note) or on a running Dask
cluster (``--scheduler tcp://HOST:PORT``). Exit status: 0 every run passed, 1 some run failed,
2 bad input (also: ``--out`` holds another campaign, see ``--force``), 130 interrupted (every
finished row is kept; the same ``--out`` resumes the same campaign).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from .common import CommandError, clamp_workers, emit_json, number_option, workers_option

__all__ = ["register", "run"]


_seconds = number_option("a number of seconds", lo=0.0, lo_open=True, limit="max_wait", unit="s")


def register(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser("campaign", help="a grid of headless missions on a process pool or a Dask cluster",
                              description="Monte Carlo sweep of headless missions over a grid of scenario "
                                          "values and seeds (SPEC section 10).")
    p.add_argument("file", metavar="FILE.yaml", help="campaign file (name, scenario, grid, seeds, bars)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=workers_option, metavar="N",
                       help="local worker processes (default and most: the CPUs)")
    where.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--connect-timeout", type=_seconds, default=10.0, metavar="S",
                   help="with --scheduler: how long to try reaching it (default 10 s)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/campaign-<name>-<timestamp>); "
                                                "an existing one of the same campaign is resumed")
    p.add_argument("--force", action="store_true",
                   help="start over in --out even if it holds another campaign (its outputs are moved to "
                        "--out/previous-<time>/)")
    p.add_argument("--json", action="store_true", help="print one JSON summary with every run's results")
    p.add_argument("--engine", choices=("fast", "readable"), default="fast",
                   help="fast (default): each mission in one compiled call where it is supported, else the "
                        "readable loop; readable: the readable loop only (the same figures, docs/performance.md)")
    p.set_defaults(run=run)
    return p


def run(args: argparse.Namespace) -> int:
    from ..sim.campaign import (CampaignMismatch, DaskCluster, LocalPool, check_out, default_workers, load_campaign,
                                mismatch, run_campaign, summary)
    from ..sim.campaign.runs import warm_up

    spec = load_campaign(args.file)
    out = Path(args.out) if args.out else Path("runs") / f"campaign-{spec.name}-{time.strftime('%Y%m%d-%H%M%S')}"
    force = bool(getattr(args, "force", False))
    _, diffs = check_out(spec, out)
    if diffs and not force:         # before any worker starts
        raise CommandError(str(mismatch(out, diffs)))
    if args.scheduler:
        try:
            executor: Any = DaskCluster(args.scheduler, timeout=args.connect_timeout)
        except (ConnectionError, ValueError) as exc:
            raise CommandError(str(exc)) from None
    else:
        # config/ read and code warmed here (the fast engine's kernel loaded): the forked workers inherit it
        warm_up(fly_once=True, engine=args.engine)
        executor = LocalPool(clamp_workers(args.workers, default_workers(), "campaign"), initializer=warm_up)
    print(f"campaign {spec.name}: {spec.runs} runs on a {executor.description}, results in {out} "
          f"(engine {args.engine})", file=sys.stderr)
    try:
        outcome = run_campaign(spec, executor, out, clock=time.perf_counter, progress=True, force=force,
                               engine=args.engine)
    except CampaignMismatch as exc:
        raise CommandError(str(exc)) from None
    finally:
        executor.close()
    if outcome.moved_to is not None:
        print(f"g500 campaign: --force: the earlier outputs of {out} are in {outcome.moved_to}", file=sys.stderr)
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
