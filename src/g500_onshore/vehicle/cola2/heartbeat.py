"""COLA2's teleoperation heartbeat and its 60 s rule (SPEC 12).

Each second the vehicle publishes ``std_msgs/String`` "N ok" on ``teleoperation/ack``; the
station on shore answers "N+1 ack" on ``input_to_teleoperation/ack``, N the number it
received. With no valid answer for 60 s while the captain is idle, the vehicle raises
ABORT_AND_SURFACE "Missing teleoperation link". While the captain runs a mission or an
external mission the rule does not fire (the age keeps growing: it fires as soon as the
captain is idle again, unless an answer came). Time is passed in.
"""
from __future__ import annotations

import math
import re

from .constants import HEARTBEAT_PERIOD, HEARTBEAT_TIMEOUT

__all__ = ["TeleoperationHeartbeat", "heartbeat_answer"]

_ANSWER = re.compile(r"^\s*(\d+)\s+ack\s*$")
_BEAT = re.compile(r"^\s*(\d+)\s+ok\s*$")


def heartbeat_answer(text: str) -> str | None:
    """What a station answers to the vehicle's "N ok": "N+1 ack" (None for anything else).

    >>> heartbeat_answer("41 ok")
    '42 ack'
    """
    m = _BEAT.match(text)
    return f"{int(m.group(1)) + 1} ack" if m else None


class TeleoperationHeartbeat:
    """The rule of SPEC 12 (module docstring). ``beat(t)`` returns the "N ok" due at ``t``
    (None between beats); ``answer(t, text)`` takes a station's answer (True when valid: "M
    ack" with M - 1 one of the numbers sent); ``fired(t, captain_idle)`` whether the rule
    raises now (once, until an answer refreshes it). The time of construction counts as the
    last answer (a vehicle switched on with no station fires 60 s later)."""

    def __init__(self, t0: float = 0.0, *, period: float = HEARTBEAT_PERIOD,
                 timeout: float = HEARTBEAT_TIMEOUT) -> None:
        self.period, self.timeout = float(period), float(timeout)
        self.sent = 0                     # the last N published
        self._next = float(t0)
        self.last_answer = float(t0)
        self.answers = 0
        self.bad_answers = 0
        self._fired = False

    def beat(self, t: float) -> str | None:
        if t + 1e-9 < self._next:
            return None
        self.sent += 1
        self._next = max(self._next + self.period, t - self.period)   # no burst after a stall
        return f"{self.sent} ok"

    def answer(self, t: float, text: str) -> bool:
        m = _ANSWER.match(text)
        if m is None or not (1 <= int(m.group(1)) - 1 <= self.sent):
            self.bad_answers += 1
            return False
        self.answers += 1
        self.last_answer = max(self.last_answer, float(t))
        self._fired = False
        return True

    def age(self, t: float) -> float:
        """Seconds since the last valid answer."""
        return t - self.last_answer if math.isfinite(self.last_answer) else math.inf

    def fired(self, t: float, captain_idle: bool) -> bool:
        """True once when no answer for ``timeout`` while the captain is idle (SPEC 12)."""
        if self._fired or not captain_idle or self.age(t) <= self.timeout:
            return False
        self._fired = True
        return True
