"""COLA2's safety supervisor: recovery actions and the emergency surface (SPEC 12).

The supervisor's status (``safety_supervisor/status``, ``cola2_msgs/SafetySupervisorStatus``)
carries the recovery action in force: a level of ``cola2_msgs/RecoveryAction`` and a string.
What each level does on this vehicle (SPEC 12):

* ABORT (2): missions stop (the captain ends them; an external mission's caller is told);
* ABORT_AND_SURFACE (3): the captain is set idle and keeps position on the surface at
  priority SAFETY = 30 (:class:`~g500_onshore.vehicle.cola2.captain.Captain`);
* EMERGENCY_SURFACE (4): setpoints framed "safety" pushing the vehicle up, through the
  selector (:meth:`SafetySupervisor.emergency_setpoints`); a stream framed "open_loop"
  outranks them, so whoever sends one must stop when the vehicle's safety acts.

Causes are raised by the vehicle's own rules (the heartbeat's "Missing teleoperation link")
or injected for tests: a schedule ``[(t, level, text), ...]`` (level 0 clears). The action in
force is the most severe raised and not cleared. Time is passed in.
"""
from __future__ import annotations

from typing import Iterable, Sequence

from .constants import N_THRUSTERS, SAFETY_FRAME, RecoveryLevel

__all__ = ["SafetySupervisor", "EMERGENCY_HEAVE_SETPOINT", "parse_safety_events"]

#: setpoint of both heave thrusters during an emergency surface (positive pushes up, SPEC 12)
EMERGENCY_HEAVE_SETPOINT = 0.8


def parse_safety_events(events: Iterable, key: str = "safety_events") -> tuple[tuple[float, int, str], ...]:
    """``[{t, level, text}]`` or ``[(t, level, text)]`` -> sorted tuples (ValueError naming
    ``key[i]`` on a bad entry)."""
    out = []
    for i, ev in enumerate(events or ()):
        try:
            if isinstance(ev, dict):
                t, level, text = ev["t"], ev["level"], ev.get("text", "")
            else:
                t, level, text = ev
            t, level = float(t), int(level)
            RecoveryLevel(level)
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"{key}[{i}]: expected {{t, level (0-5), text}}, got {ev!r}") from exc
        if not t >= 0.0:
            raise ValueError(f"{key}[{i}]: t must be >= 0, got {t!r}")
        out.append((t, level, str(text)))
    return tuple(sorted(out, key=lambda e: e[0]))


class SafetySupervisor:
    """Recovery action level + string (module docstring). ``raise_action(t, level, text)``
    raises one (level 0 clears); ``step(t)`` applies the schedule due at ``t`` and returns the
    actions newly raised (the shell then acts on them); ``level``/``text`` the action in force;
    ``raised``: every action raised, ``[(t, level, text)]``."""

    def __init__(self, events: Sequence[tuple[float, int, str]] = (), n: int = N_THRUSTERS,
                 heave: tuple[int, int] = (2, 3)) -> None:
        self._events = list(parse_safety_events(events))
        self.level = int(RecoveryLevel.NONE)
        self.text = ""
        self.raised: list[tuple[float, int, str]] = []
        sp = [0.0] * n
        for i in heave:
            sp[i] = EMERGENCY_HEAVE_SETPOINT
        self._emergency = tuple(sp)

    def raise_action(self, t: float, level: int, text: str) -> bool:
        """Raise ``level`` (0 clears); True when it is now the action in force."""
        level = int(RecoveryLevel(level))
        if level == RecoveryLevel.NONE:
            self.level, self.text = level, ""
            return False
        if level < self.level:
            return False
        self.level, self.text = level, text
        self.raised.append((float(t), level, text))
        return True

    def step(self, t: float) -> list[tuple[float, int, str]]:
        new = []
        while self._events and self._events[0][0] <= t:
            et, level, text = self._events.pop(0)
            if self.raise_action(t, level, text):
                new.append((t, level, text))
        return new

    def emergency_setpoints(self) -> tuple[str, tuple[float, ...]] | None:
        """(frame_id "safety", setpoints pushing up) while EMERGENCY_SURFACE is in force."""
        if self.level == RecoveryLevel.EMERGENCY_SURFACE:
            return SAFETY_FRAME, self._emergency
        return None
