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

from dataclasses import dataclass
from typing import Any, Mapping, NamedTuple, Sequence

from ..params import ParameterError, mapping

__all__ = ["AccessSettings", "CallerFilter", "Admission", "parse_access", "node_name"]


def node_name(name: str) -> str:
    """A node name as ROS gives it in a connection header (``/joy_node``): leading slash."""
    name = str(name).strip()
    return name if name.startswith("/") else "/" + name


@dataclass(frozen=True)
class AccessSettings:
    """``joystick_publishers`` (empty: the first publisher seen) and ``service_callers``
    (empty: anyone): node names."""

    joystick_publishers: tuple[str, ...]
    service_callers: tuple[str, ...]


def _names(name: str, value: Any) -> tuple[str, ...]:
    if value is None:
        return ()
    if isinstance(value, str):
        value = [v for v in value.replace(",", " ").split()]
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) and v.strip() for v in value):
        raise ParameterError(name, f"must be a list of node names, got {value!r}")
    return tuple(node_name(v) for v in value)


def parse_access(m: Mapping[str, Any], name: str = "bridge.access") -> AccessSettings:
    """The ``access`` section of ``config/bridge.yaml``; a bad value raises ParameterError
    naming it."""
    m = mapping(name, m)
    known = {"joystick_publishers", "service_callers"}
    unknown = sorted(set(m) - known)
    if unknown:
        raise ParameterError(f"{name}.{unknown[0]}", f"unknown key; expected one of {', '.join(sorted(known))}")
    missing = sorted(known - set(m))
    if missing:
        raise ParameterError(f"{name}.{missing[0]}", "missing (config/bridge.yaml holds every key)")
    return AccessSettings(_names(f"{name}.joystick_publishers", m["joystick_publishers"]),
                          _names(f"{name}.service_callers", m["service_callers"]))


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
