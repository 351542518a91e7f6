"""``g500 coverage``: the coverage path of a rectangle (Section 3.3), as a table or JSON."""
from __future__ import annotations

import argparse
import math
from typing import Any

from ..params import ParameterError
from .common import emit_json, finite_float, parse_pair

#: Parameter names of :func:`~g500_onshore.gnc.coverage.coverage_path` -> this command's options.
_PREFIX = "coverage."


def register(subparsers: Any) -> argparse.ArgumentParser:
    c = subparsers.add_parser("coverage", help="lay the coverage path of a rectangle (Section 3.3)",
                              description="Waypoints of the back-and-forth coverage path of a rectangle.")
    c.add_argument("--corner1", type=parse_pair, required=True, metavar="N,E", help="corner 1 (N1,E1) [m]")
    c.add_argument("--corner2", type=parse_pair, required=True, metavar="N,E", help="corner 2 (N2,E2) [m]")
    c.add_argument("--width", type=finite_float, required=True, metavar="W",
                   help="signed width [m]; negative: area on the left of corner1->corner2")
    c.add_argument("--radius", type=finite_float, required=True, metavar="R", help="coverage radius R_AUV [m]")
    c.add_argument("--depth", type=finite_float, default=0.0, metavar="D", help="waypoint depth [m] (default 0)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.set_defaults(run=run)
    return c


def option_error(exc: ParameterError) -> ParameterError:
    """The same error naming this command's option: ``coverage.width`` -> ``--width``."""
    if not exc.name.startswith(_PREFIX):
        return exc
    head = f"parameter '{exc.name}': "
    text = str(exc)
    detail = text[len(head):] if text.startswith(head) else text
    return ParameterError("--" + exc.name[len(_PREFIX):], detail)


def run(args: argparse.Namespace) -> int:
    """Print the coverage path (JSON with ``--json``, else a table)."""
    from .. import params
    from ..gnc.coverage import coverage_path

    spec = params.CoverageSpec(tuple(args.corner1), tuple(args.corner2), args.width, args.radius,
                               args.depth)
    try:
        path = coverage_path(spec)
    except ParameterError as exc:
        raise option_error(exc) from None
    if getattr(args, "json", False):
        emit_json({
            "waypoints": [list(w) for w in path.waypoints],
            "length": path.length,
            "angle": path.angle,
            "lanes": path.lanes,
            "spacing": path.spacing,
            "path_length": path.path_length,
        })
        return 0
    print(f"coverage area: L_area {path.length:.3f} m, alpha_area {math.degrees(path.angle):.3f} deg "
          f"({path.angle:.6f} rad), width {spec.width:g} m ({'left' if spec.width < 0 else 'right'})")
    print(f"{path.lanes} lane(s), spacing {path.spacing:.3f} m, R_AUV {spec.radius:g} m, "
          f"path length {path.path_length:.3f} m")
    print(f"{'#':>3} {'N [m]':>12} {'E [m]':>12} {'D [m]':>8}")
    for i, (n, e, d) in enumerate(path.waypoints):
        print(f"{i:>3} {n:>12.3f} {e:>12.3f} {d:>8.3f}")
    return 0
