"""Bounds on every size a user types (issue 22), from ``config/limits.yaml``.

A mission, a scenario, a campaign or a command-line option beyond them is a
:class:`~g500_onshore.params.ParameterError` naming the value and the bound, raised before
anything is allocated for it (a coverage path's lanes and length are counted before a
waypoint is laid; a campaign's runs before its grid is expanded). The README ("Limits")
states them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import lru_cache
from typing import Any, Mapping

from .core import CONFIG_DIR, ParameterError, check_keys, integer, load_yaml, mapping, number

__all__ = ["Limits", "load_limits", "parse_limits", "LIMITS_FILE", "check_point", "check_waypoint_count",
           "check_path_length", "check_coverage", "coverage_lanes", "within"]

LIMITS_FILE = "limits.yaml"


@dataclass(frozen=True)
class Limits:
    """The bounds (their values, meaning and units: ``config/limits.yaml``, the one place)."""

    max_waypoints: int
    max_lanes: int
    max_length: float
    max_extent: float
    max_depth: float
    max_surge_velocity: float
    max_time: float
    max_current_speed: float
    max_thruster_time_constant: float
    max_runs: int
    max_seeds: int
    max_workers: int
    max_time_factor: float
    max_wait: float
    max_refreshes: int

    def where(self, name: str) -> str:
        """``config/limits.yaml section.key`` of a bound, for the error line."""
        return f"config/{LIMITS_FILE} {_SECTION[name]}.{name}"


_SECTIONS: dict[str, tuple[str, ...]] = {
    "mission": ("max_waypoints", "max_lanes", "max_length", "max_extent", "max_depth", "max_surge_velocity"),
    "simulation": ("max_time", "max_current_speed", "max_thruster_time_constant"),
    "campaign": ("max_runs", "max_seeds", "max_workers"),
    "commands": ("max_time_factor", "max_wait", "max_refreshes"),
}
_SECTION = {k: s for s, ks in _SECTIONS.items() for k in ks}
_INTS = {f.name for f in fields(Limits) if f.type in ("int", int)}


def parse_limits(data: Mapping[str, Any]) -> Limits:
    """Check a limits mapping (the shape of ``config/limits.yaml``)."""
    data = mapping("limits", data)
    check_keys("limits", data, _SECTIONS)
    values: dict[str, Any] = {}
    for section, keys in _SECTIONS.items():
        m = mapping(f"limits.{section}", data.get(section))
        check_keys(f"limits.{section}", m, keys)
        for k in keys:
            name = f"limits.{section}.{k}"
            if k not in m:
                raise ParameterError(name, "missing")
            values[k] = (integer(name, m[k], lo=1, what="a whole number >= 1") if k in _INTS
                         else number(name, m[k], positive=True))
    return Limits(**values)


@lru_cache(maxsize=None)
def load_limits() -> Limits:
    """``config/limits.yaml``, read once per process."""
    return parse_limits(load_yaml(CONFIG_DIR / LIMITS_FILE, "limits"))


def _bound(name: str, value: float, limit: float, what: str, bound: str, unit: str = "") -> None:
    if value > limit:
        raise ParameterError(name, f"{what} {value:.6g}{unit} is beyond the limit {limit:g}{unit} "
                                   f"({load_limits().where(bound)})")


def check_point(name: str, north: float, east: float, depth: float | None = None) -> None:
    """A corner or waypoint within ``max_extent`` of the origin (and ``max_depth`` deep)."""
    lim = load_limits()
    _bound(name, max(abs(north), abs(east)), lim.max_extent, "|N|, |E| =", "max_extent", " m")
    if depth is not None:
        _bound(name, depth, lim.max_depth, "depth", "max_depth", " m")


def check_waypoint_count(name: str, n: int) -> None:
    """At most ``max_waypoints`` waypoints (checked on the list's length, before reading it)."""
    _bound(name, n, load_limits().max_waypoints, "the number of waypoints", "max_waypoints")


def check_path_length(name: str, length: float) -> None:
    """A path at most ``max_length`` long."""
    _bound(name, length, load_limits().max_length, "the path length", "max_length", " m")


def coverage_lanes(minor: float, radius: float, slack: float = 0.0) -> float:
    """The (real) number of lanes ``minor / (2 R)`` before rounding up (Section 3.3)."""
    return minor / (2.0 * radius) * (1.0 - slack)


def check_coverage(prefix: str, corner1: tuple[float, float], corner2: tuple[float, float], width: float,
                   radius: float, depth: float, slack: float = 0.0) -> None:
    """A coverage rectangle within the limits: corners and their width offset within
    ``max_extent``, depth, the number of lanes ``ceil(minor / (2 R))`` (``max_lanes``) and the
    path's length (``max_length``), all counted before a waypoint is laid."""
    lim = load_limits()
    check_point(f"{prefix}corner1", *corner1)
    check_point(f"{prefix}corner2", *corner2)
    _bound(f"{prefix}width", abs(width), lim.max_extent, "|width|", "max_extent", " m")
    _bound(f"{prefix}depth", depth, lim.max_depth, "depth", "max_depth", " m")
    length = math.hypot(corner2[0] - corner1[0], corner2[1] - corner1[1])
    major, minor = max(length, abs(width)), min(length, abs(width))
    lanes = coverage_lanes(minor, radius, slack)
    if not lanes <= lim.max_lanes:
        raise ParameterError(f"{prefix}radius", f"the area needs {lanes:.6g} lanes ({minor:.6g} m / 2 R_AUV); "
                                                f"beyond the limit {lim.max_lanes} ({lim.where('max_lanes')})")
    n = max(1, math.ceil(lanes))
    check_path_length(f"{prefix}width" if abs(width) >= length else f"{prefix}corner2",
                      n * major + (n - 1) * minor / n)


def within(name: str, value: float, bound: str, unit: str = "") -> float:
    """``value`` if it is at most the bound named ``bound`` (``"max_time"``), else a
    ParameterError naming ``name``, the value and where the bound is set."""
    lim = load_limits()
    top = getattr(lim, bound)
    if value > top:
        raise ParameterError(name, f"{value:g}{unit} is beyond the limit {top:g}{unit} ({lim.where(bound)})")
    return value
