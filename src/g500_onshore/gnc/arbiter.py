"""Priority arbiter of the onshore bridge: operator joystick > safety > autonomy.

SPEC section 6 and the article's Section 4.1 ("the highest priority in the control level is
the manual joystick controller operated onshore, providing the necessary safety features by
stopping the AUV movement at the user's convenience"). One call per control cycle,
:meth:`PriorityArbiter.step`, with the cycle's time and the latest inputs, returns a
:class:`Decision`: which source drives, the five thruster setpoints (always finite, in
[-1, 1]), the COLA2 ``frame_id`` to publish them with and, whenever thrust is withheld, a
human-readable reason.

Sources, in priority order:

``"stop"``
    The operator pressed the stop button (button 1 by default): zero thrust, latched until
    the operator takes control (button 0) or ``resume()`` is called.
``"joystick"``
    The operator took control (button 0, on a press: the button down in the first message
    ever or after one with it up; a button held down does not re-trigger). The axes drive through the injected allocator (body wrench -> setpoints).
    If no valid joystick message arrives for ``joystick.timeout`` the output is zero
    ("joystick lost") while the joystick keeps control. Safety does not block the operator.
``"safety"``
    No joystick in control and one of: navigation older than ``nav_timeout`` or unhealthy,
    link lost, safety supervisor status with ``recovery_action >= abort_level`` (latched
    until ``resume()``), supervisor status lost (``safety_timeout``, optional), navigation
    unusable for longer than ``nav_latch_after`` (latched until ``resume()``), malformed
    autonomy command. Zero thrust.
``"autonomy"``
    The mission is running (``start()``/``resume()``), nothing above is active and the
    autonomy command is valid.
``"idle"``
    Otherwise (no mission started, paused, aborted, completed, no command): zero thrust.

Autonomy never resumes by itself after an override, a stop, a supervisor abort or a latched
navigation loss: only :meth:`PriorityArbiter.resume` hands control back. Short navigation
dropouts (below ``nav_latch_after``) and link losses are not latched: autonomy continues
when fresh navigation returns, so that WiFi jitter does not end a mission.

Frame ids (COLA2's setpoint selector ranks "radio_open_loop" > "open_loop" > "safety" >
anything else): joystick teleoperation and the stop button use "open_loop" (operator
commands are open-loop teleoperation and must outrank any controller); autonomy and idle use
the controller frame ("girona500/base_link"); the bridge's own safety zero also uses the
controller frame by default, so that it never outranks the vehicle's own COLA2 safety
layer (e.g. an emergency surfacing) or radio teleoperation. All configurable
(``config/bridge.yaml``, ``arbiter.frame_ids``).

The joystick's messages are checked, mapped to a wrench and turned into button presses by
:class:`g500_onshore.gnc.joystick.JoystickInput` (malformed ones are ignored, counted, and do
not refresh the joystick timeout, so a stream of garbage ends in "joystick lost").

Nothing here reads a clock: times are passed in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, NamedTuple, Sequence

from g500_onshore.records import Command, JoySample, SafetySample

from .joystick import JoystickInput
from ..params import ArbiterSettings, load_bridge

__all__ = ["SOURCES", "JOYSTICK_LOST", "NavStatus", "AutonomyCommand", "Decision", "PriorityArbiter", "Allocator"]

SOURCES = ("joystick", "stop", "safety", "autonomy", "idle")
#: how the reason of a "joystick" decision begins while the joystick holding control is lost
#: (the output stage then no longer sends at the operator's open-loop rank: gnc/output.py)
JOYSTICK_LOST = "joystick lost"
_RECOVERY_NAMES = {0: "NONE", 1: "INFORMATIVE", 2: "ABORT", 3: "ABORT_AND_SURFACE", 4: "EMERGENCY_SURFACE",
                   5: "DROP_WEIGHT"}

#: body wrench [X, Y, Z, N] -> thruster setpoints (e.g. ``ThrusterModel(params).allocate(w).setpoints``)
Allocator = Callable[[tuple[float, float, float, float]], Sequence[float]]

_isfinite = math.isfinite


class NavStatus(NamedTuple):
    """Navigation health as the arbiter needs it. A
    :class:`g500_onshore.gnc.navigation.Estimate` has the same attributes and may be passed
    instead."""

    healthy: bool
    age: float
    status: str = ""


@dataclass(frozen=True)
class AutonomyCommand:
    """What autonomy asks for: thruster ``setpoints`` (5 values) or a body ``wrench``
    [X, Y, Z, N] to allocate. A plain sequence of 5 (setpoints) or 4 (wrench) numbers is
    accepted by :meth:`PriorityArbiter.step` too."""

    setpoints: Sequence[float] | None = None
    wrench: Sequence[float] | None = None


@dataclass(frozen=True, slots=True)
class Decision:
    """The arbiter's output for one cycle.

    ``reason`` is empty when the source drives normally and explains every withheld thrust.
    ``owner`` is who holds control ("joystick" after a take-over, else "autonomy"); ``mode``
    the mission mode; ``safety_reason`` the active safety condition, if any (also reported
    while the joystick drives); ``saturated``: a setpoint had to be clipped to [-1, 1].
    """

    stamp: float
    source: str
    setpoints: tuple[float, ...]
    frame_id: str
    reason: str = ""
    wrench: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    saturated: bool = False
    owner: str = "autonomy"
    mode: str = "idle"
    safety_reason: str = ""

    def command(self, saturated: bool = False) -> Command:
        """The :class:`~g500_onshore.records.Command` to publish; ``saturated`` (e.g. the
        allocation behind autonomy setpoints saturated) is or-ed with :attr:`saturated`."""
        return Command(self.stamp, self.setpoints, self.frame_id, self.source, self.saturated or saturated,
                       self.reason, self.wrench, {"owner": self.owner, "mode": self.mode, "safety": self.safety_reason})


class PriorityArbiter:
    """joystick > safety > autonomy, with the mission services (module docstring)."""

    def __init__(self, settings: ArbiterSettings | None = None, allocate: Allocator | None = None,
                 n_thrusters: int = 5) -> None:
        self.settings = settings if settings is not None else load_bridge().arbiter
        if n_thrusters < 1:
            raise ValueError(f"n_thrusters must be >= 1, got {n_thrusters}")
        self._allocate = allocate
        self._n = n_thrusters
        self._zero = (0.0,) * n_thrusters
        self._frames = dict(self.settings.frame_ids)
        for k in SOURCES:
            self._frames.setdefault(k, "girona500/base_link")
        self.reset()

    # ------------------------------------------------------------------ state

    def reset(self) -> None:
        """Back to the initial state: autonomy owns control, no mission, no latches."""
        self._owner = "autonomy"
        self._mode = "idle"
        self._stop = False
        self._abort_latch = ""          # supervisor abort reason, latched until resume()
        self._nav_latch = ""            # navigation lost for too long, latched until resume()
        self._nav_bad_since: float | None = None
        self._nav_good_since: float | None = None     # navigation usable since (None: it is not)
        self._joy = JoystickInput(self.settings.joystick)
        self._safety: SafetySample | None = None
        self._safety_seen_at: float | None = None
        self._safety_requests_abort = False
        self._safety_stale = False      # a status was seen, then none for safety_timeout
        self._pause_reason = ""
        self._autonomy_malformed = 0
        self._allocation_failures = 0
        self._last_now = -math.inf
        self.last_decision: Decision | None = None

    @property
    def owner(self) -> str:
        return self._owner

    @property
    def mode(self) -> str:
        return self._mode

    @property
    def stop_latched(self) -> bool:
        return self._stop

    @property
    def vehicle_safety(self) -> str:
        """The vehicle's own safety acting or latched ("" if not): a recovery action at or
        above ``abort_level``, or its status not fresh. The bridge is then silent
        (``gnc/output.py``) and autonomy is latched off until ``resume()``."""
        return self._abort_latch

    @property
    def recovery_text(self) -> str:
        """The vehicle's newest recovery action in words ("" before any status)."""
        return "" if self._safety is None else self._supervisor_text(self._safety).removeprefix("recovery action ")

    def latches(self) -> dict[str, Any]:
        """What a restarted bridge must not forget (``gnc/mission_state.py``): the mission mode
        and why it is paused, the operator's override and stop, the vehicle-abort and
        navigation-loss latches (issues 20 and 21)."""
        return {"mode": self._mode, "pause_reason": self._pause_reason, "owner": self._owner,
                "override": self._owner == "joystick", "stop": self._stop,
                "abort_latch": self._abort_latch, "nav_latch": self._nav_latch}

    def restore_latches(self, d: Any) -> None:
        """Put back :meth:`latches` saved by an earlier bridge. Unknown or malformed values are
        ignored; a latch is only ever added here, never cleared (``resume()`` clears them as
        before). A running mission comes back paused: autonomy never resumes by itself."""
        if not isinstance(d, dict):
            return
        if d.get("owner") == "joystick" or d.get("override") is True:
            self._owner = "joystick"
        if d.get("stop") is True:
            self._stop = True
        if isinstance(d.get("abort_latch"), str) and d["abort_latch"]:
            self._abort_latch = d["abort_latch"]
            if "(restored" not in self._abort_latch:
                self._abort_latch += " (restored from before a restart)"
        if isinstance(d.get("nav_latch"), str) and d["nav_latch"]:
            self._nav_latch = d["nav_latch"]
        mode = d.get("mode")
        if mode in ("paused", "aborted", "completed", "running"):
            self._mode = "paused" if mode == "running" else mode
        if isinstance(d.get("pause_reason"), str):
            self._pause_reason = d["pause_reason"]

    @property
    def malformed_joystick(self) -> int:
        """How many joystick messages were ignored as malformed."""
        return self._joy.malformed

    @property
    def last_warning(self) -> str:
        return self._joy.last_warning

    def status(self) -> dict[str, Any]:
        """State for diagnostics."""
        j = self._joy
        return {
            "owner": self._owner, "mode": self._mode, "stop_latched": self._stop,
            "supervisor_abort_latched": self._abort_latch, "navigation_latched": self._nav_latch,
            "safety_status_stale": self._safety_stale, "pause_reason": self._pause_reason,
            "joystick_malformed": j.malformed, "joystick_last_warning": j.last_warning,
            "joystick_last_valid": j.valid_stamp, "autonomy_malformed": self._autonomy_malformed,
            "allocation_failures": self._allocation_failures,
            "last_source": None if self.last_decision is None else self.last_decision.source,
            "last_reason": None if self.last_decision is None else self.last_decision.reason,
        }

    # ------------------------------------------------------------------ services

    def start(self) -> tuple[bool, str]:
        """Start the mission (from idle, aborted or completed). Never overrides the operator
        or a latch: those need ``resume()`` first."""
        if self._mode == "running":
            return False, "mission already running"
        if self._mode == "paused":
            return False, "mission paused: call resume to continue"
        blocker = self._blocker()
        if blocker:
            return False, f"cannot start: {blocker}; call resume first"
        self._mode = "running"
        return True, "mission started"

    def pause(self, reason: str = "") -> tuple[bool, str]:
        """Pause a running mission (zero thrust from autonomy) until ``resume()``; ``reason``
        (e.g. the vehicle's captain ended our external mission) is reported while paused."""
        if self._mode != "running":
            return False, f"no running mission to pause (mode {self._mode})"
        self._mode = "paused"
        self._pause_reason = reason
        return True, "mission paused" + (f": {reason}" if reason else "")

    def resume(self) -> tuple[bool, str]:
        """Hand control back to autonomy: clears the joystick override, the stop latch, the
        supervisor-abort and navigation latches, and continues a paused mission. Refused while
        the safety supervisor still asks for an abort."""
        if self._safety_requests_abort:
            return False, "safety supervisor still requests an abort: " + self._supervisor_text(self._safety)
        if self._safety_stale:
            return False, ("the vehicle's safety status is not fresh (none for more than "
                           f"{self.settings.safety_timeout:g} s): resume refused until it is")
        cleared = []
        if self._owner == "joystick":
            cleared.append("joystick override")
        if self._stop:
            cleared.append("stop")
        if self._abort_latch:
            cleared.append("supervisor abort")
        if self._nav_latch:
            cleared.append("navigation loss")
        self._owner = "autonomy"
        self._stop = False
        self._abort_latch = ""
        self._nav_latch = ""
        self._pause_reason = ""
        self._nav_bad_since = None
        what = ("cleared " + ", ".join(cleared) + "; ") if cleared else ""
        if self._mode == "paused":
            self._mode = "running"
            return True, what + "mission resumed"
        if self._mode == "running":
            return True, what + "autonomy in control"
        return True, what + f"autonomy in control, no mission running (mode {self._mode}): call start"

    def abort(self) -> tuple[bool, str]:
        """Abort the mission: zero autonomous thrust; ``start()`` begins a new one."""
        if self._mode == "aborted":
            return True, "mission already aborted"
        prev = self._mode
        self._mode = "aborted"
        return True, f"mission aborted (was {prev}): no autonomous thrust"

    def _blocker(self) -> str:
        if self._owner == "joystick":
            return "joystick holds control"
        if self._stop:
            return "stop latched"
        if self._abort_latch:
            return f"supervisor abort latched ({self._abort_latch})"
        if self._nav_latch:
            return f"navigation loss latched ({self._nav_latch})"
        return ""

    # ------------------------------------------------------------------ inputs

    def feed_joystick(self, joy: JoySample) -> None:
        """Process a joystick message as it arrives (between cycles), so that no button press
        is lost when several messages come within one cycle. Never raises; malformed messages
        are counted (:attr:`malformed_joystick`, :attr:`last_warning`)."""
        self._process_joy(joy)

    def feed_safety(self, now: float, status: SafetySample) -> None:
        """Process a safety supervisor status as it arrives (``now``: arrival time)."""
        self._process_safety(now, status)

    def _process_joy(self, joy: Any) -> None:
        presses = self._joy.feed(joy)
        if presses is None:
            return
        if presses.stop:
            self._stop = True
        elif presses.take_control:
            self._owner = "joystick"
            self._stop = False

    @staticmethod
    def _supervisor_text(smp: SafetySample | None) -> str:
        if smp is None:
            return "no status"
        try:
            code = int(smp.recovery_action)
        except (TypeError, ValueError, OverflowError):
            code = -1
        name = _RECOVERY_NAMES.get(code, str(smp.recovery_action))
        txt = f"recovery action {name}"
        err = str(smp.error_string or "").strip()
        return txt + (f" ({err})" if err else "")

    def _process_safety(self, now: float, smp: Any) -> None:
        if smp is None:
            return
        if smp is not self._safety:
            self._safety = smp
            self._safety_seen_at = now
            try:
                code = int(smp.recovery_action)
                ok = True
            except (AttributeError, TypeError, ValueError, OverflowError):
                code, ok = 0, False
            if not ok:
                # a status we cannot read: treated as an abort request (conservative)
                self._safety_requests_abort = True
                self._abort_latch = "unreadable safety supervisor status"
            else:
                self._safety_requests_abort = code >= self.settings.abort_level
                if self._safety_requests_abort:
                    self._abort_latch = "safety supervisor: " + self._supervisor_text(smp)

    def _safety_check(self, now: float, nav: Any, link_ok: bool) -> str:
        """The active safety condition ('' if none)."""
        s = self.settings
        nav_reason = ""
        if nav is None:
            nav_reason = "no navigation"
        else:
            try:
                age = float(nav.age)
                healthy = bool(nav.healthy)
            except (AttributeError, TypeError, ValueError):
                age, healthy = math.inf, False
            if not (age <= s.nav_timeout):
                nav_reason = f"navigation stale ({age:.2f} s > {s.nav_timeout:g} s)"
            elif not healthy:
                nav_reason = f"navigation unhealthy ({getattr(nav, 'status', '') or 'no detail'})"
        if not link_ok and not nav_reason:
            nav_reason = "link lost"
        elif not link_ok:
            nav_reason = "link lost; " + nav_reason
        if nav_reason:
            if self._nav_bad_since is None:
                self._nav_bad_since = now
            if (s.nav_latch_after is not None and self._mode == "running" and not self._nav_latch
                    and now - self._nav_bad_since > s.nav_latch_after):
                self._nav_latch = f"{nav_reason} for more than {s.nav_latch_after:g} s"
            self._nav_good_since = None
        else:
            self._nav_bad_since = None
            if self._nav_good_since is None:
                self._nav_good_since = now
        if s.safety_timeout is not None and self._safety_seen_at is not None:
            # the status counts as lost only while navigation arrives (the link is up, the
            # supervisor's stream is gone): a whole link outage is the navigation's rules'
            # (stale, then latched after navigation_latch), and the first status after the
            # link returns has time to arrive
            stale = (now - self._safety_seen_at > s.safety_timeout and self._nav_good_since is not None
                     and now - self._nav_good_since > s.safety_timeout)
            if stale and not self._safety_stale:
                # the vehicle's safety is not fresh: latched like an abort (SPEC 12, issue 20)
                self._abort_latch = f"safety supervisor status lost (none for more than {s.safety_timeout:g} s)"
            self._safety_stale = stale
        if self._abort_latch:
            return self._abort_latch + ("" if self._safety_requests_abort or self._safety_stale
                                        else " (latched: call resume)")
        if self._nav_latch:
            return f"navigation loss latched ({self._nav_latch}): call resume"
        if nav_reason:
            return nav_reason
        return ""

    # ------------------------------------------------------------------ output

    def _clip(self, values: Sequence[float]) -> tuple[tuple[float, ...], bool, str]:
        """Setpoints from an allocator/autonomy: (clipped values, saturated, error)."""
        try:
            vals = [float(v) for v in values]
        except (TypeError, ValueError):
            return self._zero, False, "setpoints are not numbers"
        if len(vals) != self._n:
            return self._zero, False, f"{len(vals)} setpoints, expected {self._n}"
        if _isfinite(sum(vals)) and -1.0 <= min(vals) and max(vals) <= 1.0:
            return tuple(vals), False, ""       # the common case: nothing to clip
        sat = False
        out = []
        for v in vals:
            if not _isfinite(v):
                return self._zero, False, f"non-finite setpoint {v!r}"
            if v > 1.0:
                v, sat = 1.0, True
            elif v < -1.0:
                v, sat = -1.0, True
            out.append(v)
        return tuple(out), sat, ""

    def _allocate_wrench(self, wrench: tuple[float, ...]) -> tuple[tuple[float, ...], bool, str]:
        if self._allocate is None:
            return self._zero, False, "no thrust allocator configured"
        if all(w == 0.0 for w in wrench):
            return self._zero, False, ""
        try:
            sp = self._allocate(tuple(wrench))
        except Exception as exc:  # noqa: BLE001 - an allocator failure must never escape a cycle
            self._allocation_failures += 1
            return self._zero, False, f"thrust allocation failed: {type(exc).__name__}: {exc}"
        sp, sat, err = self._clip(sp)
        if err:
            self._allocation_failures += 1
            return self._zero, False, "thrust allocation: " + err
        return sp, sat, ""

    def _decision(self, now: float, source: str, reason: str, safety: str, setpoints: tuple[float, ...] | None = None,
                  wrench: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0), saturated: bool = False) -> Decision:
        d = Decision(now, source, self._zero if setpoints is None else setpoints, self._frames[source], reason,
                     wrench, saturated, self._owner, self._mode, safety)
        self.last_decision = d
        return d

    def _autonomy(self, now: float, cmd: Any, safety: str) -> Decision:
        if cmd is None:
            return self._decision(now, "idle", "no autonomy command", safety)
        if isinstance(cmd, AutonomyCommand):
            sp, wr = cmd.setpoints, cmd.wrench
        else:
            try:
                n = len(cmd)
            except TypeError:
                n = -1
            sp, wr = (cmd, None) if n == self._n else ((None, cmd) if n == 4 else (None, None))
            if sp is None and wr is None:
                self._autonomy_malformed += 1
                return self._decision(now, "safety", f"autonomy command malformed ({n} values)", safety)
        if sp is not None:
            out, sat, err = self._clip(sp)
            if err:
                self._autonomy_malformed += 1
                return self._decision(now, "safety", "autonomy command rejected: " + err, safety)
            return self._decision(now, "autonomy", "", safety, out, saturated=sat)
        try:
            w = tuple(float(x) for x in wr)
        except (TypeError, ValueError):
            w = ()
        if len(w) != 4 or not all(map(_isfinite, w)):
            self._autonomy_malformed += 1
            return self._decision(now, "safety", "autonomy wrench malformed", safety)
        out, sat, err = self._allocate_wrench(w)
        if err:
            return self._decision(now, "safety", err, safety)
        return self._decision(now, "autonomy", "", safety, out, w, sat)

    def step(self, now: float, *, joy: JoySample | None = None, safety: SafetySample | None = None,
             nav: Any = None, autonomy: AutonomyCommand | Sequence[float] | None = None,
             link_ok: bool = True, mission_state: str = "active") -> Decision:
        """Arbitrate one control cycle.

        ``joy`` / ``safety``: the latest messages (the same one may be passed again; buttons
        act on new messages only). ``nav``: a :class:`NavStatus` or navigation ``Estimate``
        (None: no navigation). ``autonomy``: the controller's command. ``link_ok``: False when
        the bridge knows the link to the vehicle is down. ``mission_state``: "active", or
        "completed"/"failed" when guidance has finished (autonomy then goes idle).
        """
        try:
            now = float(now)
        except (TypeError, ValueError):
            now = math.nan
        if not _isfinite(now):
            return self._decision(self._last_now if _isfinite(self._last_now) else 0.0, "safety"
                                  if self._owner != "joystick" else "joystick", "invalid cycle time", "invalid cycle time")
        self._last_now = now
        if joy is not None:
            self._process_joy(joy)
        self._process_safety(now, safety)
        if mission_state in ("completed", "failed") and self._mode == "running":
            self._mode = "completed"
        safety_reason = self._safety_check(now, nav, link_ok)

        if self._stop:
            return self._decision(now, "stop", "operator stop (latched: take control or call resume)", safety_reason)
        if self._owner == "joystick":
            j = self._joy
            js = self.settings.joystick
            if j.valid_stamp is None or now - j.valid_stamp > js.timeout:
                age = math.inf if j.valid_stamp is None else now - j.valid_stamp
                return self._decision(now, "joystick", f"{JOYSTICK_LOST} (no valid message for {age:.2f} s)",
                                      safety_reason)
            sp, sat, err = self._allocate_wrench(j.wrench)
            return self._decision(now, "joystick", err, safety_reason, sp, j.wrench if not err else (0.0,) * 4, sat)
        if safety_reason:
            return self._decision(now, "safety", "safety: " + safety_reason, safety_reason)
        if self._mode != "running":
            text = {"idle": "no mission started", "paused": "mission paused", "aborted": "mission aborted",
                    "completed": "mission completed"}[self._mode]
            if self._mode == "paused" and self._pause_reason:
                text += f": {self._pause_reason}"
            return self._decision(now, "idle", text, safety_reason)
        if mission_state not in ("active", "completed", "failed"):
            return self._decision(now, "idle", f"unknown mission state {mission_state!r}", safety_reason)
        return self._autonomy(now, autonomy, safety_reason)

