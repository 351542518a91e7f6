"""Coverage path of a rectangle (article Section 3.3, Figure 7, Algorithm 1).

The rectangle is given by corner 1 (N1, E1), corner 2 (N2, E2) and a signed width W; the
perception sensor covers a disc of radius R_AUV around the vehicle. From the corners come the
length and rotation of the area::

    L_area = hypot(N2 - N1, E2 - E1)
    alpha_area = atan2(E2 - E1, N2 - N1)        (same convention as chi_p, Eq. 14)

NED convention (yaw positive clockwise seen from above): a vehicle heading alpha has its
right-hand side along alpha + 90 deg, the unit vector (N, E) = (-sin alpha, cos alpha); its
left-hand side is (sin alpha, -cos alpha). W > 0 puts the area on the right of corner 1 ->
corner 2, W < 0 on the left (the article's harbour trial, W = -20 m). The cross-track error of
Eq. 16 is positive on the right, so the area's centroid has the sign of W in Eq. 16 with respect
to the leg corner 1 -> corner 2.

Lanes run parallel to the rectangle's major axis (along corner 1 -> corner 2 when
L_area >= |W|, else along the width direction). With a minor dimension ``m`` the path uses the
fewest lanes that cover: ``n = ceil(m / (2 R))``, at offsets ``(i + 1/2) m / n`` from the edge
through corner 1, spacing ``m / n <= 2 R``. Each lane spans the whole major length, so

* a point between two lanes is at most ``m / (2 n) <= R`` from the nearer lane;
* a point on the outer edges (and the four corners) is at most ``m / (2 n) <= R`` from the
  outer lane, measured perpendicular to the lane, because the lane reaches the end edges;
* the transit legs between lanes lie on the rectangle's end edges, inside the area.

So every point of the rectangle lies within R_AUV of the path. Fewer lanes cannot do: with
``n >= 2``, ``m > 2R(n - 1)`` and the major dimension ``>= m > 2R``, so the cross-section of
the area half-way along the major axis (which the end transit legs do not reach) would need
``n - 1`` strips of width ``2R`` to cover a length ``m > 2R(n - 1)``.

The path is boustrophedon: lane 0 starts at the corner-1 end of the major axis, lanes
alternate direction. Every waypoint carries the mission depth.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from .. import params
from ..params import ParameterError
from ..params.limits import check_coverage

__all__ = [
    "CoveragePath",
    "coverage_path",
    "mission_waypoints",
    "mission_tolerances",
]

# Relative slack when counting lanes, so that m / (2R) == 2 exactly (up to rounding) gives 2
# lanes, not 3. The covering distance then exceeds R by at most ~1e-12 R.
_LANE_SLACK = 1e-12
_MIN_LENGTH = 1e-6


@dataclass(frozen=True)
class CoveragePath:
    """A laid coverage path.

    ``waypoints``: (N, E, D) per waypoint, two per lane (lane start, lane end), in flying order.
    ``length``: L_area [m]; ``angle``: alpha_area [rad] = atan2(E2 - E1, N2 - N1);
    ``lanes``: number of lanes; ``spacing``: distance between neighbouring lanes [m] (the
    minor dimension when there is a single lane).
    """

    waypoints: tuple[tuple[float, float, float], ...]
    length: float
    angle: float
    lanes: int
    spacing: float

    @property
    def path_length(self) -> float:
        """Horizontal length of the polyline through the waypoints [m]."""
        return sum(math.dist(a[:2], b[:2]) for a, b in zip(self.waypoints, self.waypoints[1:]))


def _finite(name: str, value: float) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ParameterError(name, f"must be finite, got {x!r}")
    return x


def _pair(name: str, value: Sequence[float]) -> tuple[float, float]:
    if isinstance(value, str) or not isinstance(value, Sequence) or len(value) != 2:
        raise ParameterError(name, f"must be two numbers (N, E), got {value!r}")
    return (_finite(f"{name}[0]", value[0]), _finite(f"{name}[1]", value[1]))


def coverage_path(spec: params.CoverageSpec, *, prefix: str = "coverage.") -> CoveragePath:
    """Lay the back-and-forth coverage path of ``spec`` (Section 3.3; see the module text).

    ``prefix`` is prepended to the field name in a :class:`ParameterError`
    (``"coverage.width"``; a mission file's rectangle uses ``"mission.coverage."``).
    """
    n1, e1 = _pair(f"{prefix}corner1", spec.corner1)
    n2, e2 = _pair(f"{prefix}corner2", spec.corner2)
    width = _finite(f"{prefix}width", spec.width)
    radius = _finite(f"{prefix}radius", spec.radius)
    depth = _finite(f"{prefix}depth", spec.depth)
    length = math.hypot(n2 - n1, e2 - e1)
    if not math.isfinite(length) or length < _MIN_LENGTH:
        raise ParameterError(f"{prefix}corner2", f"must differ from corner1 (area length {length!r} m)")
    if abs(width) < _MIN_LENGTH:
        raise ParameterError(f"{prefix}width", "must be non-zero (sign: negative = area on the left)")
    if radius <= 0.0:
        raise ParameterError(f"{prefix}radius", f"must be > 0, got {radius!r}")
    if depth < 0.0:
        raise ParameterError(f"{prefix}depth", f"must be >= 0 (positive down), got {depth!r}")

    # lanes and path length counted against config/limits.yaml before a waypoint is laid
    check_coverage(prefix, (n1, e1), (n2, e2), width, radius, depth, _LANE_SLACK)
    alpha = math.atan2(e2 - e1, n2 - n1)
    along = ((n2 - n1) / length, (e2 - e1) / length)           # unit corner1 -> corner2
    side = 1.0 if width > 0.0 else -1.0                          # +1: right, -1: left
    across = (-side * along[1], side * along[0])                 # right = (-sin a, cos a)
    w_abs = abs(width)

    if length >= w_abs:
        major_vec, major, minor_vec, minor = along, length, across, w_abs
    else:
        major_vec, major, minor_vec, minor = across, w_abs, along, length

    lanes = max(1, math.ceil(minor / (2.0 * radius) * (1.0 - _LANE_SLACK)))
    spacing = minor / lanes

    wps: list[tuple[float, float, float]] = []
    for i in range(lanes):
        off = (i + 0.5) * spacing
        base_n = n1 + off * minor_vec[0]
        base_e = e1 + off * minor_vec[1]
        ends = [(base_n, base_e), (base_n + major * major_vec[0], base_e + major * major_vec[1])]
        if i % 2 == 1:
            ends.reverse()
        wps.extend((pn, pe, depth) for pn, pe in ends)
    return CoveragePath(tuple(wps), length, alpha, lanes, spacing)


def coverage_rectangle(spec: params.CoverageSpec) -> list[tuple[float, float]]:
    """The four (N, E) corners of the coverage rectangle (Section 3.3, Fig. 7): corner 1,
    corner 2 and the two at signed width W (W < 0: on the left of corner 1 -> corner 2).

    >>> coverage_rectangle(params.CoverageSpec((0.0, 0.0), (10.0, 0.0), -4.0, 1.0))
    [(0.0, 0.0), (10.0, 0.0), (10.0, -4.0), (0.0, -4.0)]
    """
    (n1, e1), (n2, e2) = spec.corner1, spec.corner2
    length = math.hypot(n2 - n1, e2 - e1)
    if not length > 0.0:
        raise ParameterError("coverage.corner2", "must differ from corner1")
    rn, re = -(e2 - e1) / length * spec.width, (n2 - n1) / length * spec.width   # W along the right normal
    return [(n1, e1), (n2, e2), (n2 + rn, e2 + re), (n1 + rn, e1 + re)]


def mission_waypoints(spec: params.MissionSpec) -> list[tuple[float, float, float]]:
    """Waypoints of a mission: the coverage path of its rectangle, or its explicit list."""
    if spec.coverage is not None:
        return list(coverage_path(spec.coverage, prefix="mission.coverage.").waypoints)
    if not spec.waypoints:
        raise ParameterError("mission", "has neither a coverage rectangle nor waypoints")
    return [tuple(float(v) for v in w) for w in spec.waypoints]  # type: ignore[misc]


def mission_tolerances(spec: params.MissionSpec) -> tuple[list[float], list[float]]:
    """(acceptance radii [m], yaw tolerances [rad]), one of each per waypoint (Eq. 17, Sec. 4.2).

    Per-waypoint values from the mission file where given, else the mission-wide values.
    """
    n = len(mission_waypoints(spec))
    radii = list(spec.acceptance_radii) if spec.acceptance_radii else [spec.acceptance_radius] * n
    tols_deg = list(spec.yaw_tolerances_deg) if spec.yaw_tolerances_deg else [spec.yaw_tolerance_deg] * n
    if len(radii) != n:
        raise ParameterError("mission.acceptance_radius", f"{len(radii)} values for {n} waypoints")
    if len(tols_deg) != n:
        raise ParameterError("mission.yaw_tolerance_deg", f"{len(tols_deg)} values for {n} waypoints")
    for i, r in enumerate(radii):
        if not (math.isfinite(r) and r > 0.0):
            raise ParameterError(f"mission.acceptance_radius[{i}]", f"must be finite and > 0, got {r!r}")
    for i, t in enumerate(tols_deg):
        if not (math.isfinite(t) and 0.0 < t <= 180.0):
            raise ParameterError(f"mission.yaw_tolerance_deg[{i}]", f"must be in (0, 180], got {t!r}")
    return [float(r) for r in radii], [math.radians(t) for t in tols_deg]

