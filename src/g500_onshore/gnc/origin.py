"""A mission in latitude/longitude against the navigator's live origin (issue 20; SPEC 3, 12).

The bridge flies in the navigator's NED frame: ``NavSts.position`` (N, E) is measured from
``NavSts.origin`` (:mod:`g500_onshore.geodesy`, COLA2's local tangent plane on WGS-84). A COLA2
mission file is in latitude/longitude; read about an origin O_m (``--origin``, the file's
``<ned_origin>``, ``G500_ORIGIN``, or the navigator's own at the bridge's start), its waypoints
are NED about O_m. Flown against a navigator whose origin is O_v, every waypoint is off by
the offset of O_m from O_v (to first order the same for all: ``latlon_to_ned(O_v, O_m)``), so:

* a start or resume is refused, with a plain message, while no navigation with a usable
  origin has arrived, while the navigator's newest origin is not usable (latitude =
  longitude = 0 is COLA2's mark for invalid navigation), or while it lies farther than
  ``cola2.origin_tolerance`` [m] from the mission's;
* a running mission (an autostarted one too) pauses as soon as a navigation message brings
  an origin that is not usable or lies that far from the mission's (the navigator was reset
  about a new origin: the waypoints are no longer where the file says); before the first
  navigation message autonomy cannot drive anyway, so nothing pauses then;
* a mission written in NED (a YAML mission) has no origin of its own and is never checked.

Nothing here reads a clock.

>>> chk = NavigatorOrigin((41.7775, 3.0345), 1.0)
>>> chk.problem().startswith("no navigation with a usable NavSts.origin")
True
>>> chk.observe(41.7775, 3.0345); chk.problem()
''
>>> chk.observe(41.7776, 3.0345); print(chk.problem()[:60])
the navigator's NavSts.origin (41.7776000, 3.0345000) is 11.
"""
from __future__ import annotations

import math
from typing import Sequence

from .. import geodesy

__all__ = ["NavigatorOrigin", "origin_distance"]


def origin_distance(a: Sequence[float], b: Sequence[float]) -> float:
    """Distance [m] of origin ``b`` from origin ``a`` (both (lat, lon) [deg], checked), on
    the tangent plane at ``a``: the shift of every waypoint of a mission read about ``a``
    and flown about ``b`` (to first order in the distance / Earth's radius)."""
    n, e = geodesy.latlon_to_ned(float(b[0]), float(b[1]), a)
    return math.hypot(n, e)


class NavigatorOrigin:
    """The mission's NED origin (None: a NED mission, never checked) against the newest
    ``NavSts.origin`` seen (module docstring). ``tolerance`` [m]."""

    def __init__(self, mission_origin: Sequence[float] | None, tolerance: float) -> None:
        self.mission = None if mission_origin is None else geodesy.check_origin(mission_origin)
        if not (math.isfinite(tolerance) and tolerance > 0.0):
            raise ValueError(f"origin tolerance must be finite and > 0, got {tolerance!r}")
        self.tolerance = float(tolerance)
        self.newest: tuple[float, float] | None = None      # the navigator's newest origin (as sent)
        self.usable = False                                 # ... and whether it is an origin
        self.distance = math.nan                            # [m] from the mission's (usable ones)

    def observe(self, latitude: float, longitude: float) -> None:
        """The origin of a navigation message (``NavSts.origin``) as it arrives."""
        if self.mission is None:
            return
        try:
            lat, lon = float(latitude), float(longitude)
        except (TypeError, ValueError):
            lat = lon = math.nan
        if self.newest == (lat, lon):
            return                                          # the common case: no new origin
        self.newest = (lat, lon)
        self.usable = geodesy.origin_known(lat, lon)
        self.distance = origin_distance(self.mission, (lat, lon)) if self.usable else math.nan

    def problem(self) -> str:
        """Why the mission may not be flown against this navigator now ("" when it may)."""
        if self.mission is None:
            return ""
        m = f"({self.mission[0]:.7f}, {self.mission[1]:.7f})"
        if self.newest is None:
            return (f"no navigation with a usable NavSts.origin yet: the mission is in latitude/longitude, "
                    f"converted about {m}, and is flown only about the navigator's own origin")
        lat, lon = self.newest
        if not self.usable:
            return (f"the navigator's NavSts.origin ({lat!r}, {lon!r}) is not a usable origin (0, 0 marks invalid "
                    f"navigation): the mission in latitude/longitude, converted about {m}, cannot be placed")
        if self.distance > self.tolerance:
            return (f"the navigator's NavSts.origin ({lat:.7f}, {lon:.7f}) is {self.distance:.1f} m from the origin "
                    f"the mission was converted about {m}, more than cola2.origin_tolerance = {self.tolerance:g} m: "
                    f"every waypoint would be off by that much; read the mission about the navigator's origin")
        return ""

    def running_problem(self) -> str:
        """The problem that pauses a *running* mission: the newest navigator origin unusable or
        too far from the mission's ("" otherwise, and before any navigation message)."""
        return "" if self.newest is None else self.problem()

    def status(self) -> dict[str, str]:
        """For ``/diagnostics``."""
        if self.mission is None:
            return {"mission_origin": "(NED mission)"}
        nav = "none yet" if self.newest is None else f"{self.newest[0]:.7f}, {self.newest[1]:.7f}"
        return {"mission_origin": f"{self.mission[0]:.7f}, {self.mission[1]:.7f}", "navigator_origin": nav,
                "origin_offset_m": f"{self.distance:.2f}" if math.isfinite(self.distance) else "n/a"}
