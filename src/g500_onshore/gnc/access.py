"""Who may drive (issue 14, item 4): the joystick publishers and service callers the bridge obeys.

On a trial day several laptops share the buoy network, and a second joystick node on the
joystick topic would otherwise be obeyed like the operator's. A :class:`CallerFilter` decides,
from the caller's node name alone (the ROS adapter passes it in), whether a message or a
service call counts:

* ``allowed`` names given: only those callers;
* none given and ``first_seen`` (the joystick): the first caller seen becomes the allowed
  one, and any other is ignored with a warning naming it;
* none given and not ``first_seen`` (the mission services): anyone, as before.

Every ignored caller is counted and reported (:meth:`CallerFilter.status` for
``/diagnostics``); the first message ignored from a caller gives a warning to log.
"""
from __future__ import annotations

from typing import NamedTuple, Sequence

from ..params.bridge import AccessSettings, node_name, parse_access

__all__ = ["AccessSettings", "CallerFilter", "Admission", "parse_access", "node_name"]


class Admission(NamedTuple):
    """``admitted``; ``warning``: a line to log the first time a caller is ignored, else ""."""

    admitted: bool
    warning: str = ""


class CallerFilter:
    """The decision for one input (the joystick topic, or the mission services)."""

    def __init__(self, what: str, allowed: Sequence[str] = (), first_seen: bool = False) -> None:
        self.what = what
        self.allowed: tuple[str, ...] = tuple(node_name(a) for a in allowed)
        self.first_seen = first_seen and not self.allowed
        self.ignored: dict[str, int] = {}
        self.admitted = 0

    def admit(self, caller: str) -> Admission:
        """Does a message or call from node ``caller`` count?"""
        who = node_name(caller) if caller else "(unknown caller)"
        if not self.allowed:
            if not self.first_seen:
                self.admitted += 1
                return Admission(True)
            self.allowed = (who,)              # the first publisher seen is the operator's
        if who in self.allowed:
            self.admitted += 1
            return Admission(True)
        n = self.ignored[who] = self.ignored.get(who, 0) + 1
        if n > 1:
            return Admission(False)
        how = ("the first publisher seen" if self.first_seen else "the configured ones")
        return Admission(False, f"{self.what} from {who} ignored: only {', '.join(self.allowed)} ({how}) is obeyed")

    def status(self) -> tuple[str, int, str, dict[str, str]]:
        """(name, level 0/1, message, values) for ``/diagnostics``."""
        allowed = ", ".join(self.allowed) or ("the first seen" if self.first_seen else "anyone")
        if self.ignored:
            msg = f"ignored {self.what} from " + ", ".join(f"{k} ({v})" for k, v in sorted(self.ignored.items()))
        else:
            msg = f"obeying {allowed}"
        values = {"allowed": allowed, "admitted": str(self.admitted)}
        values.update({f"ignored {k}": str(v) for k, v in sorted(self.ignored.items())})
        return (f"g500_onshore: {self.what} access", 1 if self.ignored else 0, msg, values)
