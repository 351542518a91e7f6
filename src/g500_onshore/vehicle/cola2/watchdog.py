"""The passive vehicle's setpoint rule (the product's vehicle before the COLA2 vehicle side).

The passive vehicle (scenario ``vehicle_side: passive``, ``sim_vehicle_node``'s
``~vehicle_side: passive``) obeys whatever arrives: it applies the newest valid setpoints for
at most 0.3 s. A COLA2 vehicle does not: it ranks setpoints and zeros them 1 s after the last
accepted one (:class:`~g500_onshore.vehicle.cola2.selector.SetpointsSelector`, SPEC 12).
"""
from __future__ import annotations

import math
from typing import Sequence

__all__ = ["SetpointWatchdog", "SETPOINT_TIMEOUT", "N_THRUSTERS"]

#: Age [s] past which the passive vehicle ignores a setpoint message.
SETPOINT_TIMEOUT = 0.3
N_THRUSTERS = 5


class SetpointWatchdog:
    """Holds the newest valid setpoints; returns zeros once they are older than ``timeout``.

    ``accept(t, setpoints)`` takes a message received at time ``t``; a message with the wrong
    number of values, a non-finite value or a value outside [-1, 1] is refused (returns the
    reason) and does not replace the previous one. ``current(t)`` is what the thrusters get.
    """

    def __init__(self, timeout: float = SETPOINT_TIMEOUT, n: int = N_THRUSTERS) -> None:
        if not timeout > 0.0:
            raise ValueError(f"timeout must be > 0, got {timeout!r}")
        self.timeout = float(timeout)
        self.n = int(n)
        self._zero = (0.0,) * self.n
        self._values: tuple[float, ...] = self._zero
        self._t = -math.inf
        self.refused = 0
        self.last_refusal = ""

    def accept(self, t: float, setpoints: Sequence[float]) -> str | None:
        """Store ``setpoints`` received at ``t``; None if accepted, else the reason refused."""
        vals = tuple(float(s) for s in setpoints)
        reason = None
        if len(vals) != self.n:
            reason = f"expected {self.n} setpoints, got {len(vals)}"
        elif not all(math.isfinite(v) for v in vals):
            reason = f"non-finite setpoint in {vals}"
        elif any(abs(v) > 1.0 for v in vals):
            reason = f"setpoint outside [-1, 1] in {vals}"
        if reason is not None:
            self.refused += 1
            self.last_refusal = reason
            return reason
        self._values, self._t = vals, float(t)
        return None

    def current(self, t: float) -> tuple[float, ...]:
        """The setpoints in force at ``t`` (zeros when the newest is stale or none came)."""
        return self._values if t - self._t <= self.timeout else self._zero

    def stale(self, t: float) -> bool:
        return not (t - self._t <= self.timeout)
