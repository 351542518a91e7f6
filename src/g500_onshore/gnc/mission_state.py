"""The mission-state file: the control cycle's progress persisted as JSON (SPEC section 6, issue 5).

The onshore bridge saves :meth:`~g500_onshore.gnc.cycle.ControlCycle.snapshot` here, so that a
restarted bridge comes back with autonomy off, says which waypoint it was on, and continues
from there when the resume service is called. The file is
``{"version", "mission", "saved_at", "snapshot"}``; ``mission`` is :func:`mission_key` of the
mission flown, so a saved state belongs to that mission (waypoints and control mode) only.

No clock is read here: the caller passes the time a snapshot is saved at.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
from typing import Any, Callable, Mapping

from ..records import waypoint_number

__all__ = ["StateFile", "mission_key", "saved_phase", "describe_snapshot", "resume_after_restart",
           "STATE_VERSION", "SAVE_PERIOD", "RESUME_MAX_AGE", "RESUME_MAX_OFF_PATH"]

STATE_VERSION = 1
SAVE_PERIOD = 5.0       # s: an unchanged progress is saved again after this long
RESUME_MAX_AGE = 30.0   # s: a saved state older than this is not resumed by itself (issue 21)
RESUME_MAX_OFF_PATH = 2.0   # m: nor with the vehicle further than this from the leg


def mission_key(waypoints: Any, mode: str) -> str:
    """A short fingerprint of the mission (waypoints, mode): a saved state belongs to it only."""
    text = json.dumps([[round(float(c), 6) for c in w] for w in waypoints] + [mode])
    return hashlib.sha1(text.encode()).hexdigest()[:16]


class StateFile:
    """The bridge's persisted mission progress: ``{"version", "mission", "saved_at", "snapshot"}``.

    Written atomically (temporary file + rename) so that a crash mid-write leaves the previous
    state. An unreadable, corrupt or foreign (other mission) file is ignored with a reason.
    An empty ``path`` disables persistence (loading finds nothing, saving does nothing).
    """

    def __init__(self, path: str, key: str) -> None:
        self.path = path
        self.key = key
        self._last_key: Any = None
        self._last_save = -math.inf
        self.saved_at = math.nan        # when the state loaded last was saved (its clock)

    def load(self) -> tuple[dict | None, str]:
        """(snapshot or None, what happened)."""
        if not self.path:
            return None, "persistence disabled"
        try:
            with open(self.path, encoding="utf-8") as f:
                data = json.load(f)
        except FileNotFoundError:
            return None, f"no saved state at {self.path}"
        except (OSError, ValueError) as exc:
            return None, f"saved state {self.path} unreadable ({exc}); ignored"
        if not isinstance(data, dict) or data.get("version") != STATE_VERSION or not isinstance(
                data.get("snapshot"), dict):
            return None, f"saved state {self.path} has an unknown format; ignored"
        if data.get("mission") != self.key:
            return None, f"saved state {self.path} belongs to another mission; ignored"
        at = data.get("saved_at")
        self.saved_at = float(at) if isinstance(at, (int, float)) else math.nan
        return data["snapshot"], f"restored from {self.path}"

    def load_unfinished(self) -> tuple[dict | None, str]:
        """:meth:`load`, except that a completed mission is not restored (it starts afresh)."""
        saved, how = self.load()
        if saved is not None and saved_phase(saved) == "done":
            return None, f"saved state {self.path}: that mission was completed; starting afresh"
        return saved, how

    def save(self, snapshot: Mapping[str, Any], t: float) -> None:
        if not self.path:
            return
        folder = os.path.dirname(os.path.abspath(self.path))
        os.makedirs(folder, exist_ok=True)
        data = {"version": STATE_VERSION, "mission": self.key, "saved_at": float(t), "snapshot": snapshot}
        fd, tmp = tempfile.mkstemp(prefix=".bridge_state.", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(data, f, default=_json_default, allow_nan=True)
            os.replace(tmp, self.path)
        except BaseException:
            try:
                os.unlink(tmp)
            except OSError:
                pass
            raise

    def save_if_due(self, snapshot: Mapping[str, Any] | Callable[[], Mapping[str, Any]], progress: Any, now: float,
                    force: bool = False) -> bool:
        """Save when ``force``d, when the progress changed (active waypoint, phase, source, mission
        state of a :class:`~g500_onshore.records.Progress`, or None), every :data:`SAVE_PERIOD`
        seconds otherwise, and when the clock went back. True when it saved; a failed save
        raises and is tried again next time. ``snapshot`` may be a function that makes it:
        then called only when a save is due (the bridge calls this every 10 Hz cycle)."""
        key = (None if progress is None else
               (progress.active_waypoint, progress.phase, progress.source, progress.mission_state))
        if not (force or key != self._last_key or now - self._last_save >= SAVE_PERIOD or now < self._last_save):
            return False
        self.save(snapshot() if callable(snapshot) else snapshot, now)
        self._last_key, self._last_save = key, now
        return True


def saved_phase(snapshot: Mapping[str, Any]) -> Any:
    """The guidance phase of a saved snapshot ("done": the mission was completed)."""
    g = snapshot.get("guidance")
    return g.get("phase") if isinstance(g, Mapping) else snapshot.get("phase")


def describe_snapshot(snapshot: Mapping[str, Any]) -> str:
    """Where a saved mission was, for the operator: "was on waypoint 3 of 5 (tracking)" (numbered 1..n)."""
    g = snapshot.get("guidance") if isinstance(snapshot.get("guidance"), Mapping) else snapshot
    k, n, phase = g.get("active_waypoint"), g.get("n_waypoints"), g.get("phase")
    if k is None:
        return "mission progress restored"
    return (f"was on waypoint {waypoint_number(k, n)}" + (f" of {n}" if n is not None else "")
            + (f" ({phase})" if phase else ""))


def _json_default(x: Any) -> Any:
    if hasattr(x, "tolist"):
        return x.tolist()
    if hasattr(x, "item"):
        return x.item()
    if isinstance(x, (set, frozenset, tuple)):
        return list(x)
    return str(x)


def resume_after_restart(saved_at: float, now: float, cross_track: float, *, latched: str = "",
                         max_age: float = RESUME_MAX_AGE, max_off_path: float = RESUME_MAX_OFF_PATH) -> tuple[bool, str]:
    """May a restarted bridge resume its restored mission by itself (``~resume_after_restart``,
    opt-in, issue 21)? Only when the state is fresh (saved at most ``max_age`` seconds before
    ``now``, same clock), the vehicle near the path (``|cross_track|`` at most ``max_off_path``
    metres from the leg, from the bridge's own estimate) and no latch (override, stop, abort,
    navigation loss: ``latched`` names it) was set; else the operator's resume, as always.
    Returns (resume?, why)."""
    if latched:
        return False, f"not resuming by itself: {latched} was latched before the restart"
    age = now - saved_at
    if not math.isfinite(age) or age < -1.0 or age > max_age:
        return False, f"not resuming by itself: the saved state is {age:.1f} s old (> {max_age:g} s)"
    if not math.isfinite(cross_track):
        return False, "not resuming by itself: no cross-track estimate yet"
    if abs(cross_track) > max_off_path:
        return False, (f"not resuming by itself: the vehicle is {abs(cross_track):.1f} m off the path "
                       f"(> {max_off_path:g} m)")
    return True, (f"resuming after the restart: state {age:.1f} s old, vehicle {abs(cross_track):.2f} m "
                  f"from the path")
