"""Issue 23's speed figures side by side in one run: the robustness grid on both engines, the
harsh loop against the speed peer, start-up.

* **grid**: the whole 864-run sub-grid (``config/campaigns/robustness_subgrid.yaml``) and the
  whole 5184-run grid (``robustness.yaml``) flown as ``g500 campaign --workers 2`` flies them
  (:func:`~g500_onshore.sim.campaign.run_campaign` on a local pool of 2 workers, results.csv
  written, no report), on the fast engine (``sim/fastloop.py``): walls MEASURED, pool start and
  the parent's warm-up (numba's import, the kernel's cache) included (bars <= 20 s and
  <= 120 s). Beside them in the same run, the readable engine on a sample of the sub-grid
  (every :data:`STRIDE`-th run), its wall extrapolated to both grids (the same missions at
  the same cost per run), and every sampled run's verdict, RMSE and mission time compared
  with the fast engine's row of the same run (bar: all verdicts equal, differences <= 0.1 %);
  the fast sub-grid's rows are also checked against the fast grid's rows of the same cells.
* **peer**: the whole ``g500 simulate --scenario harsh`` process (start-up included; the
  command flies the readable loop and never imports numba) and the loop alone in this
  process, readable and fast, best of 3, against Fossen's remus100 loop (``bench/simulate.py``,
  used from ``../shared/peers/``) in the same run (bars >= 10x and >= 20x);
* **start-up**: ``g500 simulate`` start-up / ``python -c "import numpy"`` (bench/startup.py),
  and whether ``g500 simulate``'s process imports numba (it must not).
"""
from __future__ import annotations

import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from typing import Any

from ..params import CONFIG_DIR, load_bridge, load_controller, load_mission, load_scenario, load_vehicle
from ..sim.campaign import LocalPool, expand, load_campaign, run_campaign
from ..sim.campaign.runs import RunTask, fly, verdict, warm_up
from ..sim.loop import simulate_mission
from .figure import Bar, Figure
from .simulate import REPO_ROOT, peer_path, peer_real_time_factor, process_real_time_factor
from .startup import BAR_RATIO, startup_times

SUBGRID = CONFIG_DIR / "campaigns" / "robustness_subgrid.yaml"
GRID = CONFIG_DIR / "campaigns" / "robustness.yaml"
STRIDE = 12
WORKERS = 2
SUBGRID_BAR, GRID_BAR = 20.0, 120.0
PEER_PROCESS_BAR, PEER_LOOP_BAR = 10.0, 20.0
TOLERANCE = 1e-3


def _children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _campaign(path: Any, engine: str) -> tuple[float, float, dict[tuple, dict[str, Any]]]:
    """(wall [s], the workers' CPU [s], rows by (grid values, seed)) of a whole campaign as
    ``g500 campaign --workers 2 --engine ENGINE`` flies it (its parent's warm-up included)."""
    spec = load_campaign(path)
    c0 = _children_cpu()
    t0 = time.perf_counter()
    warm_up(fly_once=True, engine=engine)
    with tempfile.TemporaryDirectory(prefix="g500-bench-grid-") as out, \
            LocalPool(WORKERS, initializer=warm_up) as pool:
        outcome = run_campaign(spec, pool, out, clock=time.perf_counter, progress=False, report=False,
                               engine=engine)
    wall = time.perf_counter() - t0
    rows = {_key(spec.keys, r): r for r in outcome.ordered()}
    return wall, _children_cpu() - c0, rows


def _key(keys: tuple[str, ...], row: dict[str, Any]) -> tuple:
    return tuple(repr(row[k]) for k in keys) + (row["seed"],)


def _sample_readable(spec: Any, runs: list) -> tuple[float, float, dict[int, dict[str, Any]]]:
    tasks = [RunTask(r.index, spec.mission, r.scenario, engine="readable") for r in runs[::STRIDE]]
    c0 = _children_cpu()
    t0 = time.perf_counter()
    with LocalPool(WORKERS, initializer=warm_up) as pool:
        rows = {tasks[pos].index: res[1] for pos, res in pool.unordered(fly, tasks)}
    return time.perf_counter() - t0, _children_cpu() - c0, rows


def _worst(a: dict[str, Any], b: dict[str, Any]) -> float:
    """The largest relative difference of RMSE and mission time between two rows."""
    w = 0.0
    for k in ("rmse", "mission_time"):
        x, y = float(a[k]), float(b[k])
        if math.isnan(x) or math.isnan(y):
            w = max(w, 0.0 if math.isnan(x) and math.isnan(y) else math.inf)
        else:
            w = max(w, abs(x - y) / max(abs(x), 1e-12))
    return w


def grid_figures() -> list[Figure]:
    sub = load_campaign(SUBGRID)
    sub_runs = expand(sub)
    grid = load_campaign(GRID)
    load0 = os.getloadavg()[0]
    wall_sub, cpu_sub, rows_sub = _campaign(SUBGRID, "fast")
    wall_grid, cpu_grid, rows_grid = _campaign(GRID, "fast")
    wall_py, cpu_py, rows_py = _sample_readable(sub, sub_runs)
    load1 = os.getloadavg()[0]
    n = len(rows_py)
    # the readable sample against the fast sub-grid's rows of the same runs
    by_index = {r.index: _key(sub.keys, {**dict(zip(sub.keys, r.values)), "seed": r.seed}) for r in sub_runs}
    verdicts = worst = 0.0
    same = 0
    for i, row in rows_py.items():
        f = rows_sub[by_index[i]]
        same += (verdict(row, sub.bars) == "") == bool(f["passed"])
        worst = max(worst, _worst(row, f))
    verdicts = same / n if n else math.nan
    # the sub-grid's cells inside the grid: identical rows on the fast engine (the same runs)
    cross = 0
    cross_worst = 0.0
    for r in sub_runs:
        s = rows_sub[by_index[r.index]]
        g_key = _grid_key(grid.keys, s, sub.keys)
        if g_key in rows_grid:
            cross += 1
            cross_worst = max(cross_worst, _worst(s, rows_grid[g_key]))
    fast_runs = sum(1 for r in list(rows_sub.values()) + list(rows_grid.values()) if r.get("error") == "")
    note = f"{WORKERS} local workers, load average {load0:.1f} -> {load1:.1f} on {os.cpu_count()} CPUs"
    return [
        Figure("robustness sub-grid (864 runs) wall on 2 workers, fast engine", wall_sub, "s",
               Bar("<=", SUBGRID_BAR), note=f"measured, the whole campaign; {note}"),
        Figure("robustness grid (5184 runs) wall on 2 workers, fast engine", wall_grid, "s",
               Bar("<=", GRID_BAR), note=f"measured, the whole campaign; {note}"),
        Figure("robustness grid: CPU time of the workers / 2, fast engine", cpu_grid / WORKERS, "s",
               note="the wall on a quiet machine"),
        Figure("robustness sub-grid (864 runs) wall on 2 workers, readable (extrapolated)",
               wall_py * len(sub_runs) / n, "s", note=f"{n} of its runs (every {STRIDE}th), same run"),
        Figure("robustness grid (5184 runs) wall on 2 workers, readable (extrapolated)",
               wall_py * grid.runs / n, "s", note="before"),
        Figure("grid: readable / fast CPU time per run", (cpu_py / n) / (cpu_grid / grid.runs), "x",
               note=f"{cpu_py / n * 1e3:.1f} ms / {cpu_grid / grid.runs * 1e3:.1f} ms of CPU per run"),
        Figure("readable sample vs fast sub-grid: share of runs with the same verdict", verdicts, "",
               Bar(">=", 1.0), note=f"{n} runs; largest relative RMSE / mission time difference {worst:.1e}"),
        Figure("readable sample vs fast sub-grid: largest relative RMSE / mission time difference", worst, "",
               Bar("<=", TOLERANCE)),
        Figure("fast sub-grid vs fast grid, the same cells: largest relative difference", cross_worst, "",
               Bar("<=", 0.0), note=f"{cross} cells in both"),
        Figure("runs of both fast campaigns without error", float(fast_runs), "",
               Bar(">=", float(len(rows_sub) + len(rows_grid)))),
    ]


def _grid_key(grid_keys: tuple[str, ...], sub_row: dict[str, Any], sub_keys: tuple[str, ...]) -> tuple:
    """The robustness grid's key of a sub-grid row (the sub-grid names the thrusters by one
    ``plant`` mapping, the grid by two keys)."""
    vals: dict[str, Any] = {k: sub_row[k] for k in sub_keys}
    plant = vals.pop("plant", None)
    if isinstance(plant, dict):
        vals["plant.thruster_time_constant"] = plant.get("thruster_time_constant")
        vals["plant.thrust_scale"] = plant.get("thrust_scale")
    try:
        return tuple(repr(vals[k]) for k in grid_keys) + (sub_row["seed"],)
    except KeyError:
        return ()


def _loop_rtf(engine: str) -> float:
    mission, sc = load_mission(), load_scenario("harsh")
    kw = dict(vehicle=load_vehicle(), controller=load_controller(), bridge=load_bridge())
    if engine == "fast":
        from ..sim.fastloop import simulate_fast

        return simulate_fast(mission, sc, **kw).summary["real_time_factor"]
    return simulate_mission(mission, sc, **kw).summary["real_time_factor"]


def peer_figures(repeats: int = 3) -> list[Figure]:
    peer = peer_path()
    _loop_rtf("fast")                       # numba imported, the kernel loaded: not timed
    proc, loop_py, loop_f, theirs = [], [], [], []
    for _ in range(repeats):
        proc.append(process_real_time_factor(("--scenario", "harsh"))[2])
        loop_py.append(_loop_rtf("readable"))
        loop_f.append(_loop_rtf("fast"))
        if peer is not None:
            theirs.append(peer_real_time_factor(peer))
    out = [Figure("g500 simulate --scenario harsh whole process: real-time factor", max(proc), "x",
                  note=f"best of {repeats}, readable loop"),
           Figure("harsh loop alone, readable: real-time factor", max(loop_py), "x", note=f"best of {repeats}"),
           Figure("harsh loop alone, fast engine: real-time factor", max(loop_f), "x",
                  note=f"best of {repeats}; MissionLoop built + one kernel call")]
    if not theirs:
        return out + [Figure("speed peer not found: ratios not measured", None, "")]
    p = max(theirs)
    return out + [
        Figure("PythonVehicleSimulator remus100 loop: real-time factor (peer)", p, "x", note="same run"),
        Figure("harsh whole process / peer", max(proc) / p, "x", Bar(">=", PEER_PROCESS_BAR),
               note="g500 simulate keeps the readable loop (no numba import at start-up)"),
        Figure("harsh loop alone (readable) / peer", max(loop_py) / p, "x"),
        Figure("harsh loop alone (fast engine) / peer", max(loop_f) / p, "x", Bar(">=", PEER_LOOP_BAR)),
    ]


def _simulate_imports_numba() -> bool:
    code = ("import runpy, sys; sys.argv = ['g500', 'simulate', '--scenario', 'paper', '--json']; "
            "import io, contextlib\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try:\n        runpy.run_module('g500_onshore.cli', run_name='__main__')\n"
            "    except SystemExit:\n        pass\n"
            "print('numba' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], cwd=str(REPO_ROOT), capture_output=True, text=True,
                          check=False)
    return done.stdout.strip().splitlines()[-1:] == ["True"]


def startup_figures() -> list[Figure]:
    sim, numpy_ = startup_times(runs=3)
    sim.sort()
    numpy_.sort()
    ratio = sim[1] / numpy_[1]
    return [Figure("g500 simulate start-up / numpy import (medians of 3)", ratio, "x", Bar("<=", BAR_RATIO)),
            Figure("g500 simulate imports numba", float(_simulate_imports_numba()), "", Bar("<=", 0.0))]


def figures() -> list[Figure]:
    return grid_figures() + peer_figures() + startup_figures()
