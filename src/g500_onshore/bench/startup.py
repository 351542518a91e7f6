"""Start-up of ``g500 simulate`` (issue 15): the whole process minus its own loop time,
against ``python -c "import numpy"`` in the same environment, measured in the same run.

``figures()`` starts ``g500 simulate --scenario paper --json`` and the numpy import
:data:`RUNS` times each, interleaved (so that machine load hits both alike), and reports the
medians: start-up = process wall time - the ``wall_time`` the command reports for its own
loop. Bar: start-up <= 3x the numpy import.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Sequence

from .figure import Bar, Figure, percentile

__all__ = ["RUNS", "BAR_RATIO", "simulate_command", "startup_times", "figures"]

RUNS = 5
BAR_RATIO = 3.0


def simulate_command() -> list[str]:
    """``g500 simulate --scenario paper --json`` of this environment (its console script when
    installed next to the interpreter, else ``python -m g500_onshore.cli``)."""
    exe = Path(sys.executable)
    script = exe.parent / "g500"
    if not script.is_file():
        found = shutil.which("g500")
        script = Path(found) if found and Path(found).parent == exe.parent else None
    head = [str(script)] if script is not None else [sys.executable, "-m", "g500_onshore.cli"]
    return head + ["simulate", "--scenario", "paper", "--json"]


def _wall(cmd: Sequence[str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    done = subprocess.run(list(cmd), capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {done.returncode}: {done.stderr.strip()[-300:]}")
    return wall, done.stdout


def startup_times(runs: int = RUNS) -> tuple[list[float], list[float]]:
    """(start-up of ``g500 simulate`` [s], ``python -c "import numpy"`` [s]), one per run."""
    sim, peer = [], []
    cmd = simulate_command()
    for _ in range(runs):
        wall, out = _wall(cmd)
        loop = float(json.loads(out)["wall_time"])
        sim.append(wall - loop)
        peer.append(_wall([sys.executable, "-c", "import numpy"])[0])
    return sim, peer


def figures() -> list[Figure]:
    sim, peer = startup_times()
    s, p = percentile(sim, 50), percentile(peer, 50)
    note = f"median of {len(sim)} runs each, interleaved"
    return [
        Figure("g500 simulate start-up (process - loop wall time)", s, "s", note=note),
        Figure('python -c "import numpy" (same environment)', p, "s", note=note),
        Figure("g500 simulate start-up / numpy import", s / p, "x", Bar("<=", BAR_RATIO), note=note),
    ]
