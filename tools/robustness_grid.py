"""Run a campaign file's grid (SPEC section 10 format) over the headless simulator.

A bounded multiprocessing loop over ``trials.simulate.simulate_mission`` until ``g500
campaign`` lands: ``.venv/bin/python tools/robustness_grid.py config/campaigns/robustness.yaml
--workers 2 --out runs/robustness.csv [--filter link.delay=0.5] [--sample N]``.
Each run's randomness depends only on its case and seed.
"""
from __future__ import annotations

import argparse
import csv
import os
import random
import sys
import time
from dataclasses import replace
from multiprocessing import Pool

import yaml

from g500_onshore.params import load_controller, load_mission, load_yaml
from g500_onshore.trials.simulate import campaign_cases, scenario_case, simulate_mission

FIELDS = ("completed", "mission_time", "rmse", "mae", "sd", "max_abs", "depth_rmse", "saturation_share",
          "wall_time")


def run_case(args: tuple) -> dict:
    base, mode, mission_path, case, ctrl = args
    mission = load_mission(mission_path) if mission_path else load_mission()
    row = {}
    for k, v in case.items():                  # mapping values (current: {...}) as dotted columns
        if isinstance(v, dict):
            row.update({f"{k}.{kk}": vv for kk, vv in v.items()})
        else:
            row[k] = v
    try:
        sc = scenario_case(base, {**case, **({"mode": mode} if mode else {})})
        c = load_controller(mode=sc.mode)
        if ctrl:
            c = replace(c, extra={**c.extra, **ctrl})
        s = simulate_mission(mission, sc, controller=c).summary
        row.update({k: s[k] for k in FIELDS})
        row["error"] = ""
    except Exception as exc:  # noqa: BLE001 - one bad case must not stop the grid
        row.update({k: "" for k in FIELDS})
        row["error"] = f"{type(exc).__name__}: {exc}"
    return row


def summarize(rows: list[dict]) -> None:
    """Worst figures per (delay, current speed) cell and the bars of issue 11."""
    ok = [r for r in rows if not r["error"]]
    bad = [r for r in rows if r["error"]]
    for r in bad[:5]:
        print("  ERROR", r)
    cells: dict = {}
    for r in ok:
        cells.setdefault((float(r.get("link.delay", -1)), float(r.get("current.speed", -1))), []).append(r)
    print(f"{'delay':>6} {'cur':>5} {'runs':>5} {'done':>5} {'rmse max':>9} {'rmse p50':>9} {'depth max':>9} "
          f"{'time max':>8} {'sat max':>7}")
    for (d, c), rs in sorted(cells.items()):
        rm = sorted(float(r["rmse"]) for r in rs)
        print(f"{d:6.2f} {c:5.2f} {len(rs):5d} {sum(bool(r['completed']) for r in rs):5d} {rm[-1]:9.3f} "
              f"{rm[len(rm) // 2]:9.3f} {max(float(r['depth_rmse']) for r in rs):9.3f} "
              f"{max(float(r['mission_time']) for r in rs):8.0f} {max(float(r['saturation_share']) for r in rs):7.2f}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("campaign")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="runs/robustness.csv")
    ap.add_argument("--filter", action="append", default=[], help="key=value: keep only these cases")
    ap.add_argument("--set", action="append", default=[], help="key=value: a controller mode setting (ablation)")
    ap.add_argument("--sample", type=int, default=0, help="a seeded random sample of N cases")
    a = ap.parse_args(argv)
    camp = load_yaml(a.campaign, "campaign")
    todo = campaign_cases(camp)
    for f in a.filter:           # key=value, or alternatives key=v1|key2=v2,key3=v3 (any group)
        groups = [dict(p.split("=", 1) for p in g.split(",")) for g in f.split("|")]
        todo = [c for c in todo if any(all(str(c.get(k)) == v for k, v in g.items()) for g in groups)]
    if a.sample:
        todo = random.Random(11).sample(todo, min(a.sample, len(todo)))
    ctrl = {k: yaml.safe_load(v) for k, v in (x.split("=", 1) for x in a.set)}
    base, mode, mission = camp.get("scenario", "harsh"), camp.get("mode"), camp.get("mission")
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    t0 = time.time()
    rows = []
    with Pool(max(1, min(a.workers, 2))) as pool:
        for i, row in enumerate(pool.imap_unordered(run_case, [(base, mode, mission, c, ctrl) for c in todo], chunksize=4)):
            rows.append(row)
            if (i + 1) % 50 == 0:
                print(f"  {i + 1}/{len(todo)} runs, {time.time() - t0:.0f} s", file=sys.stderr)
    keys = [k for k in rows[0] if k not in FIELDS and k != "error"] if rows else []
    with open(a.out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys + list(FIELDS) + ["error"])
        w.writeheader()
        w.writerows(rows)
    print(f"{len(rows)} runs in {time.time() - t0:.0f} s -> {a.out}")
    summarize(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
