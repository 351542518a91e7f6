"""``g500 analyse BAG BAG ... --out DIR [--workers N] [--json]``: several trial bags analysed
in parallel on the campaign's local pool; ``DIR/summary.csv`` and a report per bag. Exit
status 0 when every bag was analysed, 1 when some could not be (each row says why)."""
from __future__ import annotations

import argparse
import sys
import time

from .common import CommandError, emit_json

__all__ = ["run"]


def run(args: argparse.Namespace) -> int:
    from ..params import load_mission
    from ..sim.campaign import LocalPool, default_workers
    from ..sim.campaign.batch import analyse_bags

    bags = list(args.bag)
    if not getattr(args, "out", None):
        raise CommandError("several bags need --out DIR (summary.csv and a report per bag go there)")
    workers = getattr(args, "workers", None)
    if workers is not None and workers < 1:
        raise CommandError(f"--workers must be >= 1, got {workers}")
    mission = load_mission(args.mission) if getattr(args, "mission", None) else None
    t0 = time.perf_counter()
    with LocalPool(min(workers or default_workers(), len(bags))) as pool:
        rows = analyse_bags(bags, args.out, pool, mission=mission, navigation_topic=args.navigation_topic,
                            recover=bool(args.recover), progress=True)
    wall = time.perf_counter() - t0
    failed = [{"bag": r["bag"], "error": r["error"]} for r in rows if r["error"]]
    if args.json:
        emit_json({"bags": len(bags), "analysed": len(rows) - len(failed), "failed": failed,
                        "out": str(args.out), "wall_time": wall, "summary": rows})
    else:
        for r in rows:
            if r["error"]:
                print(f"{r['bag']}: could not be analysed: {r['error']}")
            else:
                print(f"{r['bag']}: RMSE {r['rmse']:.4f} m, {r['samples']} samples, "
                      f"{'completed' if r['completed'] else 'NOT completed'}; report {r['report']}")
        print(f"{len(rows) - len(failed)} of {len(bags)} bags analysed; summary: {args.out}/summary.csv",
              file=sys.stderr)
    return 1 if failed else 0
