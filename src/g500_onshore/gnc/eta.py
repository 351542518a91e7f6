"""The mission's own clock (issue 21): elapsed time, path remaining and ETA as the bridge knows
them, carried by every progress record so that a monitor started mid-mission is right at once.

:class:`MissionClock` is fed each control cycle (time, who drove, the guidance phase and the
active waypoint, the path remaining). The ETA is the path remaining at the mean speed of the
tracking phases so far, plus the turns still to come at the mean duration of the turns so far
(the vehicle turns on the spot at a waypoint when the next leg's course is far off: SPEC
section 5, Eq. 17's second condition): a path-length ratio alone would count the turns behind
the vehicle as slow going and overestimate what is left.

Time is passed in; nothing here reads a clock.
"""
from __future__ import annotations

import math

__all__ = ["MissionClock"]


class MissionClock:
    """Accumulates the tracking and turning time of one mission (see the module docstring)."""

    def __init__(self, n_waypoints: int, path_length: float) -> None:
        self.n = int(n_waypoints)
        self.path_length = float(path_length)
        self.start = math.nan
        self.tracking = 0.0          # [s] autonomy tracking a leg
        self.turning = 0.0           # [s] autonomy turning at a waypoint
        self.turns = 0               # turns completed
        self._turn_now = 0.0         # [s] into the current turn
        self._last: tuple[float, str] | None = None   # (t, phase) of the previous autonomy cycle

    def started(self, t: float) -> None:
        self.start = float(t)

    def restore(self, data: object) -> None:
        """From :meth:`snapshot` (a restarted bridge keeps the mission's clock)."""
        if not isinstance(data, dict):
            return
        for key in ("start", "tracking", "turning"):
            v = data.get(key)
            if isinstance(v, (int, float)):
                setattr(self, key, float(v))
        if isinstance(data.get("turns"), int):
            self.turns = data["turns"]

    def snapshot(self) -> dict:
        return {"start": self.start, "tracking": self.tracking, "turning": self.turning, "turns": self.turns}

    def update(self, t: float, autonomy: bool, phase: str) -> None:
        """One control cycle at ``t``: autonomy drove it (or not) in guidance ``phase``."""
        prev = self._last
        if not autonomy or not math.isfinite(self.start):
            self._last = None
            return
        if prev is not None and 0.0 < t - prev[0] <= 1.0:
            dt = t - prev[0]
            if prev[1] == "turning":
                self.turning += dt
                self._turn_now += dt
            elif prev[1] == "tracking":
                self.tracking += dt
        if prev is not None and prev[1] == "turning" and phase != "turning":
            self.turns += 1
            self._turn_now = 0.0
        self._last = (float(t), phase)

    def eta(self, remaining: float, active_waypoint: int, phase: str) -> float:
        """[s] left: ``remaining`` [m] at the mean tracking speed, plus the turns to come (NaN
        until 2 % of the path is flown)."""
        if phase == "done":
            return 0.0
        flown = self.path_length - remaining
        if not (math.isfinite(remaining) and self.tracking > 0.0 and flown >= 0.02 * self.path_length):
            return math.nan
        speed = flown / self.tracking
        mean_turn = self.turning / self.turns if self.turns else 0.0
        if phase == "turning":
            turns_left = max(0, self.n - 2 - active_waypoint)
            this_turn = max(0.0, mean_turn - self._turn_now)
        else:
            turns_left = max(0, self.n - 1 - active_waypoint)
            this_turn = 0.0
        return remaining / speed + this_turn + turns_left * mean_turn
