"""The bridge's control cycle timed in this process, as the bridge node times its own
(``cycle_cpu_ms_p99``: ``ControlCycle.step`` on the thread's CPU clock), for the figures that
need the cycle's CPU time inside a headless mission (``viz``, the soak's peer)."""
from __future__ import annotations

import time
from contextlib import contextmanager
from typing import Any, Callable, Iterator

__all__ = ["timed_steps"]


@contextmanager
def timed_steps(after: Callable[[float], None]) -> Iterator[None]:
    """Within the block every ``ControlCycle.step`` of this process is timed on its thread's
    CPU clock and ``after(seconds)`` called once it has returned (what ``after`` does is not
    timed: work between two cycles, as the bridge's thread does). The step is restored after."""
    from ..gnc.cycle import ControlCycle

    orig = ControlCycle.step

    def timed(self: Any, now: float) -> Any:
        c0 = time.thread_time()
        r = orig(self, now)
        after(time.thread_time() - c0)
        return r

    ControlCycle.step = timed  # type: ignore[method-assign]
    try:
        yield
    finally:
        ControlCycle.step = orig  # type: ignore[method-assign]
