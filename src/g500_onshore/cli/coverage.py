"""``g500 coverage``: the coverage path of a rectangle (Section 3.3), as a table or JSON, and as
the files engineers use: a COLA2 mission (``--cola2-mission``), GeoJSON (``--geojson``), KML
(``--kml``). Corners are given in NED (``--corner1 N,E``) or in latitude/longitude
(``--corner1-latlon LAT,LON``); lat/lon are about ``--origin LAT,LON``, the navigator's
``NavSts.origin`` (:mod:`g500_onshore.geodesy`)."""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from ..params import ParameterError
from .common import CommandError, emit_json, finite_float, given_origin, number_option, parse_pair

#: Parameter names of :func:`~g500_onshore.gnc.coverage.coverage_path` -> this command's options.
_PREFIX = "coverage."


def register(subparsers: Any) -> argparse.ArgumentParser:
    c = subparsers.add_parser(
        "coverage", help="lay the coverage path of a rectangle (Section 3.3)",
        description="Waypoints of the back-and-forth coverage path of a rectangle; optionally written as a "
                    "COLA2 mission, GeoJSON or KML (latitude/longitude about --origin, the navigator's "
                    "NavSts.origin: WGS-84 local tangent plane, as COLA2).",
        epilog="Corners: --corner1/--corner2 in NED metres, or --corner1-latlon/--corner2-latlon in degrees "
               "(then --origin defaults to corner 1 and the table is in NED about it). Files written are "
               "named on stderr; --json stays one object on stdout. A COLA2 mission (.xml) is read back wherever a mission file is "
               "accepted, about the file's <ned_origin> (or G500_ORIGIN=LAT,LON).")
    c.add_argument("--corner1", type=parse_pair, metavar="N,E", help="corner 1 (N1,E1) [m]")
    c.add_argument("--corner2", type=parse_pair, metavar="N,E", help="corner 2 (N2,E2) [m]")
    c.add_argument("--corner1-latlon", type=parse_pair, metavar="LAT,LON", help="corner 1 in latitude,longitude [deg]")
    c.add_argument("--corner2-latlon", type=parse_pair, metavar="LAT,LON", help="corner 2 in latitude,longitude [deg]")
    c.add_argument("--origin", type=parse_pair, metavar="LAT,LON",
                   help="NED origin [deg]: the vehicle navigator's NavSts.origin (needed for lat/lon outputs of NED corners)")
    c.add_argument("--width", type=finite_float, required=True, metavar="W",
                   help="signed width [m]; negative: area on the left of corner1->corner2")
    c.add_argument("--radius", type=finite_float, required=True, metavar="R", help="coverage radius R_AUV [m]")
    c.add_argument("--depth", type=finite_float, default=0.0, metavar="D", help="waypoint depth [m] (default 0)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    f = c.add_argument_group("files")
    f.add_argument("--cola2-mission", metavar="OUT.xml", help="write the path as a COLA2 mission (format 2.0)")
    f.add_argument("--mission-kind", choices=("goto", "section"), default="section",
                   help="COLA2 steps: one goto per waypoint, or a goto to the first then one section per leg "
                        "(default: section, what the bridge flies)")
    f.add_argument("--tolerance-xy", type=number_option("a tolerance", lo=0.0, lo_open=True, limit="max_extent", unit="m"),
                   default=None, metavar="R",
                   help="COLA2 tolerance_xy per step [m] (default: the mission files' acceptance radius, 1 m)")
    f.add_argument("--surge-velocity", type=number_option("a speed", lo=0.0, lo_open=True, limit="max_surge_velocity",
                                                          unit="m/s"),
                   default=None, metavar="U",
                   help="COLA2 surge_velocity [m/s] (default: controller.yaml modes.pathframe.cruise_speed)")
    f.add_argument("--geojson", metavar="OUT", help="write the area and the path as GeoJSON (lon/lat, RFC 7946)")
    f.add_argument("--kml", metavar="OUT", help="write the area and the path as KML 2.2")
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


def corners_ne(args: argparse.Namespace) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float] | None]:
    """(corner 1, corner 2) in NED and the origin, from either form of the corner options."""
    from ..geodesy import MAX_DISTANCE, check_origin, latlon_to_ned

    ned = [getattr(args, "corner1", None), getattr(args, "corner2", None)]
    geo = [getattr(args, "corner1_latlon", None), getattr(args, "corner2_latlon", None)]
    origin = given_origin(args)
    if all(v is not None for v in ned) and all(v is None for v in geo):
        return tuple(ned[0]), tuple(ned[1]), origin  # type: ignore[return-value]
    if all(v is not None for v in geo) and all(v is None for v in ned):
        for name, v in zip(("--corner1-latlon", "--corner2-latlon"), geo):
            if not (-90.0 <= v[0] <= 90.0 and -180.0 <= v[1] <= 180.0):
                raise CommandError(f"{name}: latitude within +-90 and longitude within +-180 deg, got {v[0]},{v[1]}")
        if origin is None:
            try:
                origin = check_origin(tuple(geo[0]))
            except ValueError as exc:
                raise CommandError(f"--corner1-latlon as the origin: {exc}") from None
            print(f"g500 coverage: NED origin = corner 1 ({origin[0]:.7f}, {origin[1]:.7f}); give --origin "
                  "for the navigator's", file=sys.stderr)
        c = [latlon_to_ned(v[0], v[1], origin) for v in geo]
        for name, (n, e) in zip(("--corner1-latlon", "--corner2-latlon"), c):
            if max(abs(n), abs(e)) > MAX_DISTANCE:
                raise CommandError(f"{name}: {math.hypot(n, e) / 1000:.0f} km from the origin; positions farther than "
                                   f"{MAX_DISTANCE / 1000:g} km in N or E are beyond the bridge's navigation gates")
        return (float(c[0][0]), float(c[0][1])), (float(c[1][0]), float(c[1][1])), origin
    raise CommandError("give the corners as --corner1 N,E --corner2 N,E or as --corner1-latlon LAT,LON "
                       "--corner2-latlon LAT,LON (one form, both corners)")


def _write(path: str, text: str, what: str) -> None:
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise CommandError(f"cannot write {what} {path}: {exc.strerror or exc}") from None
    print(f"{what}: {path}", file=sys.stderr)


def write_files(args: argparse.Namespace, spec: Any, path: Any, origin: tuple[float, float] | None) -> None:
    """The files asked for (COLA2 mission, GeoJSON, KML), all in lat/lon about ``origin``."""
    wanted = [o for o in ("cola2_mission", "geojson", "kml") if getattr(args, o, None)]
    if not wanted:
        return
    if origin is None:
        raise CommandError(f"--{wanted[0].replace('_', '-')} writes latitude/longitude: give --origin LAT,LON "
                           "(the navigator's NavSts.origin)")
    from ..gnc.coverage import coverage_rectangle
    from ..trials.charts import coverage_geojson, coverage_kml

    if getattr(args, "cola2_mission", None):
        from ..params import load_controller
        from ..params.cola2_mission import write_cola2_mission

        tol = args.tolerance_xy if args.tolerance_xy is not None else 1.0
        speed = args.surge_velocity if args.surge_velocity is not None else load_controller().pathframe.cruise_speed
        for name, v in (("--tolerance-xy", tol), ("--surge-velocity", speed)):
            if not v > 0.0:
                raise CommandError(f"{name}: must be > 0, got {v:g}")
        _write(args.cola2_mission, write_cola2_mission(path.waypoints, origin, kind=args.mission_kind,
                                                       tolerance_xy=tol, surge_velocity=speed), "COLA2 mission")
    rect = coverage_rectangle(spec)
    if getattr(args, "geojson", None):
        _write(args.geojson, coverage_geojson(rect, path.waypoints, origin, width=spec.width, radius=spec.radius),
               "GeoJSON")
    if getattr(args, "kml", None):
        _write(args.kml, coverage_kml(rect, path.waypoints, origin, width=spec.width, radius=spec.radius), "KML")


def run(args: argparse.Namespace) -> int:
    """Print the coverage path (JSON with ``--json``, else a table); write the files asked for."""
    from .. import params
    from ..gnc.coverage import coverage_path

    c1, c2, origin = corners_ne(args)
    spec = params.CoverageSpec(c1, c2, args.width, args.radius, args.depth)
    try:
        path = coverage_path(spec)
    except ParameterError as exc:
        raise option_error(exc) from None
    write_files(args, spec, path, origin)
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
    if origin is None:
        print(f"{'#':>3} {'N [m]':>12} {'E [m]':>12} {'D [m]':>8}")
        for i, (n, e, d) in enumerate(path.waypoints):
            print(f"{i:>3} {n:>12.3f} {e:>12.3f} {d:>8.3f}")
        return 0
    from ..geodesy import ned_to_latlon

    print(f"NED origin {origin[0]:.7f}, {origin[1]:.7f}")
    print(f"{'#':>3} {'N [m]':>12} {'E [m]':>12} {'D [m]':>8} {'latitude':>14} {'longitude':>14}")
    for i, (n, e, d) in enumerate(path.waypoints):
        lat, lon = ned_to_latlon(n, e, origin)
        print(f"{i:>3} {n:>12.3f} {e:>12.3f} {d:>8.3f} {lat:>14.8f} {lon:>14.8f}")
    return 0
