"""What the bridge sends a COLA2 vehicle each cycle: the output modes (issue 20; SPEC 12).

The control cycle (``cycle.py``) decides who drives (the arbiter's :class:`~..records.Command`)
and computes the controller's body wrench; this stage turns that into the message a COLA2 24
vehicle handles as intended, or into silence:

``setpoints`` (the article's mode): our allocation, ``cola2_msgs/Setpoints``. Autonomy is
framed ``arbiter.frame_ids.autonomy`` (``girona500/onshore/safety``: it contains "safety", so
COLA2's selector ranks it above its own controller's ``girona500/base_link`` — the two never
alternate — and equal to the vehicle's own "safety" emergency surface, which it therefore never
outranks).

``body_force``: the controller's body wrench [X, Y, Z, N] (before our allocation) as a
``cola2_msgs/BodyForceReq`` at ``goal.priority`` NORMAL (10) under our own requester name,
roll and pitch disabled; COLA2 merges it by priority (its safety at 30 wins) and allocates it
with its own matrix and tables. COLA2 drops a request 0.3 s after its ``header.stamp``: the
:class:`TransitGuard` measures the one-way delay (the navigation's age on arrival, a proxy for
the transit of our request the other way on a symmetric link) and refuses the mode while its
90th percentile is above ``output.body_force.max_transit`` (0.25 s), falling back to
``setpoints`` for the rest of the run when ``output.fallback`` says so.

In both modes, per :class:`~..records.Command` source:

* ``joystick`` (the operator holds take-control): setpoints framed ``open_loop``, COLA2's own
  ranking for open-loop teleoperation (above its safety, as COLA2 intends) — the only stream
  that may outrank the vehicle, and only while the operator holds control with a live
  joystick: once the joystick holding control is lost (no valid message for
  ``timeouts.joystick``, the arbiter's "joystick lost") the bridge sends zero thrust at the
  autonomy rank (zero setpoints framed like autonomy, which never outranks the vehicle's
  safety, or a zero-wrench request) for as long as the operator keeps control, and nothing
  while the vehicle's safety acts, so that a dead joystick never pins the thrusters above the
  vehicle's emergency surface;
* the vehicle's safety acts (a recovery action >= ABORT, or its status not fresh: ``vehicle``
  non-empty): nothing at all, so that the vehicle's own emergency surface or keep-position
  owns the thrusters;
* ``autonomy``: as the mode says;
* ``stop`` / ``safety`` (the operator's stop button, our own failsafes: stale navigation, a
  lost link): zero thrust (zero setpoints at the autonomy rank, or a zero-wrench request)
  for ``output.zero_hold`` s from when it began, then nothing, handing the vehicle back to its
  own controller;
* ``idle`` (no mission, paused, aborted, completed): nothing.

Nothing here reads a clock: times are passed in.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from ..params import BodyForceSettings, OutputSettings
from .arbiter import JOYSTICK_LOST
from ..records import Command

__all__ = ["Output", "TransitGuard", "OutputStage", "NOTHING", "SETPOINTS", "BODY_FORCE"]

SETPOINTS, BODY_FORCE, NOTHING = "setpoints", "body_force", "nothing"
_ZERO4 = (0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Output:
    """One cycle's message: ``kind`` setpoints | body_force | nothing; ``setpoints`` with
    ``frame_id`` (setpoints), ``wrench`` [X, Y, Z, N] (body_force); ``source`` the
    command's; ``note`` why nothing (or a fallback) in plain words."""

    kind: str
    source: str
    setpoints: tuple[float, ...] = ()
    frame_id: str = ""
    wrench: tuple[float, float, float, float] = _ZERO4
    note: str = ""


class TransitGuard:
    """The one-way delay of the link, from the navigation's age on arrival (``now -
    header.stamp``, after the clock correction), over the newest ``transit_window`` fixes;
    the first ``min_samples`` fixes are not counted (the ROS graph still connecting delays
    them: 345 ms seen at 1 s on a 150 ms link), and ``min_samples`` more are needed."""

    def __init__(self, settings: BodyForceSettings) -> None:
        self.settings = settings
        self._ages: deque[float] = deque(maxlen=settings.transit_window)
        self._skipped = 0

    def observe(self, age: float) -> None:
        if math.isfinite(age) and age >= 0.0:
            if self._skipped < self.settings.min_samples:
                self._skipped += 1
                return
            self._ages.append(float(age))

    @property
    def p90(self) -> float:
        """90th percentile of the measured ages [s] (NaN: none yet)."""
        return float(np.percentile(self._ages, 90)) if self._ages else math.nan

    def refusal(self) -> str:
        """Why body_force cannot drive now ("" when it can)."""
        s = self.settings
        n = len(self._ages)
        if n < s.min_samples:
            return f"body_force: transit not measured yet ({n} of {s.min_samples} navigation messages)"
        p = self.p90
        if p > s.max_transit:
            return (f"body_force refused: the link's one-way delay is {p * 1e3:.0f} ms (90th percentile), "
                    f"above {s.max_transit * 1e3:.0f} ms; COLA2 drops a BodyForceReq 0.3 s after its stamp, "
                    f"so the requests would stutter")
        return ""


class OutputStage:
    """Command + the controller's wrench -> :class:`Output` (module docstring).

    ``mode``: the requested mode (``output.mode`` or the node's ``~output_mode``);
    ``frames``: ``arbiter.frame_ids``.
    """

    def __init__(self, settings: OutputSettings, frames: Mapping[str, str], mode: str | None = None) -> None:
        self.settings = settings
        self.requested = mode or settings.mode
        if self.requested not in (SETPOINTS, BODY_FORCE):
            raise ValueError(f"output mode must be setpoints or body_force, got {self.requested!r}")
        self.frames = dict(frames)
        self.transit = TransitGuard(settings.body_force)
        self.fallen_back = ""            # why body_force fell back to setpoints ("" if not)
        self._zero_since: float | None = None
        self._zero_source = ""

    @property
    def mode(self) -> str:
        """The mode that flies: the requested one, or setpoints after a fallback."""
        return SETPOINTS if self.fallen_back else self.requested

    def refusal(self) -> str:
        """Why autonomy cannot drive in this mode now ("" when it can); a fallback, when
        configured, happens here (and stays for the run)."""
        if self.mode != BODY_FORCE:
            return ""
        why = self.transit.refusal()
        if why and self.settings.fallback == SETPOINTS and "refused" in why:
            self.fallen_back = why
            return ""
        return why

    def describe(self) -> str:
        """The mode in a few words, for the operator ("body_force", "setpoints (fallback: ...)")."""
        if self.fallen_back:
            return "setpoints (fallback from body_force)"
        return self.mode

    def _zeros(self, now: float, source: str, cmd: Command) -> Output:
        if self._zero_source != source or self._zero_since is None:
            self._zero_since, self._zero_source = now, source
        if now - self._zero_since > self.settings.zero_hold:
            return Output(NOTHING, source, note=f"{cmd.reason or source}; silent after {self.settings.zero_hold:g} s "
                                                f"of zero thrust: the vehicle's own controller holds it")
        if self.mode == BODY_FORCE:
            return Output(BODY_FORCE, source, wrench=_ZERO4, note=cmd.reason)
        return Output(SETPOINTS, source, tuple(0.0 for _ in cmd.setpoints), self.frames["autonomy"],
                      note=cmd.reason)

    def select(self, now: float, cmd: Command, wrench: Sequence[float] | None, vehicle_safety: str = "") -> Output:
        """This cycle's output for ``cmd`` (the arbiter's), ``wrench`` the controller's body
        wrench behind an autonomy command, ``vehicle_safety`` the vehicle's safety acting
        (module docstring)."""
        source = cmd.source
        if source not in ("stop", "safety"):
            self._zero_since, self._zero_source = None, ""
        lost = source == "joystick" and cmd.reason.startswith(JOYSTICK_LOST)
        if source == "joystick" and not lost:
            return Output(SETPOINTS, source, tuple(cmd.setpoints), cmd.frame_id, note=cmd.reason)
        if vehicle_safety:
            return Output(NOTHING, source, note=f"the vehicle's safety acts ({vehicle_safety}): the bridge is silent")
        if lost:            # zero thrust while the operator keeps control, below the "open_loop" ranks
            if self.mode == BODY_FORCE:
                return Output(BODY_FORCE, source, wrench=_ZERO4, note=cmd.reason)
            return Output(SETPOINTS, source, tuple(0.0 for _ in cmd.setpoints), self.frames["autonomy"],
                          note=cmd.reason)
        if source in ("stop", "safety"):
            return self._zeros(now, source, cmd)
        if source != "autonomy":
            return Output(NOTHING, source, note=cmd.reason)
        why = self.refusal()
        if why:
            return Output(NOTHING, source, note=why)
        if self.mode == BODY_FORCE:
            w = tuple(float(x) for x in (wrench if wrench is not None else _ZERO4))
            return Output(BODY_FORCE, source, wrench=(w[0], w[1], w[2], w[3]))
        return Output(SETPOINTS, source, tuple(cmd.setpoints), self.frames["autonomy"],
                      note=self.fallen_back and "fallback from body_force: " + self.fallen_back)

    def for_check(self, wrench: Sequence[float], setpoints: Sequence[float]) -> Output:
        """The thruster check's pulse in the mode that will fly: ``setpoints`` (our
        allocation of ``wrench``) at the autonomy rank, or ``wrench`` as a request."""
        if self.mode == BODY_FORCE:
            w = tuple(float(x) for x in wrench)
            return Output(BODY_FORCE, "check", wrench=(w[0], w[1], w[2], w[3]))
        return Output(SETPOINTS, "check", tuple(setpoints), self.frames["autonomy"])
