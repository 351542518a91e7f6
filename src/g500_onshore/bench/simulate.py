"""Benchmark figures of the headless closed loop (``sim/loop.py``), SPEC section 8.

* the Table 4 bars of the default mission (``paper`` and ``harsh``) and the in-loop
  real-time factor (the loop alone, ``simulate_mission``'s own wall time);
* the bridge's control cycle time on a recorded mission's navigation stream (:func:`cycle_times`);
* the speed peer: the real-time factor of the WHOLE ``g500 simulate`` process on the default
  mission (mission time / process wall time, interpreter start-up and imports included)
  beside Fossen's PythonVehicleSimulator (remus100 in its own loop, start-up not counted),
  measured in the same run, and their ratio against the SPEC bar (>= 10x). The peer is used
  from outside the project (``shared/peers/`` beside the repository, see :func:`peer_path`);
  when it is missing the figure says so and ours is reported alone.
"""
from __future__ import annotations

import json
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ..gnc.cycle import ControlCycle
from ..params import load_bridge
from ..params import CONFIG_DIR, load_controller, load_mission, load_scenario, load_vehicle
from ..sim.loop import simulate_mission
from .figure import Bar, Figure, percentile

REPO_ROOT = CONFIG_DIR.parent
PEER_RELATIVE = Path("shared") / "peers" / "PythonVehicleSimulator" / "src"
#: SPEC 8: the whole ``g500 simulate`` process at >= 10x the peer's real-time factor.
PEER_RATIO_BAR = 10.0

#: Fossen's reference loop (shared/peers/README.md): its own closed loop, no start-up counted.
_PEER_LOOP = """
import json, sys, time
sys.path.insert(0, sys.argv[1])
from python_vehicle_simulator.vehicles import remus100
from python_vehicle_simulator.lib.mainLoop import simulate
N, dt = 3000, 0.02
v = remus100("depthHeadingAutopilot", 30, 50, 1525, 0.5, 170)
t0 = time.perf_counter(); simulate(N, dt, v); wall = time.perf_counter() - t0
print(json.dumps({"sim_time": N * dt, "wall": wall}))
"""


class _NavCollector:
    """A recorder that keeps only the navigation as the bridge received it."""

    def __init__(self) -> None:
        self.nav_in: list[tuple[float, Any]] = []

    def nav(self, t: float, sample: Any) -> None:
        self.nav_in.append((t, sample))

    def __getattr__(self, name: str) -> Any:      # path, ground_truth, setpoints, ... ignored
        return lambda *a, **k: None


def cycle_times(scenario: str = "harsh") -> np.ndarray:
    """Wall time [s] of each bridge control cycle on a recorded mission's navigation stream.

    One cycle = the EKF gating/update of the navigation messages that arrived since the last
    cycle + ``ControlCycle.step`` (estimate, guidance, control, allocation, arbiter): what the
    bridge node does every 0.1 s. The stream is recorded from a headless run, then replayed
    into a fresh cycle (open loop: the work per cycle is the same).
    """
    mission = load_mission()
    sc = load_scenario(scenario)
    rec = _NavCollector()
    simulate_mission(mission, sc, recorder=rec)
    controller = load_controller(mode=sc.mode)
    cyc = ControlCycle(vehicle=load_vehicle(), controller=controller, mission=mission, settings=load_bridge(),
                       autostart=True)
    period = 1.0 / controller.rate_hz
    out = []
    i, n = 0, len(rec.nav_in)
    clock = time.perf_counter
    t_end = rec.nav_in[-1][0] if n else 0.0
    k = 0
    while k * period <= t_end + 1e-9:
        now = k * period
        t0 = clock()
        while i < n and rec.nav_in[i][0] <= now + 1e-9:
            cyc.on_navigation(rec.nav_in[i][1], rec.nav_in[i][0])
            i += 1
        cyc.step(now)
        out.append(clock() - t0)
        k += 1
    return np.asarray(out)


#: the missions whose real-time factor has a bar (best of 3 runs)
TIMED = ("paper/paper", "harsh/pathframe")


def mission_figures() -> list[Figure]:
    """Headless default mission: the Table 4 bars and the in-loop real-time factor (best of 3)."""
    out = []
    mission = load_mission()
    for name, mode, bar_rmse in (("paper", "paper", 0.03), ("harsh", "pathframe", 0.10), ("harsh", "paper", None)):
        sc = replace(load_scenario(name), mode=mode)
        s = simulate_mission(mission, sc).summary
        tag = f"{name}/{mode}"
        if tag in TIMED:
            # the same deterministic mission twice more: its real-time factor is the best of 3
            # (the machine is shared; one run drifts by tens of percent)
            s["real_time_factor"] = max([s["real_time_factor"]] + [
                simulate_mission(mission, sc).summary["real_time_factor"] for _ in range(2)])
        done = bool(s["completed"])
        if bar_rmse is not None:
            out.append(Figure(f"headless {tag}: cross-track RMSE (true)", s["rmse"], "m", Bar("<=", bar_rmse),
                              condition=done))
        else:
            out.append(Figure(f"headless {tag}: cross-track RMSE (true, for comparison)", s["rmse"], "m"))
        if name == "harsh":
            best = mode == "pathframe"
            out.append(Figure(f"headless {tag}: mission time", s["mission_time"], "s",
                              Bar("<=", 300.0) if best else None, condition=done))
            out.append(Figure(f"headless {tag}: depth RMS after reaching depth", s["depth_rmse"], "m",
                              Bar("<=", 0.2) if best else None))
        if tag == "paper/paper":
            out.append(Figure("headless default mission: real-time factor", s["real_time_factor"], "x",
                              Bar(">=", 1000.0)))
        elif tag == "harsh/pathframe":
            out.append(Figure(f"headless {tag}: real-time factor", s["real_time_factor"], "x", Bar(">=", 1000.0)))
    return out


def cycle_figures() -> list[Figure]:
    ct = cycle_times("harsh") * 1e3
    out = []
    for q in (50, 90, 99, 99.9):
        out.append(Figure(f"bridge control cycle (EKF + guidance + control + allocation), p{q:g}",
                          percentile(ct, q), "ms", Bar("<=", 1.0) if q == 99 else None))
    out.append(Figure("bridge control cycle, max", float(ct.max()), "ms"))
    return out


def peer_path(root: Path = REPO_ROOT) -> Path | None:
    """``shared/peers/PythonVehicleSimulator/src`` beside the repository: ``../shared/...``
    from the repository root (a git worktree one level deeper finds it at ``../../shared``)."""
    for base in (root.parent, *root.parent.parents):
        p = base / PEER_RELATIVE
        if (p / "python_vehicle_simulator").is_dir():
            return p
    return None


def process_real_time_factor(args: tuple[str, ...] = ()) -> tuple[float, float, float, float]:
    """Run ``g500 simulate --json`` (default mission) as its own process: (mission time [s],
    process wall time [s], their ratio, the loop's own real-time factor from the summary)."""
    cmd = [sys.executable, "-m", "g500_onshore.cli", "simulate", "--json", *args]
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=str(REPO_ROOT), capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"g500 simulate exited with {done.returncode}: {done.stderr.strip()[-300:]}")
    summary = json.loads(done.stdout.strip().splitlines()[-1])
    mission_time = float(summary["mission_time"])
    return mission_time, wall, mission_time / wall, float(summary["real_time_factor"])


def peer_real_time_factor(path: Path) -> float:
    """The peer's reference loop (remus100, 3000 steps of 0.02 s) in its own process."""
    done = subprocess.run([sys.executable, "-c", _PEER_LOOP, str(path)], cwd=str(REPO_ROOT),
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"PythonVehicleSimulator failed: {done.stderr.strip()[-300:]}")
    r = json.loads(done.stdout.strip().splitlines()[-1])
    return r["sim_time"] / r["wall"]


def peer_figures(repeats: int = 2) -> list[Figure]:
    """Ours (whole process) and the peer (its loop), interleaved, the best of ``repeats`` each."""
    peer = peer_path()
    ours, loops, theirs = [], [], []
    mission_time = wall = float("nan")
    for _ in range(repeats):
        mt, w, rtf, loop = process_real_time_factor()
        if not ours or rtf > max(ours):
            mission_time, wall = mt, w
        ours.append(rtf)
        loops.append(loop)
        if peer is not None:
            theirs.append(peer_real_time_factor(peer))
    name = "g500 simulate whole process (default mission, start-up included): real-time factor"
    note = (f"{mission_time:.1f} s mission in {wall:.2f} s wall (its loop alone {max(loops):.0f}x), "
            f"best of {repeats}")
    if peer is None:
        return [Figure(name, max(ours), "x", note=note + f"; peer not found ({PEER_RELATIVE} beside the "
                                                         "repository): ratio not measured")]
    ratio = max(ours) / max(theirs)
    return [
        Figure(name, max(ours), "x", note=note),
        Figure("PythonVehicleSimulator remus100, its own loop: real-time factor (peer)", max(theirs), "x",
               note=f"3000 steps of 0.02 s, best of {repeats}, same run"),
        Figure("g500 simulate whole process vs PythonVehicleSimulator: real-time factor ratio", ratio, "x",
               Bar(">=", PEER_RATIO_BAR), note="SPEC 8"),
        Figure("g500 simulate loop alone vs PythonVehicleSimulator: real-time factor ratio", max(loops) / max(theirs),
               "x", note="start-up excluded, for comparison"),
    ]


def figures() -> list[Figure]:
    return mission_figures() + cycle_figures() + peer_figures()
