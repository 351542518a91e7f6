"""``g500 analyse BAG BAG ... --out DIR [--workers N] [--json]``: several trial bags analysed
in parallel on the campaign's local pool; ``DIR/summary.csv``, a report per bag and one
overlay report, ``DIR/report.html`` (a table row per bag, the tracks overlaid in
``DIR/fig_overlay.png``). ``--mission`` and ``--from/--to`` apply to every bag. ``--json``:
``summary`` (the CSV's rows) and ``trials``, a list of every analysed bag's indicators (as
``g500 analyse BAG --json`` gives them). Exit status 0 when every bag was analysed, 1 when
some could not be (each row says why)."""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from .common import CommandError, clamp_workers, emit_json

__all__ = ["run"]


def run(args: argparse.Namespace) -> int:
    from ..params import load_mission
    from ..sim.campaign import LocalPool, default_workers
    from ..sim.campaign.batch import analyse_bags

    bags = list(args.bag)
    if not getattr(args, "out", None):
        raise CommandError("several bags need --out DIR (summary.csv and a report per bag go there)")
    workers = clamp_workers(getattr(args, "workers", None), default_workers(), "analyse")
    from .common import given_origin

    mission = load_mission(args.mission, given_origin(args)) if getattr(args, "mission", None) else None
    t0 = time.perf_counter()
    with LocalPool(min(workers, len(bags))) as pool:
        rows = analyse_bags(bags, args.out, pool, mission=mission, navigation_topic=args.navigation_topic,
                            recover=bool(args.recover), progress=True, replay=mission is not None,
                            window=(getattr(args, "t_from", None), getattr(args, "t_to", None)))
    from ..trials.report import write_overlay

    overlay = write_overlay(rows, args.out)
    wall = time.perf_counter() - t0
    failed = [{"bag": r["bag"], "error": r["error"]} for r in rows if r["error"]]
    if args.json:
        trials = [json.loads((Path(r["report"]).parent / "metrics.json").read_text(encoding="utf-8"))
                  for r in rows if not r["error"]]
        emit_json({"bags": len(bags), "analysed": len(rows) - len(failed), "failed": failed,
                   "out": str(args.out), "report": str(overlay), "wall_time": wall, "summary": rows,
                   "trials": trials})
    else:
        for r in rows:
            if r["error"]:
                print(f"{r['bag']}: could not be analysed: {r['error']}")
            else:
                print(f"{r['bag']}: RMSE {r['rmse']:.4f} m, {r['samples']} samples, "
                      f"{'completed' if r['completed'] else 'NOT completed'}; report {r['report']}")
        print(f"{len(rows) - len(failed)} of {len(bags)} bags analysed; summary: {args.out}/summary.csv; "
              f"overlay report: {overlay}", file=sys.stderr)
    return 1 if failed else 0
