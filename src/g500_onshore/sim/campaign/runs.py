"""One campaign run: a headless mission (:func:`sim.loop.simulate_mission`) of the
applied scenario, in whichever process the executor chose.

A run's randomness comes only from its scenario mapping (its case and its seed, see
``grid.expand``), so the same run gives the same figures in any worker, pool or cluster, and
on either engine: ``fast`` (the default: :func:`sim.fastloop.simulate_fast`, one compiled call
per mission where :func:`sim.fastloop.supports` says so, else the readable loop) or
``readable`` (:func:`sim.loop.simulate_mission`); the two give identical figures
(``test/unit/sim/test_fastloop.py``, ``docs/performance.md``). The
configuration the controller believes (vehicle, controller, bridge) is read once per worker
process and reused by every mission that worker flies.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping, Sequence

from ...params import BridgeSettings, load_bridge
from ...params import (ControllerParams, MissionSpec, VehicleParams, load_controller, load_vehicle, parse_mission,
                       parse_scenario)
from ..loop import simulate_mission

__all__ = ["RunTask", "METRICS", "ENGINES", "DEFAULT_ENGINE", "fly", "error_row", "verdict", "warm_up"]

#: the campaign engines (``g500 campaign --engine``): the same figures, the fast one in one
#: compiled call per mission (``sim/fastloop.py``)
ENGINES = ("fast", "readable")
DEFAULT_ENGINE = "fast"

#: The figures of a run, as results.csv names them (after the grid keys and the seed).
METRICS = ("completed", "mission_time", "rmse", "mae", "sd", "max_abs", "depth_rmse", "saturation_share",
           "wall_time")


@dataclass(frozen=True)
class RunTask:
    """What a worker needs to fly one run (picklable: plain data only)."""

    index: int
    mission: MissionSpec
    scenario: dict[str, Any]
    kernels: bool = False          # readable engine: on sim/kernels.py's compiled kernels (the same figures)
    engine: str = DEFAULT_ENGINE   # "fast" (sim/fastloop.py, where it supports the run) | "readable"


@lru_cache(maxsize=None)
def _vehicle() -> VehicleParams:
    return load_vehicle()


@lru_cache(maxsize=None)
def _bridge() -> BridgeSettings:
    return load_bridge()


@lru_cache(maxsize=None)
def _controller(mode: str | None) -> ControllerParams:
    return load_controller(mode=mode)


def warm_up(fly_once: bool = False, engine: str = "readable") -> None:
    """Read the configuration once in this process (a pool worker's initializer); with
    ``fly_once``, also fly one second of a short mission, so that a process forked from this
    one starts its first real mission warm (caches filled, code paths run once; with the
    ``fast`` engine, numba imported and the compiled kernel loaded from its disk cache)."""
    _vehicle(), _bridge(), _controller(None)
    if fly_once:
        mission = parse_mission({"waypoints": [[0.0, 0.0, 1.0], [10.0, 0.0, 1.0]]}, "warm-up")
        scenario = parse_scenario({"name": "warm-up", "max_time": 1.0})
        simulate_mission(mission, scenario, vehicle=_vehicle(), controller=_controller(None), bridge=_bridge())
        if engine == "fast":
            from ..fastloop import available, simulate_fast

            if available():
                simulate_fast(mission, scenario, vehicle=_vehicle(), controller=_controller(None), bridge=_bridge())


def error_row(message: str) -> dict[str, Any]:
    """The figures of a run that raised: not completed, no numbers, the error."""
    row: dict[str, Any] = {k: math.nan for k in METRICS}
    row["completed"] = False
    row["error"] = message
    return row


def fly(task: RunTask) -> tuple[int, dict[str, Any]]:
    """Fly one run; ``(task.index, figures)``. A run that raises is returned with its error
    (``error`` is ``""`` otherwise): the campaign records it and goes on."""
    try:
        scenario = parse_scenario(task.scenario)
        # the plant (coefficients, thruster lag, thrust scale) is the scenario's own
        kw = dict(vehicle=_vehicle(), controller=_controller(scenario.mode), bridge=_bridge())
        if task.engine == "fast" and not task.kernels:
            from ..fastloop import simulate_fast

            s = simulate_fast(task.mission, scenario, **kw).summary
        else:
            s = simulate_mission(task.mission, scenario, kernels=task.kernels, **kw).summary
    except Exception as exc:  # noqa: BLE001 - a run's failure is data of the campaign
        return task.index, error_row(f"{type(exc).__name__}: {exc}")
    row = {k: s[k] for k in METRICS}
    row["completed"] = bool(row["completed"])
    for k in METRICS[1:]:
        row[k] = float(row[k]) if row[k] is not None else math.nan
    row["error"] = ""
    return task.index, row


def verdict(row: Mapping[str, Any], bars: Sequence[tuple[str, float]]) -> str:
    """Why a run fails (``""``: it passes): it must have completed without error and be
    within every bar (a non-finite figure is never within one)."""
    if row.get("error"):
        return f"error: {row['error']}"
    if not row.get("completed"):
        return "not completed"
    for k, limit in bars:
        v = row.get(k)
        if v is None or not math.isfinite(float(v)) or float(v) > limit:
            return f"{k} {float(v) if v is not None else math.nan:.4g} > {limit:g}"
    return ""
