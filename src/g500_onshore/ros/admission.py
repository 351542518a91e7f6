"""What the bridge obeys, and when its navigation was stamped: the node's glue to
:mod:`..gnc.clock` (the clock offset, issue 14 item 3) and :mod:`..gnc.access` (who may
drive, item 4). The decisions are theirs; this module reads the parameters and the callers'
node names from the messages.

Parameters: the ``clock`` and ``access`` sections of the bridge configuration, with the
private parameters ``~clock_offset``, ``~joystick_publishers``, ``~service_callers`` and
``~navigation_publishers`` (issue 21: whose ``NavSts`` is fused) over them; a bad one is a :class:`~g500_onshore.params.ParameterError` naming the private
parameter when it was the one given.
"""
from __future__ import annotations

import dataclasses
from typing import Any

from .. import params as P
from ..gnc.access import Admission, CallerFilter, parse_access
from ..gnc.clock import ClockOffset, parse_clock
from . import params as RP

__all__ = ["InputAdmission", "caller_of"]

#: private parameter -> (bridge section, key)
_PRIVATE = (("clock_offset", "clock", "offset"),
            ("joystick_publishers", "access", "joystick_publishers"),
            ("service_callers", "access", "service_callers"),
            ("navigation_publishers", "access", "navigation_publishers"))


def caller_of(msg: Any) -> str:
    """The node name of the publisher of a message (or the caller of a service request)."""
    header = getattr(msg, "_connection_header", None) or {}
    return str(header.get("callerid", ""))


class InputAdmission:
    """The measured clock offset and the two caller filters (joystick, mission services).

    Not thread-safe: the node calls it under its own lock (the callbacks update it).
    """

    def __init__(self, clock: ClockOffset, joystick: CallerFilter, services: CallerFilter,
                 navigation: CallerFilter | None = None) -> None:
        self.clock = clock
        self.joystick = joystick
        self.services = services
        self.navigation = navigation if navigation is not None else CallerFilter("navigation", first_seen=True)

    @classmethod
    def from_params(cls, get: RP.Getter) -> "InputAdmission":
        """From ``bridge.clock`` / ``bridge.access`` with the private parameters over them."""
        data, _ = RP.file_section(get, "bridge", "bridge.yaml")
        sections = {"clock": dict(data.get("clock") or {}), "access": dict(data.get("access") or {})}
        given = {}
        for param, sect, key in _PRIVATE:
            value = get(f"~{param}", RP.MISSING)
            if value is not RP.MISSING:
                sections[sect][key] = value
                given[f"bridge.{sect}.{key}"] = param
        try:
            acc, clock_settings = parse_access(sections["access"]), parse_clock(sections["clock"])
        except P.ParameterError as exc:      # name the private parameter when it was the one given
            if exc.name not in given:
                raise
            raise P.ParameterError(given[exc.name], str(exc).split(": ", 1)[-1]) from None
        return cls(ClockOffset(clock_settings),
                   CallerFilter("joystick messages", acc.joystick_publishers, first_seen=True),
                   CallerFilter("mission service calls", acc.service_callers),
                   CallerFilter("navigation", acc.navigation_publishers, first_seen=True))

    def correct(self, sample: Any, now: float) -> Any:
        """Measure a navigation sample's stamp offset and correct it (``clock.offset``: auto or a
        fixed value); the sample itself when the correction changes nothing."""
        self.clock.observe(sample.stamp, now)
        corrected = self.clock.correct(sample.stamp)
        return sample if corrected == sample.stamp else dataclasses.replace(sample, stamp=corrected)

    def explain(self, reason: str) -> str:
        """A stale / future-stamp rejection names the measured clock offset."""
        from ..gnc.navigation import Reason

        return self.clock.explain(reason) if reason in (Reason.STALE, Reason.FUTURE) else reason

    def admit_joystick(self, msg: Any) -> Admission:
        return self.joystick.admit(caller_of(msg))

    def admit_service(self, req: Any) -> Admission:
        return self.services.admit(caller_of(req))

    def admit_navigation(self, msg: Any) -> Admission:
        return self.navigation.admit(caller_of(msg))

    def status(self) -> list:
        """The ``/diagnostics`` statuses: clock offset, joystick, service callers, navigation
        publishers."""
        return [self.clock.status(), self.joystick.status(), self.services.status(), self.navigation.status()]
