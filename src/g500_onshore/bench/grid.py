"""Issue 23's speed figures side by side in one run: the robustness grid, the whole
``g500 simulate --scenario harsh`` process and its loop against the speed peer, start-up.

* **grid**: a sample of ``config/campaigns/robustness_subgrid.yaml`` (every
  :data:`STRIDE`-th run, :data:`STRIDE` = 6: 144 of its 864 runs) flown on a local pool of
  2 workers exactly as a campaign flies it (``sim/campaign/runs.fly``), once on the readable
  loop and once on the compiled kernels (``sim/kernels.py``), alternated; every run's
  verdict, RMSE and mission time compared between the two. The sub-grid's wall (bar <= 20 s)
  and the whole grid's (5184 runs of ``robustness.yaml``, bar <= 120 s) are EXTRAPOLATED
  from the sample's wall (runs x sample wall / sample runs: the same missions, the same
  per-run cost; the whole grid has 3 seeds and 4 thruster cases where the sub-grid has 1 and 2);
* **peer**: the whole ``g500 simulate --scenario harsh`` process (start-up included; the
  command flies the readable loop) and the loop alone in this process (readable and on the
  kernels), best of 3, against Fossen's remus100 loop (``bench/simulate.py``) in the same run
  (bars >= 10x and >= 20x);
* **start-up**: ``g500 simulate`` start-up / ``python -c "import numpy"`` (bench/startup.py).
"""
from __future__ import annotations

import os
import resource
import time
from dataclasses import replace
from typing import Any

from ..params import CONFIG_DIR, load_mission, load_scenario
from ..sim.campaign import LocalPool, expand, load_campaign
from ..sim.campaign.runs import RunTask, fly, verdict, warm_up
from ..sim.loop import MissionLoop
from .figure import Bar, Figure
from .simulate import peer_path, peer_real_time_factor, process_real_time_factor
from .startup import BAR_RATIO, startup_times

SUBGRID = CONFIG_DIR / "campaigns" / "robustness_subgrid.yaml"
STRIDE = 12
WORKERS = 2
GRID_RUNS = 5184
SUBGRID_BAR, GRID_BAR = 20.0, 120.0
PEER_PROCESS_BAR, PEER_LOOP_BAR = 10.0, 20.0


def _warm_kernels() -> None:
    """A worker's initializer: the configuration and the kernels loaded before any run."""
    from ..sim import kernels

    warm_up()
    kernels.load()


def _children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _fly_sample(tasks: list[RunTask], kernels: bool) -> tuple[float, float, dict[int, dict[str, Any]]]:
    """(wall [s], the workers' CPU time [s], rows by run index) of the sample on the pool."""
    tasks = [replace(t, kernels=kernels) for t in tasks]
    c0 = _children_cpu()
    t0 = time.perf_counter()
    with LocalPool(WORKERS, initializer=_warm_kernels if kernels else warm_up) as pool:
        rows = {tasks[pos].index: res[1] for pos, res in pool.unordered(fly, tasks)}
    # the pool's processes are joined (reaped) when it closes: their CPU time is counted
    return time.perf_counter() - t0, _children_cpu() - c0, rows


def grid_figures() -> list[Figure]:
    spec = load_campaign(SUBGRID)
    runs = expand(spec)
    sample = runs[::STRIDE]
    tasks = [RunTask(r.index, spec.mission, r.scenario) for r in sample]
    warm_up(fly_once=True)
    from ..sim import kernels
    kernels.load()                          # in the parent: the forked workers inherit it
    wall_py, cpu_py, rows_py = _fly_sample(tasks, False)
    wall_k, cpu_k, rows_k = _fly_sample(tasks, True)
    same_verdict = all((verdict(rows_py[i], spec.bars) == "") == (verdict(rows_k[i], spec.bars) == "")
                       for i in rows_py)
    worst = 0.0
    for i, a in rows_py.items():
        b = rows_k[i]
        for key in ("rmse", "mission_time"):
            if a[key] == a[key]:        # not NaN
                worst = max(worst, abs(b[key] - a[key]) / max(abs(a[key]), 1e-12))
    n = len(sample)
    load = os.getloadavg()[0]
    note = (f"{n} of the sub-grid's {len(runs)} runs (every {STRIDE}th) on {WORKERS} local workers; "
            f"load average {load:.1f} on {os.cpu_count()} CPUs")
    return [
        Figure("grid sample wall, readable loop", wall_py, "s", note=note),
        Figure("grid sample wall, compiled kernels", wall_k, "s", note=note),
        Figure("grid sample: readable / kernels wall", wall_py / wall_k, "x", note="same run"),
        Figure("grid sample: readable / kernels CPU time of the workers", cpu_py / cpu_k, "x",
               note=f"{cpu_py:.1f} s / {cpu_k:.1f} s of CPU (what the machine's load does not change)"),
        Figure("robustness sub-grid (864 runs) on 2 workers, kernels: CPU time / 2 (extrapolated)",
               cpu_k / WORKERS * len(runs) / n, "s", note="the wall on a quiet machine"),
        Figure("robustness grid (5184 runs) on 2 workers, kernels: CPU time / 2 (extrapolated)",
               cpu_k / WORKERS * GRID_RUNS / n, "s", note="the wall on a quiet machine"),
        Figure("grid sample: runs with the same verdict on both loops", float(same_verdict), "", Bar(">=", 1.0),
               note=f"largest relative RMSE / mission time difference {worst:.1e} (bar 0.1 %)"),
        Figure("robustness sub-grid (864 runs) wall on 2 workers, kernels (extrapolated)",
               wall_k * len(runs) / n, "s", Bar("<=", SUBGRID_BAR), note=f"from the sample: {note}"),
        Figure("robustness sub-grid (864 runs) wall on 2 workers, readable (extrapolated)",
               wall_py * len(runs) / n, "s", note="before"),
        Figure("robustness grid (5184 runs) wall on 2 workers, kernels (extrapolated)",
               wall_k * GRID_RUNS / n, "s", Bar("<=", GRID_BAR), note=f"from the sample: {note}"),
        Figure("robustness grid (5184 runs) wall on 2 workers, readable (extrapolated)",
               wall_py * GRID_RUNS / n, "s", note="before"),
    ]


def _loop_rtf(kernels: bool) -> float:
    mission, sc = load_mission(), load_scenario("harsh")
    loop = MissionLoop(mission, sc, kernels=kernels).run()
    return loop.summary()["real_time_factor"]


def peer_figures(repeats: int = 3) -> list[Figure]:
    peer = peer_path()
    from ..sim import kernels
    kernels.load()
    proc, loop_py, loop_k, theirs = [], [], [], []
    for _ in range(repeats):
        proc.append(process_real_time_factor(("--scenario", "harsh"))[2])
        loop_py.append(_loop_rtf(False))
        loop_k.append(_loop_rtf(True))
        if peer is not None:
            theirs.append(peer_real_time_factor(peer))
    out = [Figure("g500 simulate --scenario harsh whole process: real-time factor", max(proc), "x",
                  note=f"best of {repeats}, readable loop"),
           Figure("harsh loop alone, readable: real-time factor", max(loop_py), "x", note=f"best of {repeats}"),
           Figure("harsh loop alone, compiled kernels: real-time factor", max(loop_k), "x", note=f"best of {repeats}")]
    if not theirs:
        return out + [Figure("speed peer not found: ratios not measured", None, "")]
    p = max(theirs)
    return out + [
        Figure("PythonVehicleSimulator remus100 loop: real-time factor (peer)", p, "x", note="same run"),
        Figure("harsh whole process / peer", max(proc) / p, "x", Bar(">=", PEER_PROCESS_BAR)),
        Figure("harsh loop alone (readable) / peer", max(loop_py) / p, "x", Bar(">=", PEER_LOOP_BAR)),
        Figure("harsh loop alone (kernels) / peer", max(loop_k) / p, "x", Bar(">=", PEER_LOOP_BAR)),
    ]


def startup_figures() -> list[Figure]:
    sim, numpy_ = startup_times(runs=3)
    sim.sort()
    numpy_.sort()
    ratio = sim[1] / numpy_[1]
    return [Figure("g500 simulate start-up / numpy import (medians of 3)", ratio, "x", Bar("<=", BAR_RATIO))]


def figures() -> list[Figure]:
    return grid_figures() + peer_figures() + startup_figures()
