"""Missions (Section 3.3, SPEC section 7): a coverage rectangle or explicit waypoints.

A mission file gives ``coverage: {corner1, corner2, width, radius, depth}`` or
``waypoints: [[N, E, D], ...]``, optionally ``acceptance_radius`` [m] and ``yaw_tolerance_deg``
(1.0 each when absent: the mission-file format's own defaults, SPEC section 7).

A file whose name ends in ``.xml`` is a COLA2 mission (format 2.0, SPEC section 12), read by
:mod:`.cola2_mission` into waypoints about the NED origin (:func:`load_mission`'s ``origin``).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

from .core import CONFIG_DIR, ParameterError, check_keys, load_yaml, mapping, number, vector
from .limits import check_coverage, check_path_length, check_point, check_waypoint_count

__all__ = ["CoverageSpec", "MissionSpec", "parse_mission", "mission_to_mapping", "load_mission"]


@dataclass(frozen=True)
class CoverageSpec:
    """A coverage rectangle (Section 3.3): corners 1 and 2, signed width W, radius R_AUV."""

    corner1: tuple[float, float]
    corner2: tuple[float, float]
    width: float
    radius: float
    depth: float = 0.0


@dataclass(frozen=True)
class MissionSpec:
    """A mission as written in a YAML file: a coverage rectangle or explicit waypoints.

    Waypoints of a coverage mission are laid by :func:`g500_onshore.gnc.coverage.mission_waypoints`.
    ``acceptance_radii`` / ``yaw_tolerances_deg`` hold per-waypoint values where the file
    gives them (else ``None``). ``origin`` says where the mission came from (a file path,
    "rosparam ~mission", a bag's mission topic). A mission read from latitude/longitude (a
    COLA2 mission) keeps the NED origin it was converted about in ``latlon_origin`` (lat, lon)
    [deg] and what it could not fly as written in ``notes``.
    """

    coverage: CoverageSpec | None
    waypoints: tuple[tuple[float, float, float], ...] | None
    acceptance_radius: float = 1.0
    yaw_tolerance_deg: float = 1.0
    acceptance_radii: tuple[float, ...] | None = None
    yaw_tolerances_deg: tuple[float, ...] | None = None
    origin: str = ""
    latlon_origin: tuple[float, float] | None = None
    notes: tuple[str, ...] = ()


def parse_mission(data: Mapping[str, Any], origin: str = "") -> MissionSpec:
    """Check a mission mapping (see SPEC section 7) and return a :class:`MissionSpec`."""
    data = mapping("mission", data)
    check_keys("mission", data, ("coverage", "waypoints", "acceptance_radius", "yaw_tolerance_deg"))
    has_cov, has_wp = "coverage" in data, "waypoints" in data
    if has_cov == has_wp:
        raise ParameterError("mission", "give exactly one of 'coverage' or 'waypoints'")
    acc = number("mission.acceptance_radius", data.get("acceptance_radius", 1.0), positive=True)
    tol = number("mission.yaw_tolerance_deg", data.get("yaw_tolerance_deg", 1.0), positive=True, hi=180.0)
    accs = tols = None
    if has_wp:
        raw = data["waypoints"]
        if isinstance(raw, str) or not isinstance(raw, Sequence) or len(raw) < 2:
            raise ParameterError("mission.waypoints", "must be a list of at least 2 [N, E, D] points")
        check_waypoint_count("mission.waypoints", len(raw))
        wps = []
        accs_l: list[float] = []
        tols_l: list[float] = []
        for i, w in enumerate(raw):
            name = f"mission.waypoints[{i}]"
            if isinstance(w, Mapping):
                pos = vector(f"{name}.position", w.get("position"), 3)
                accs_l.append(number(f"{name}.acceptance_radius", w.get("acceptance_radius", acc), positive=True))
                tols_l.append(number(f"{name}.yaw_tolerance_deg", w.get("yaw_tolerance_deg", tol),
                                      positive=True, hi=180.0))
            else:
                pos = vector(name, w, 3)
                accs_l.append(acc)
                tols_l.append(tol)
            if pos[2] < 0.0:
                raise ParameterError(f"{name}[2]", f"depth must be >= 0 (positive down), got {pos[2]}")
            check_point(name, *pos)
            wps.append(pos)
        for i in range(1, len(wps)):
            if math.dist(wps[i][:2], wps[i - 1][:2]) < 1e-6:
                raise ParameterError(f"mission.waypoints[{i}]", "repeats the previous waypoint's (N, E)")
        check_path_length("mission.waypoints", sum(math.dist(a[:2], b[:2]) for a, b in zip(wps, wps[1:])))
        accs, tols = tuple(accs_l), tuple(tols_l)
        return MissionSpec(None, tuple(wps), acc, tol, accs, tols, origin)
    c = mapping("mission.coverage", data["coverage"])
    check_keys("mission.coverage", c, ("corner1", "corner2", "width", "radius", "depth"))
    for k in ("corner1", "corner2", "width", "radius"):
        if k not in c:
            raise ParameterError(f"mission.coverage.{k}", "missing")
    c1 = vector("mission.coverage.corner1", c["corner1"], 2)
    c2 = vector("mission.coverage.corner2", c["corner2"], 2)
    if math.dist(c1, c2) < 1e-6:
        raise ParameterError("mission.coverage.corner2", "must differ from corner1 (zero length)")
    width = number("mission.coverage.width", c["width"])
    if abs(width) < 1e-6:
        raise ParameterError("mission.coverage.width", "must be non-zero (sign: negative = area on the left)")
    radius = number("mission.coverage.radius", c["radius"], positive=True)
    depth = number("mission.coverage.depth", c.get("depth", 0.0), nonneg=True)
    check_coverage("mission.coverage.", c1, c2, width, radius, depth)   # lanes, length: config/limits.yaml
    return MissionSpec(CoverageSpec(c1, c2, width, radius, depth), None, acc, tol, None, None, origin)


def mission_to_mapping(spec: MissionSpec) -> dict[str, Any]:
    """The mission as the mapping of a mission file (``parse_mission`` reads it back)."""
    out: dict[str, Any] = {}
    if spec.coverage is not None:
        c = spec.coverage
        out["coverage"] = {"corner1": list(c.corner1), "corner2": list(c.corner2), "width": c.width,
                           "radius": c.radius, "depth": c.depth}
    else:
        wps = []
        for i, w in enumerate(spec.waypoints or ()):
            acc = spec.acceptance_radii[i] if spec.acceptance_radii else spec.acceptance_radius
            tol = spec.yaw_tolerances_deg[i] if spec.yaw_tolerances_deg else spec.yaw_tolerance_deg
            if acc == spec.acceptance_radius and tol == spec.yaw_tolerance_deg:
                wps.append(list(w))
            else:
                wps.append({"position": list(w), "acceptance_radius": acc, "yaw_tolerance_deg": tol})
        out["waypoints"] = wps
    out["acceptance_radius"] = spec.acceptance_radius
    out["yaw_tolerance_deg"] = spec.yaw_tolerance_deg
    return out


def load_mission(path: str | os.PathLike[str] | None = None,
                 origin: Sequence[float] | None = None) -> MissionSpec:
    """Load a mission YAML file (default ``config/mission_harbour.yaml``), or a COLA2 mission
    (``.xml``) about ``origin`` (lat, lon) [deg] (else the file's or ``G500_ORIGIN``; see
    :func:`.cola2_mission.read_cola2_mission`)."""
    p = Path(path) if path is not None else CONFIG_DIR / "mission_harbour.yaml"
    if p.suffix.lower() == ".xml":
        from .cola2_mission import read_cola2_mission

        return read_cola2_mission(p, origin)
    return parse_mission(load_yaml(p, "mission"), str(p))
