"""The soak's peer: the bridge's control cycle timed the same way, in a fresh process beside it.

On this shared machine a fixed workload's CPU time drifts by tens of percent over minutes,
whatever the process does: a loop of the same 0.15 ms of arithmetic, timed on its thread's CPU
clock every 20 ms beside a soak and for six minutes after it (24 Dec), had its median per 30 s
between 0.110 and 0.194 ms. The soak's bar (the bridge's cycle p99 in the last tenth of the
mission within 20 % of the first tenth) cannot tell such drift from a bridge that slows down.
So the soak runs this peer beside the bridge, as the project states every speed figure (a ratio
against a peer measured in the same run), and divides it out.

The peer flies the harbour mission headless (``sim.loop.simulate_mission``, the harsh
scenario) again and again, each mission new, so nothing in it grows. It times every
``ControlCycle.step`` on the thread's CPU clock, as the bridge times its own cycle
(``cycle_cpu_ms_p99``), and prints the p99 of its newest ``window`` cycles [ms], one line every
``every`` cycles. After each cycle it sleeps ``pause`` wall seconds, so that it takes a few
percent of one core (and, like the bridge's cycle, runs after a wait).

    python -m g500_onshore.bench.soak_reference      # until killed; run() takes the options
"""
from __future__ import annotations

import sys
import time
from collections import deque
from typing import Callable, TextIO

from .cycletime import timed_steps
from .figure import percentile

__all__ = ["run", "main"]


def run(out: TextIO, pause: float = 0.004, window: int = 1000, every: int = 100,
        missions: int | None = None, sleep: Callable[[float], None] = time.sleep) -> int:
    """Fly ``missions`` harbour missions (None: until killed), printing the cycle p99 [ms] of the
    newest ``window`` cycles to ``out`` every ``every`` cycles; returns the cycles timed."""
    from ..params import load_mission, load_scenario
    from ..sim.loop import simulate_mission

    if not (window >= 1 and every >= 1 and pause >= 0.0):
        raise ValueError(f"window and every must be >= 1 and pause >= 0, got {window}, {every}, {pause}")
    mission, scenario = load_mission(), load_scenario("harsh")
    times: deque[float] = deque(maxlen=window)
    count = 0

    def after(seconds: float) -> None:
        nonlocal count
        times.append(seconds)
        count += 1
        if count % every == 0 and len(times) == window:
            out.write(f"{percentile(times, 99) * 1e3:.6f}\n")
            out.flush()
        sleep(pause)

    with timed_steps(after):
        n = 0
        while missions is None or n < missions:
            simulate_mission(mission, scenario)
            n += 1
    return count


def main() -> int:
    """Run with the defaults until killed (``ros/soak.py`` starts it so; it has no options)."""
    try:
        run(sys.stdout)
    except (KeyboardInterrupt, BrokenPipeError):
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
