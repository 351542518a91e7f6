"""COLA2's setpoints selector: who drives the thrusters when several publish (SPEC 12).

Every ``cola2_msgs/Setpoints`` on ``controller/thruster_setpoints`` reaches the selector, the
vehicle's own controller output among them. SPEC 12, rule by rule:

* rank by a substring of ``header.frame_id``: "radio_open_loop" (3) > "open_loop" (2) >
  "safety" (1) > anything else (0, e.g. the controller's ``girona500/base_link``);
* a message is dropped when one of a higher rank arrived (the vehicle's arrival time) within
  the last 1.0 s; messages of equal rank are all passed, so two streams of one rank alternate;
* with nothing accepted for 1.0 s the thrusters get zeros;
* exactly 5 values (else refused), clipped to [-1, 1]; a non-finite value is refused.

Time is passed in; the selector keeps counters of what it passed and dropped by frame_id, so
a test or a bench can measure the share of the thrusters' time a given stream was in charge.
"""
from __future__ import annotations

import math
from collections import Counter
from typing import Sequence

from .constants import N_THRUSTERS, SELECTOR_TIMEOUT, SELECTOR_WINDOW

__all__ = ["RANK_KEYS", "frame_rank", "SetpointsSelector"]

#: (substring, rank), highest first (SPEC 12); "open_loop" is a substring of "radio_open_loop",
#: so the longer key is tried first.
RANK_KEYS: tuple[tuple[str, int], ...] = (("radio_open_loop", 3), ("open_loop", 2), ("safety", 1))


def frame_rank(frame_id: str) -> int:
    """The selector's rank of a ``header.frame_id`` (SPEC 12: substring match, 0 = other).

    >>> [frame_rank(f) for f in ("girona500/radio_open_loop", "open_loop", "girona500/onshore/safety",
    ...                          "girona500/base_link")]
    [3, 2, 1, 0]
    """
    for key, rank in RANK_KEYS:
        if key in frame_id:
            return rank
    return 0


class SetpointsSelector:
    """The selector of SPEC 12 (see the module docstring); ``accept`` a message at its arrival
    time, ``current(t)`` is what the thrusters get at ``t``.

    Counters: ``passed`` / ``dropped`` (``Counter`` by frame_id), ``refused`` (malformed);
    ``frame_in_force(t)`` the frame_id of the setpoints in force ("" when zeros by timeout).
    """

    def __init__(self, n: int = N_THRUSTERS, window: float = SELECTOR_WINDOW,
                 timeout: float = SELECTOR_TIMEOUT) -> None:
        if not (window > 0.0 and timeout > 0.0):
            raise ValueError(f"window and timeout must be > 0, got {window!r}, {timeout!r}")
        self.n, self.window, self.timeout = int(n), float(window), float(timeout)
        self._zero = (0.0,) * self.n
        self._values: tuple[float, ...] = self._zero
        self._frame = ""
        self._t_accepted = -math.inf
        #: newest arrival time of a well-formed message per rank
        self._arrival = [-math.inf] * (max(r for _, r in RANK_KEYS) + 1)
        self.passed: Counter[str] = Counter()
        self.dropped: Counter[str] = Counter()
        self.refused = 0
        self.last_refusal = ""

    def accept(self, t: float, frame_id: str, setpoints: Sequence[float]) -> str | None:
        """One message arriving at ``t``: None if passed to the thrusters, else why not
        (malformed: refused; outranked: dropped)."""
        try:
            vals = tuple(map(float, setpoints))
        except (TypeError, ValueError):
            vals = ()
        if len(vals) != self.n:
            return self._refuse(f"expected {self.n} setpoints, got {len(vals)}")
        for v in vals:
            if not -math.inf < v < math.inf:
                return self._refuse(f"non-finite setpoint in {vals}")
        rank = frame_rank(frame_id)
        arrival = self._arrival
        arrival[rank] = t
        for higher in range(rank + 1, len(arrival)):
            if t - arrival[higher] <= self.window:
                self.dropped[frame_id] += 1
                return f"dropped: a higher-ranked message arrived {t - arrival[higher]:.3f} s ago"
        for v in vals:
            if v > 1.0 or v < -1.0:
                vals = tuple(1.0 if v > 1.0 else -1.0 if v < -1.0 else v for v in vals)
                break
        self._values = vals
        self._frame = frame_id
        self._t_accepted = t
        self.passed[frame_id] += 1
        return None

    def _refuse(self, reason: str) -> str:
        self.refused += 1
        self.last_refusal = reason
        return reason

    def current(self, t: float) -> tuple[float, ...]:
        """The setpoints in force at ``t``: the newest passed, zeros 1 s after it."""
        return self._values if t - self._t_accepted <= self.timeout else self._zero

    def frame_in_force(self, t: float) -> str:
        """The frame_id of the setpoints in force at ``t`` ("" when zeros by the timeout)."""
        return self._frame if t - self._t_accepted <= self.timeout else ""

    def stale(self, t: float) -> bool:
        return not (t - self._t_accepted <= self.timeout)
