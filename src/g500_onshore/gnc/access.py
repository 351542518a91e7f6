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

Navigation (issue 21) goes through the same filter: ``access.navigation_publishers`` (COLA2's
navigator node ``/girona500/navigator`` by default; empty: the first publisher seen), so a
replayed bag or a misconfigured laptop publishing ``NavSts`` is never fused, whoever started
first.

Strangers on the bridge's own outputs (issue 21): :func:`output_publishers` sorts the other
publishers of the setpoints and body force request topics (the ROS adapter asks the master
who they are) into those a COLA2 vehicle is expected to have there (its controller, its
teleoperation and its safety nodes: SPEC section 12) and strangers, for ``/diagnostics`` and
the monitor.
"""
from __future__ import annotations

from typing import NamedTuple, Sequence

from ..params.bridge import AccessSettings, node_name, parse_access

__all__ = ["AccessSettings", "CallerFilter", "Admission", "parse_access", "node_name", "EXPECTED_COLA2",
           "OutputPublishers", "output_publishers", "output_status"]

#: COLA2 nodes expected to publish on the vehicle's setpoints / request topics (SPEC section 12):
#: the controller co-publishes setpoints at 10 Hz, teleoperation and the safety supervisor
#: (emergency surface) send their own. Matched on the last part of the node name.
EXPECTED_COLA2 = ("controller", "teleoperation", "safety_supervisor", "safety", "setpoints_selector",
                  "captain", "pilot")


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


class OutputPublishers(NamedTuple):
    """Who else publishes on one of the bridge's output topics."""

    topic: str
    expected: tuple[str, ...]       # COLA2's own nodes, expected there
    strangers: tuple[str, ...]      # anyone else


def output_publishers(topic: str, publishers: Sequence[str], own: Sequence[str],
                      expected: Sequence[str] = EXPECTED_COLA2) -> OutputPublishers:
    """Sort the publishers of ``topic`` (node names, as the master lists them) other than the
    bridge's own (``own``: the bridge, and in simulation the link emulator relaying it);
    ``expected`` holds COLA2's node base names (``controller``, ...) or whole node names."""
    mine = {node_name(o) for o in own}
    exp, strange = [], []
    for p in sorted({node_name(p) for p in publishers} - mine):
        (exp if p in expected or p.rstrip("/").rsplit("/", 1)[-1] in expected else strange).append(p)
    return OutputPublishers(topic, tuple(exp), tuple(strange))


def output_status(found: Sequence[OutputPublishers]) -> tuple[str, int, str, dict[str, str]]:
    """(name, level 0/1, message, values) for ``/diagnostics``: strangers warn, COLA2's own
    nodes are named as expected."""
    strangers = [(f.topic, s) for f in found for s in f.strangers]
    expected = [(f.topic, e) for f in found for e in f.expected]
    if strangers:
        msg = "other publishers on the bridge's outputs: " + ", ".join(f"{s} on {t}" for t, s in strangers)
    elif expected:
        msg = "only COLA2's own nodes beside the bridge (expected): " + ", ".join(sorted({e for _, e in expected}))
    else:
        msg = "no other publisher on the bridge's outputs"
    values = {f"stranger {s}": t for t, s in strangers}
    values.update({f"expected {e}": t for t, e in expected})
    values["strangers"] = str(len(strangers))
    return ("g500_onshore: output topics", 1 if strangers else 0, msg, values)
