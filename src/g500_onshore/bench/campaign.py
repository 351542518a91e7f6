"""Benchmark figures of campaigns (issue 12): local pool scaling and per-run overhead.

The same campaign (the default harbour mission in the harsh scenario, :data:`RUNS` seeds) is
flown on a pool of 1 worker and of 2 workers, alternated :data:`ROUNDS` times in the same call
(the fastest campaign of each counts):

* missions per minute of each, and their ratio (bar: 2 workers >= 1.7x one worker);
* per-run overhead = campaign wall time x workers / runs - one mission's own loop time (the
  mean of the runs' ``wall_time``, measured in the same campaign), as a share of that loop
  time (bar <= 5 %). The campaign wall time includes starting the pool.

The machine's 1-minute load average is printed beside them (the box is shared), and, as a
peer, the same missions flown one after the other in this process: the share of the overhead
that is each mission's own set-up outside its loop.

The runs fly on the readable loop (``--engine readable``, 0.2-1 s a mission here), what
these bars were set for: on the fast engine, campaigns' default since issue 23, a harbour
mission takes about 10 ms and 40 of them measure the pool's start-up, not how runs are dealt
out (1.1-1.2x, overhead 8.5-11.5 %; on the readable loop 1.98x and 2.0 %, 24 Dec). The fast
engine's campaigns have their own figures (the robustness grid's wall time, ``bench/grid.py``).
"""
from __future__ import annotations

import math
import os
import tempfile
import time
from pathlib import Path

from ..params import config_path
from ..sim.campaign import LocalPool, expand, parse_campaign, run_campaign
from ..sim.campaign.runs import RunTask, fly, warm_up
from .figure import Bar, Figure

#: the loop these figures are about (see the module docstring)
ENGINE = "readable"
#: 40 runs: with 16, the tail (one worker idle while the other flies the last mission, about
#: half a mission per worker) was ~3 % of the figure, more than what a run's distribution costs
RUNS = 40
ROUNDS = 2


def _campaign(workers: int, out: Path) -> tuple[float, float, int]:
    """(campaign wall time [s], mean mission loop time [s], completed runs)."""
    spec = parse_campaign({"name": f"bench{workers}", "mission": str(config_path("mission_harbour.yaml")),
                           "scenario": "harsh", "mode": "pathframe", "seeds": RUNS})
    t0 = time.perf_counter()
    warm_up(fly_once=True)
    with LocalPool(workers, initializer=warm_up) as pool:
        outcome = run_campaign(spec, pool, out, clock=time.perf_counter, progress=False, report=False,
                               engine=ENGINE)
    wall = time.perf_counter() - t0
    rows = outcome.ordered()
    loops = [r["wall_time"] for r in rows if math.isfinite(r["wall_time"])]
    return wall, sum(loops) / len(loops), sum(bool(r["completed"]) for r in rows)


def _in_process() -> float:
    """A peer: the same missions flown one after the other in this process (no pool, no
    campaign), their wall time beyond their loop time, as a share of the loop time [%]: the
    part of the overhead that is the mission's own set-up."""
    spec = parse_campaign({"name": "bench0", "mission": str(config_path("mission_harbour.yaml")),
                           "scenario": "harsh", "mode": "pathframe", "seeds": RUNS})
    tasks = [RunTask(r.index, spec.mission, r.scenario, engine=ENGINE) for r in expand(spec)]
    warm_up(fly_once=True)
    t0 = time.perf_counter()
    loops = [fly(t)[1]["wall_time"] for t in tasks]
    wall = time.perf_counter() - t0
    return (wall - sum(loops)) / sum(loops) * 100.0


def figures() -> list[Figure]:
    load0 = os.getloadavg()[0]
    best: dict[int, tuple[float, float, int]] = {}
    with tempfile.TemporaryDirectory() as d:
        for rnd in range(ROUNDS):                 # alternated, best of each: the box is shared
            for workers in (1, 2):
                got = _campaign(workers, Path(d) / f"{workers}-{rnd}")
                if workers not in best or got[0] < best[workers][0]:
                    best[workers] = got
    (w1, loop1, ok1), (w2, loop2, ok2) = best[1], best[2]
    inproc = _in_process()
    load1 = os.getloadavg()[0]
    mpm1, mpm2 = 60.0 * RUNS / w1, 60.0 * RUNS / w2
    over1 = (w1 * 1 / RUNS - loop1) / loop1 * 100.0
    over2 = (w2 * 2 / RUNS - loop2) / loop2 * 100.0
    note = f"{RUNS} harsh harbour missions; load average {load0:.1f} -> {load1:.1f} on {os.cpu_count()} CPUs"
    ok = ok1 == ok2 == RUNS
    return [
        Figure("campaign: missions per minute, 1 local worker", mpm1, "1/min", note=note),
        Figure("campaign: missions per minute, 2 local workers", mpm2, "1/min", note=note),
        Figure("campaign: 2 workers / 1 worker missions per minute", mpm2 / mpm1, "x", Bar(">=", 1.7),
               condition=ok, note=note),
        Figure("campaign: per-run overhead, 1 worker (share of a mission's loop time)", over1, "%",
               note=f"mission loop time {loop1:.2f} s"),
        Figure("campaign: per-run overhead, 2 workers (share of a mission's loop time)", over2, "%", Bar("<=", 5.0),
               condition=ok, note=f"mission loop time {loop2:.2f} s; {note}"),
        Figure("campaign: a mission's own set-up beyond its loop, in process (no pool)", inproc, "%",
               note="peer of the per-run overhead: simulate_mission outside its loop"),
    ]
