"""When the control cycle runs: at every multiple of its period, a missed tick skipped.

The onshore bridge runs :class:`~g500_onshore.gnc.cycle.ControlCycle` on its own thread at
every multiple of ``period`` of ROS time (simulated under ``/use_sim_time``). Unlike
``rospy.Timer``, which catches up after a late wake-up by firing again at once (two cycles,
two setpoint messages with the same stamp), a tick that was missed is skipped: the stream
stays at the rate, one message per period at most. A clock that jumps backwards by more than
two periods (a restarted simulation) re-aligns the ticks.

No clock is read here: the caller passes the time and does the waiting.
"""
from __future__ import annotations

import math

__all__ = ["TickSchedule"]

_EPS = 1e-9


class TickSchedule:
    """The next tick time of a cycle of period ``period`` [s].

    >>> s = TickSchedule(0.1)
    >>> round(s.wait(0.25), 6)            # the first tick is the next multiple, 0.3
    0.05
    >>> s.wait(0.3), s.ran(0.3), round(s.next_t, 6)
    (0.0, None, 0.4)
    """

    def __init__(self, period: float) -> None:
        if not (math.isfinite(period) and period > 0.0):
            raise ValueError(f"tick period must be a positive number, got {period!r}")
        self.period = float(period)
        self.next_t: float | None = None

    def _aligned(self, now: float) -> float:
        """The first multiple of the period after ``now``."""
        return (math.floor(now / self.period + _EPS) + 1.0) * self.period

    def wait(self, now: float) -> float:
        """Seconds to wait before the next tick; 0.0: run a tick now (then call :meth:`ran`)."""
        if self.next_t is None or now < self.next_t - 2.0 * self.period:
            self.next_t = self._aligned(now)
        if now < self.next_t - _EPS:
            return self.next_t - now
        return 0.0

    def ran(self, now: float) -> None:
        """A tick ran at ``now``: the next one is a period later, or, when the cycle fell behind,
        the first multiple of the period after ``now`` (the missed ticks are skipped)."""
        if self.next_t is not None:
            self.next_t += self.period
        if self.next_t is None or self.next_t <= now + _EPS:
            self.next_t = self._aligned(now)

    def reset(self) -> None:
        """Forget the ticks (the clock moved backwards): the next :meth:`wait` re-aligns."""
        self.next_t = None
