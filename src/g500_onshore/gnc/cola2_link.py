"""The bridge's side of a COLA2 vehicle's own software (issue 20; SPEC 12): the teleoperation
heartbeat, the captain, a second station on shore.

* **Heartbeat.** Each second the vehicle publishes "N ok" on ``teleoperation/ack``; the station
  on shore answers "N+1 ack" on ``input_to_teleoperation/ack``. With no answer for 60 s while
  its captain is idle the vehicle raises ABORT_AND_SURFACE. :meth:`Cola2Link.on_heartbeat`
  answers only while the bridge is the station (``cola2.station``) *and healthy*: its control
  loop ticked within ``cola2.loop_timeout`` and its navigation estimate is fresh, so that a
  wedged bridge lets the vehicle's rule act.
* **A second station.** Another node publishing on ``input_to_teleoperation/ack`` (COLA2's own
  teleoperation on another computer) answers the heartbeat too, so the vehicle's rule no
  longer says anything about this bridge: :func:`other_stations` names it (the node reads the
  publishers from the ROS master).
* **Captain.** ``captain/captain_status`` (``cola2_msgs/CaptainStatus``): a start is refused
  while the captain runs a mission of its own (``cola2.captain_busy``: its requests at NORMAL
  would add to ours).

Nothing here reads a clock: times are passed in.
"""
from __future__ import annotations

import math
import re
from typing import Iterable

from ..params import CAPTAIN_STATES, Cola2Settings

__all__ = ["Cola2Link", "heartbeat_reply", "other_stations", "captain_state_name"]


_OK = re.compile(r"^\s*(\d+)\s+ok\s*$")
#: [s] a captain status older than this is not believed (COLA2 sends it at about 2 Hz)
CAPTAIN_FRESH = 3.0


def heartbeat_reply(text: str) -> str | None:
    """ "N ok" -> "N+1 ack" (None for anything else).

    >>> heartbeat_reply("41 ok")
    '42 ack'
    >>> heartbeat_reply("hello") is None
    True
    """
    m = _OK.match(str(text))
    return None if m is None else f"{int(m.group(1)) + 1} ack"


def other_stations(publishers: Iterable[str], own: str) -> list[str]:
    """The publishers of ``input_to_teleoperation/ack`` other than this node (sorted)."""
    return sorted({p for p in publishers if p and p != own})


def captain_state_name(state: int) -> str:
    return CAPTAIN_STATES[state] if 0 <= state < len(CAPTAIN_STATES) else f"state {state}"


class Cola2Link:
    """Heartbeat answers, the captain's state, a second station (module docstring)."""

    def __init__(self, settings: Cola2Settings) -> None:
        self.settings = settings
        self.last_heartbeat = -math.inf      # when the vehicle's "N ok" last arrived
        self.last_answer = -math.inf         # when we last answered
        self.unanswered = 0                  # heartbeats not answered (not healthy / not the station)
        self.unanswered_reason = ""
        self.captain_state: int | None = None
        self.captain_message = ""
        self.captain_seen = -math.inf
        self.stations: list[str] = []
        self.disabled_by_captain = ""

    # ------------------------------------------------------------------ heartbeat
    def on_heartbeat(self, now: float, text: str, *, loop_age: float, nav_fresh: bool) -> str | None:
        """The reply to publish for a "N ok" that arrived at ``now`` (None: no answer).
        ``loop_age``: seconds since the last control cycle ran; ``nav_fresh``: the estimate
        is healthy."""
        reply = heartbeat_reply(text)
        if reply is None:
            return None
        self.last_heartbeat = now
        s = self.settings
        why = ("not the station on shore (cola2.station: false)" if not s.station else
               f"control loop not ticking ({loop_age:.1f} s)" if not loop_age <= s.loop_timeout else
               "navigation not fresh" if not nav_fresh else "")
        if why:
            self.unanswered += 1
            self.unanswered_reason = why
            return None
        self.last_answer = now
        self.unanswered_reason = ""
        return reply

    def heartbeat_age(self, now: float) -> float:
        """Seconds since the vehicle's last heartbeat (inf: never)."""
        return now - self.last_heartbeat

    # ------------------------------------------------------------------ captain
    def on_captain(self, now: float, state: int, message: str = "") -> None:
        self.captain_state, self.captain_message, self.captain_seen = int(state), str(message), now

    def captain(self, now: float) -> str:
        """The captain's state name ("" when unknown or not fresh)."""
        if self.captain_state is None or now - self.captain_seen > CAPTAIN_FRESH:
            return ""
        return captain_state_name(self.captain_state)

    def captain_blocks(self, now: float) -> str:
        """Why a start is refused because of the captain ("" if it is not)."""
        name = self.captain(now)
        if name and name in self.settings.captain_busy:
            msg = f": {self.captain_message}" if self.captain_message else ""
            return f"the vehicle's captain runs a mission of its own ({name}{msg}); its requests would add to ours"
        return ""

    def on_disable(self, now: float) -> str:
        """The captain called our ``disable``: the reason autonomy pauses."""
        self.disabled_by_captain = "the vehicle's captain ended our external mission (called disable)"
        return self.disabled_by_captain

    # ------------------------------------------------------------------ stations
    def on_stations(self, publishers: Iterable[str], own: str) -> str:
        """Update the publishers on ``input_to_teleoperation/ack``; a warning naming a second
        station ("" when none)."""
        self.stations = other_stations(publishers, own)
        return self.second_station()

    def second_station(self) -> str:
        if not self.stations:
            return ""
        return (f"a second station answers the vehicle's heartbeat ({', '.join(self.stations)}): the vehicle's "
                f"60 s rule no longer watches this bridge")

    def status(self, now: float) -> dict[str, str]:
        age = self.heartbeat_age(now)
        return {"heartbeat_age": "never" if not math.isfinite(age) else f"{age:.1f}",
                "answering": str(self.settings.station and not self.unanswered_reason),
                "unanswered": str(self.unanswered), "unanswered_reason": self.unanswered_reason,
                "captain": self.captain(now) or "unknown", "second_station": ", ".join(self.stations)}
