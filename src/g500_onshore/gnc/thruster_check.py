"""The pre-dive thruster check (issue 20; SPEC section 12, "the sign must be checked before
autonomy").

With the vehicle in the water and the operator watching, the bridge sends bounded short
pulses of body wrench, one axis at a time (surge, sway, yaw, heave), in the output mode that
will fly (``setpoints``: through the bridge's own allocation and thrust matrix;
``body_force``: as a ``BodyForceReq``, through COLA2's allocation and wrench conventions), and
reads the sign of the response back from navigation:

    per axis:  rest (zero wrench, ``rest`` s; the baseline is the velocity at its end)
               -> pulse (``+magnitude`` on that axis alone, ``pulse`` s)
               -> the response is the mean change of that axis' velocity from the
                  baseline over the pulse shifted by READ_AFTER s (the link and the
                  thrusters' lag delay it; later, a buoyant vehicle rising back would
                  read as the opposite sign); a mean, not a peak, so that navigation
                  noise does not make a verdict

Axis velocities, body frame, as COLA2 (SPEC 3): surge u (X forward), sway v (Y starboard),
heave w (Z down: the pulse pushes down, the vehicle being buoyant at the surface), yaw rate r
(N positive turns the bow to starboard). Verdict per axis:

* ``pass``: response of the commanded sign, at least ``threshold``;
* ``inverted``: response of the opposite sign, at least ``threshold`` (a sign in the thrust
  matrix, a thruster wired backwards, or the wrench convention of the other side);
* ``no response``: less than ``threshold`` either way (thrusters disabled, not in the water).

The check passes when every axis passes. The joystick taking control, a stop, lost
navigation or the operator abort it at any time (:meth:`ThrusterCheck.abort`), with zero
wrench from then on. Nothing here reads a clock: times are passed in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Sequence

from ..params import ThrusterCheckSettings

__all__ = ["AXES", "AxisVerdict", "AxisResult", "ThrusterCheck"]

#: axes in the order they are pulsed; index into the wrench [X, Y, Z, N] and into (u, v, w, r)
AXES = ("surge", "sway", "yaw", "heave")
_WRENCH_INDEX = {"surge": 0, "sway": 1, "heave": 2, "yaw": 3}
#: [s] the response still counts this long after a pulse (buoy link 0.1-0.3 s + thruster lag)
READ_AFTER = 0.5


class AxisVerdict(StrEnum):
    PASS = "pass"
    INVERTED = "inverted"
    NO_RESPONSE = "no response"


@dataclass(frozen=True)
class AxisResult:
    """One axis: its verdict, the measured response (m/s, or rad/s for yaw; signed, positive =
    the commanded direction) and the threshold it was judged against."""

    axis: str
    verdict: AxisVerdict
    response: float
    threshold: float

    def describe(self) -> str:
        unit, k = ("deg/s", math.degrees(1.0)) if self.axis == "yaw" else ("m/s", 1.0)
        return f"{self.axis} {self.verdict.value} ({self.response * k:+.3f} {unit})"


@dataclass
class _Run:
    axis_index: int = 0
    phase: str = "rest"          # rest | pulse
    phase_start: float = 0.0
    baseline: float = math.nan
    total: float = 0.0           # sum of the response samples
    count: int = 0
    reading: bool = False        # the pulse's response still counts (pulse + the rest after it)
    results: list[AxisResult] = field(default_factory=list)


class ThrusterCheck:
    """The pre-dive check as a state machine (module docstring).

    ``state``: "not run", "running", "passed", "failed" (an axis did not pass), "aborted".
    ``start(now)`` begins it; ``step(now, velocity)`` every control cycle returns the body
    wrench [X, Y, Z, N] to send (zeros while resting) or None when not running;
    ``velocity`` is the navigation estimate's body (u, v, w, r), None when navigation is not
    usable (which aborts the check).
    """

    def __init__(self, settings: ThrusterCheckSettings) -> None:
        self.settings = settings
        self.state = "not run"
        self.message = "thruster check not run"
        self._run: _Run | None = None
        self.results: tuple[AxisResult, ...] = ()

    @property
    def running(self) -> bool:
        return self.state == "running"

    @property
    def passed(self) -> bool:
        return self.state == "passed"

    @property
    def duration(self) -> float:
        """Seconds a full check takes."""
        s = self.settings
        return len(AXES) * (s.rest + s.pulse) + s.rest

    def start(self, now: float) -> tuple[bool, str]:
        if self.running:
            return False, "thruster check already running"
        self._run = _Run(phase_start=float(now))
        self.results = ()
        self.state = "running"
        self.message = (f"thruster check running: pulses in {', '.join(AXES)} "
                        f"({self.duration:.0f} s; the joystick aborts it)")
        return True, self.message

    def abort(self, now: float, why: str) -> bool:
        """Abort a running check (True when one was running)."""
        if not self.running:
            return False
        self._finish("aborted", f"thruster check aborted: {why}")
        return True

    def _finish(self, state: str, message: str) -> None:
        self.state, self.message = state, message
        self._run = None

    def step(self, now: float, velocity: Sequence[float] | None) -> tuple[float, float, float, float] | None:
        """The wrench to command at ``now`` (module docstring); None when not running."""
        run = self._run
        if run is None:
            return None
        if velocity is None or len(velocity) != 4 or not all(math.isfinite(float(x)) for x in velocity):
            self._finish("aborted", "thruster check aborted: navigation not usable")
            return None
        s = self.settings
        axis = AXES[run.axis_index]
        value = float(velocity[(0, 1, 3, 2)[run.axis_index]])     # u, v, r, w in AXES order
        elapsed = now - run.phase_start
        if run.reading and ((run.phase == "pulse" and elapsed >= READ_AFTER)
                            or (run.phase == "rest" and elapsed <= READ_AFTER)):
            run.total += value - run.baseline
            run.count += 1
        if run.phase == "rest":
            if elapsed < s.rest:
                return (0.0, 0.0, 0.0, 0.0)
            if run.reading:
                self._judge(run)
                if run.axis_index + 1 >= len(AXES):
                    self._conclude(run)
                    return None
                run.axis_index += 1
                axis = AXES[run.axis_index]
                value = float(velocity[(0, 1, 3, 2)[run.axis_index]])
            run.phase, run.phase_start = "pulse", run.phase_start + s.rest   # on schedule, no drift
            run.baseline, run.total, run.count, run.reading = value, 0.0, 0, True
            elapsed = now - run.phase_start
        if run.phase == "pulse":
            if elapsed >= s.pulse:
                run.phase, run.phase_start = "rest", run.phase_start + s.pulse
                return (0.0, 0.0, 0.0, 0.0)
            w = [0.0, 0.0, 0.0, 0.0]
            w[_WRENCH_INDEX[axis]] = s.magnitude[axis]
            return (w[0], w[1], w[2], w[3])
        return (0.0, 0.0, 0.0, 0.0)

    def _judge(self, run: _Run) -> None:
        axis = AXES[run.axis_index]
        thr = self.settings.threshold[axis]
        r = run.total / run.count if run.count else 0.0
        verdict = (AxisVerdict.PASS if r >= thr else AxisVerdict.INVERTED if r <= -thr
                   else AxisVerdict.NO_RESPONSE)
        run.results.append(AxisResult(axis, verdict, r, thr))
        run.reading = False

    def _conclude(self, run: _Run) -> None:
        self.results = tuple(run.results)
        text = "; ".join(r.describe() for r in self.results)
        if all(r.verdict is AxisVerdict.PASS for r in self.results):
            self._finish("passed", f"thruster check passed: {text}")
        else:
            bad = [r for r in self.results if r.verdict is not AxisVerdict.PASS]
            hint = ""
            if any(r.verdict is AxisVerdict.INVERTED for r in bad):
                hint = " (an inverted axis: check the thrust matrix's sign for that axis, or the wiring)"
            elif all(r.verdict is AxisVerdict.NO_RESPONSE for r in bad):
                hint = " (no response: are the thrusters enabled and the vehicle in the water?)"
            self._finish("failed", f"thruster check FAILED: {text}{hint}")

    def refusal(self, service: str = "the thruster_check service") -> str:
        """Why autonomy may not start or resume ("" when it may): the check runs, or it is
        required (``thruster_check.required``) and has not passed; ``service``: its name, for
        the message."""
        if self.running:
            return "the thruster check is running"
        if self.settings.required and not self.passed:
            return (f"the pre-dive thruster check has not passed ({self.message}): call {service} with the "
                    f"vehicle in the water, or set thruster_check.required: false to override")
        return ""

    def verdicts(self) -> dict[str, str]:
        return {r.axis: r.verdict.value for r in self.results}
