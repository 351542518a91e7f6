"""COLA2 missions (mission format 2.0, XML; SPEC section 12) in and out of the bridge's NED frame.

A COLA2 mission is ``<mission>`` with ``<version>2.0</version>`` as its first child, then
``<mission_step>`` elements, each with one ``<maneuver type="goto|section|park">`` and an
optional ``<actions_list>``. Positions are latitude/longitude [deg] and depth [m]; they are
converted with :mod:`g500_onshore.geodesy` (COLA2's own local tangent plane on WGS-84) about
the navigator's origin (``NavSts.origin``).

**Writing** (:func:`write_cola2_mission`, ``g500 coverage --cola2-mission``): every tag COLA2's
parser requires, in depth mode (``heave_mode`` 0); ``kind="goto"`` writes one goto per waypoint,
``kind="section"`` a goto to the first waypoint then one section per leg (initial = the
previous waypoint), which is what the bridge flies (LOS on the leg, Eq. 13-16). Coordinates get
10 decimals (1e-10 deg, 0.01 mm; COLA2's own writer keeps 6, 0.1 m). The NED origin is kept in
a ``<ned_origin>`` element after ``<version>``: COLA2 reads only ``mission_step`` children, so
the file stays a valid COLA2 mission.

**Reading** (:func:`read_cola2_mission`; :func:`~g500_onshore.params.load_mission` of a
``.xml`` file): the waypoints in NED about ``origin`` (else the file's ``<ned_origin>``, else
the ``G500_ORIGIN=LAT,LON`` environment variable; with none of them it stops and says so, with
:class:`OriginNeeded`, on which the bridge node reads the file again about the navigator's
live ``NavSts.origin``; the bridge refuses to fly a mission converted about an origin that is
not the navigator's: ``gnc/origin.py``).
What the bridge cannot fly as asked is mapped or refused, never dropped:

===================== ==================================================================
``heave_mode`` 1 / 2   refused (altitude control): the bridge controls depth only
``park``               refused by default (the bridge has no timed hold in a mission);
                       ``park="waypoint"`` maps it to a waypoint at its position, the
                       hold (``time``, ``final_yaw``) not flown, with a note
``tolerance_xy``       mapped: that waypoint's acceptance radius R_{k+1} (Eq. 17; the
                       bridge's sphere of acceptance includes depth, COLA2's is horizontal)
``surge_velocity``     not flown per waypoint: the bridge's controller has one along-track
                       speed (``controller.yaml``, ``modes.pathframe.cruise_speed``); a
                       note says so (a value <= 0 is refused as malformed)
section ``initial_*``  mapped: a waypoint of its own when it is not the previous waypoint
``actions_list``       not executed by the bridge: a note names each ``action_id``
``final_altitude``,    only meaningful in altitude modes (refused above): read and checked,
``no_altitude_goes_up`` not used
===================== ==================================================================

Notes are kept in ``MissionSpec.notes`` and logged as warnings (``g500_onshore.mission``)
when the file is read. A malformed file raises a :class:`~g500_onshore.params.ParameterError`
``mission`` with one line saying where: ``FILE:LINE: mission_step N <maneuver type=...>,
TAG: what is wrong`` (or expat's own line and column for XML that is not well formed).
"""
from __future__ import annotations

import logging
import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Sequence
from xml.parsers import expat

from .. import geodesy
from .core import ParameterError

__all__ = ["MISSION_KINDS", "OriginNeeded", "write_cola2_mission", "read_cola2_mission", "is_cola2_mission_path"]

#: Step kinds ``write_cola2_mission`` can write.
MISSION_KINDS = ("goto", "section")
_LOG = logging.getLogger("g500_onshore.mission")
#: Larger files are refused before parsing (a mission of 100 000 steps is ~ 60 MB).
MAX_BYTES = 64 * 1024 * 1024
#: Distance [m] below which a section's initial point is the previous waypoint.
_SAME_POINT = 0.01
_GOTO_TAGS = ("final_latitude", "final_longitude", "final_depth", "final_altitude", "heave_mode",
              "surge_velocity", "tolerance_xy", "no_altitude_goes_up")
_SECTION_TAGS = ("initial_latitude", "initial_longitude", "initial_depth") + _GOTO_TAGS
_PARK_TAGS = ("final_latitude", "final_longitude", "final_depth", "final_altitude", "final_yaw", "use_yaw",
              "heave_mode", "surge_velocity", "time", "no_altitude_goes_up")


class OriginNeeded(ParameterError):
    """A COLA2 mission that states no NED origin, read with none given: the bridge node then
    reads it about the navigator's ``NavSts.origin`` (``ros/onshore_node.py``)."""


def is_cola2_mission_path(path: str | os.PathLike[str]) -> bool:
    """Whether a mission file is read as a COLA2 mission (its name ends in ``.xml``)."""
    return Path(path).suffix.lower() == ".xml"


# --------------------------------------------------------------------------- writing

def _sub(parent: ET.Element, tag: str, text: str) -> None:
    ET.SubElement(parent, tag).text = text


def _deg(x: float) -> str:
    return f"{x:.10f}"


def _num(x: float) -> str:
    return repr(round(float(x), 6))


def write_cola2_mission(waypoints: Sequence[Sequence[float]], origin: Sequence[float], *,
                        kind: str = "section", tolerance_xy: float | Sequence[float] = 1.0,
                        surge_velocity: float = 0.6) -> str:
    """The COLA2 mission (format 2.0) of NED ``waypoints`` (N, E, D) about ``origin`` (lat, lon),
    as XML text. ``tolerance_xy``: one value or one per waypoint [m]; ``surge_velocity`` [m/s].

    >>> xml = write_cola2_mission([(0, 0, 4), (40, 20, 4)], (41.7775, 3.0345), kind="goto")
    >>> xml.count("<maneuver type=\\"goto\\">"), "<version>2.0</version>" in xml
    (2, True)
    """
    lat0, lon0 = geodesy.check_origin(origin)
    if kind not in MISSION_KINDS:
        raise ParameterError("mission_kind", f"must be one of {', '.join(MISSION_KINDS)}, got {kind!r}")
    wps = [tuple(float(v) for v in w) for w in waypoints]
    if not wps:
        raise ParameterError("waypoints", "no waypoints to write")
    tols = [float(tolerance_xy)] * len(wps) if isinstance(tolerance_xy, (int, float)) else [float(t) for t in tolerance_xy]
    if len(tols) != len(wps) or not all(math.isfinite(t) and t > 0.0 for t in tols):
        raise ParameterError("tolerance_xy", f"needs one finite value > 0 per waypoint, got {tolerance_xy!r}")
    if not (math.isfinite(surge_velocity) and surge_velocity > 0.0):
        raise ParameterError("surge_velocity", f"must be finite and > 0, got {surge_velocity!r}")
    lats, lons = geodesy.ned_to_latlon([w[0] for w in wps], [w[1] for w in wps], (lat0, lon0))
    root = ET.Element("mission")
    _sub(root, "version", "2.0")
    org = ET.SubElement(root, "ned_origin")
    _sub(org, "latitude", _deg(lat0))
    _sub(org, "longitude", _deg(lon0))
    for i, w in enumerate(wps):
        step = ET.SubElement(root, "mission_step")
        section = kind == "section" and i > 0
        man = ET.SubElement(step, "maneuver", {"type": "section" if section else "goto"})
        if section:
            _sub(man, "initial_latitude", _deg(lats[i - 1]))
            _sub(man, "initial_longitude", _deg(lons[i - 1]))
            _sub(man, "initial_depth", _num(wps[i - 1][2]))
        _sub(man, "final_latitude", _deg(lats[i]))
        _sub(man, "final_longitude", _deg(lons[i]))
        _sub(man, "final_depth", _num(w[2]))
        _sub(man, "final_altitude", "0.0")
        _sub(man, "heave_mode", "0")
        _sub(man, "surge_velocity", _num(surge_velocity))
        _sub(man, "tolerance_xy", _num(tols[i]))
        _sub(man, "no_altitude_goes_up", "true")
    ET.indent(root)
    return '<?xml version="1.0" ?>\n' + ET.tostring(root, encoding="unicode") + "\n"


# --------------------------------------------------------------------------- reading

class _Located:
    """An ElementTree with the line each element starts on (expat's CurrentLineNumber)."""

    def __init__(self, data: bytes, where: str) -> None:
        self.where = where
        self.lines: dict[ET.Element, int] = {}
        builder = ET.TreeBuilder()
        parser = expat.ParserCreate()

        def start(tag: str, attrs: dict[str, str]) -> None:
            self.lines[builder.start(tag, attrs)] = parser.CurrentLineNumber

        def no_dtd(*_: object) -> None:
            raise self.error(parser.CurrentLineNumber, "a DOCTYPE or entity declaration (not allowed in a mission)")

        parser.StartElementHandler = start
        parser.EndElementHandler = builder.end
        parser.CharacterDataHandler = builder.data
        parser.StartDoctypeDeclHandler = no_dtd
        parser.EntityDeclHandler = no_dtd
        try:
            parser.Parse(data, True)
        except expat.ExpatError as exc:
            raise self.error(exc.lineno, f"not well-formed XML ({expat.ErrorString(exc.code)}, column {exc.offset + 1})") from None
        self.root = builder.close()

    def error(self, line: int, what: str) -> ParameterError:
        return ParameterError("mission", f"{self.where}:{line}: {what}")

    def line(self, el: ET.Element) -> int:
        return self.lines.get(el, 0)


def _text(doc: _Located, el: ET.Element, tag: str, ctx: str) -> tuple[str, int]:
    found = el.findall(tag)
    if not found:
        raise doc.error(doc.line(el), f"{ctx}: missing <{tag}>")
    if len(found) > 1:
        raise doc.error(doc.line(found[1]), f"{ctx}: <{tag}> given twice")
    return (found[0].text or "").strip(), doc.line(found[0])


def _float(doc: _Located, el: ET.Element, tag: str, ctx: str, *, lo: float | None = None,
           hi: float | None = None, positive: bool = False) -> float:
    text, line = _text(doc, el, tag, ctx)
    try:
        x = float(text)
    except ValueError:
        raise doc.error(line, f"{ctx}, {tag}: must be a number, got {text!r}") from None
    if not math.isfinite(x):
        raise doc.error(line, f"{ctx}, {tag}: must be finite, got {text!r}")
    if positive and x <= 0.0:
        raise doc.error(line, f"{ctx}, {tag}: must be > 0, got {text}")
    if (lo is not None and x < lo) or (hi is not None and x > hi):
        rng = f"within [{lo:g}, {hi:g}]" if lo is not None and hi is not None else (
            f">= {lo:g}" if lo is not None else f"<= {hi:g}")
        raise doc.error(line, f"{ctx}, {tag}: must be {rng}, got {text}")
    return x


def _bool(doc: _Located, el: ET.Element, tag: str, ctx: str) -> bool:
    text, line = _text(doc, el, tag, ctx)
    if text.lower() not in ("true", "false", "1", "0"):
        raise doc.error(line, f"{ctx}, {tag}: must be true or false, got {text!r}")
    return text.lower() in ("true", "1")


def _origin(doc: _Located, origin: Sequence[float] | None) -> tuple[tuple[float, float], str]:
    if origin is not None:
        try:
            return geodesy.check_origin(origin), "given"
        except ValueError as exc:
            raise ParameterError("origin", str(exc)) from None
    el = doc.root.find("ned_origin")
    if el is not None:
        ctx = "<ned_origin>"
        lat = _float(doc, el, "latitude", ctx, lo=-89.0, hi=89.0)
        lon = _float(doc, el, "longitude", ctx, lo=-180.0, hi=180.0)
        try:
            return geodesy.check_origin((lat, lon)), "the file's <ned_origin>"
        except ValueError as exc:
            raise doc.error(doc.line(el), f"{ctx}: {exc}") from None
    env = os.environ.get("G500_ORIGIN")
    if env:
        try:
            return geodesy.parse_origin(env), "G500_ORIGIN"
        except ValueError as exc:
            raise ParameterError("G500_ORIGIN", str(exc)) from None
    raise OriginNeeded("mission", f"{doc.where}:{doc.line(doc.root)}: a COLA2 mission is in latitude/longitude and "
                       "needs the NED origin (the navigator's NavSts.origin): give --origin LAT,LON, a <ned_origin> "
                       "element or G500_ORIGIN=LAT,LON")


def read_cola2_mission(path: str | os.PathLike[str], origin: Sequence[float] | None = None, *,
                       park: str = "refuse"):  # -> MissionSpec (imported lazily: mission.py imports this module)
    """Read a COLA2 mission file as the bridge's mission (see the module text for what is mapped,
    noted or refused). ``origin``: the NED origin (lat, lon) [deg]; ``park``: ``"refuse"`` or
    ``"waypoint"``."""
    from .mission import MissionSpec, parse_mission

    if park not in ("refuse", "waypoint"):
        raise ParameterError("park", f"must be 'refuse' or 'waypoint', got {park!r}")
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_BYTES:
            raise ParameterError("mission", f"{p}: {size} bytes, more than the {MAX_BYTES} a mission file may have")
        data = p.read_bytes()
    except OSError as exc:
        raise ParameterError("mission", f"cannot read {p}: {exc.strerror or exc}") from None
    doc = _Located(data, str(p))
    root = doc.root
    if root.tag != "mission":
        raise doc.error(doc.line(root), f"the root element must be <mission>, got <{root.tag}>")
    first = next(iter(root), None)
    if first is None or first.tag != "version" or (first.text or "").strip() != "2.0":
        raise doc.error(doc.line(first) if first is not None else doc.line(root),
                        "the first element of <mission> must be <version>2.0</version> (COLA2 mission format 2.0)")
    (lat0, lon0), origin_source = _origin(doc, origin)
    steps = root.findall("mission_step")
    if not steps:
        raise doc.error(doc.line(root), "no <mission_step>")
    points: list[tuple[float, float, float, float, int]] = []   # lat, lon, depth, tolerance, line
    speeds: set[float] = set()
    notes: list[str] = [f"NED origin {lat0:.7f}, {lon0:.7f} ({origin_source}): it must be the navigator's NavSts.origin"]
    for i, step in enumerate(steps, start=1):
        mans = step.findall("maneuver")
        if len(mans) != 1:
            raise doc.error(doc.line(step), f"mission_step {i}: needs exactly one <maneuver>, has {len(mans)}")
        man = mans[0]
        kind = man.get("type", "")
        ctx = f"mission_step {i} <maneuver type={kind!r}>"
        if kind not in ("goto", "section", "park"):
            raise doc.error(doc.line(man), f"mission_step {i}: maneuver type must be goto, section or park, got {kind!r}")
        tags = {"goto": _GOTO_TAGS, "section": _SECTION_TAGS, "park": _PARK_TAGS}[kind]
        for tag in tags:
            _text(doc, man, tag, ctx)           # every tag COLA2 requires is there (and once)
        hm_text, hm_line = _text(doc, man, "heave_mode", ctx)
        if hm_text not in ("0", "1", "2"):
            raise doc.error(hm_line, f"{ctx}, heave_mode: must be 0 (depth), 1 (altitude) or 2 (both), got {hm_text!r}")
        if hm_text != "0":
            raise doc.error(hm_line, f"{ctx}, heave_mode {hm_text} ({'altitude' if hm_text == '1' else 'depth and altitude'}): "
                            "refused, the bridge controls depth only (use heave_mode 0)")
        _float(doc, man, "final_altitude", ctx)
        _bool(doc, man, "no_altitude_goes_up", ctx)
        speeds.add(_float(doc, man, "surge_velocity", ctx, positive=True))
        if kind == "park":
            if park == "refuse":
                raise doc.error(doc.line(man), f"{ctx}: refused, the bridge has no timed hold (park) in a mission; "
                                "read it with park='waypoint' to fly to its position without the hold")
            t = _float(doc, man, "time", ctx, lo=0.0)
            _float(doc, man, "final_yaw", ctx)
            _bool(doc, man, "use_yaw", ctx)
            notes.append(f"mission_step {i} (park): flown as a waypoint; its {t:g} s hold and final_yaw are not flown")
            tol = 1.0
        else:
            tol = _float(doc, man, "tolerance_xy", ctx, positive=True)
        if kind == "section":
            ini = (_float(doc, man, "initial_latitude", ctx, lo=-90.0, hi=90.0),
                   _float(doc, man, "initial_longitude", ctx, lo=-180.0, hi=180.0),
                   _float(doc, man, "initial_depth", ctx, lo=0.0))
            if points:
                pn, pe = geodesy.latlon_to_ned(points[-1][0], points[-1][1], (lat0, lon0))
                n0, e0 = geodesy.latlon_to_ned(ini[0], ini[1], (lat0, lon0))
                same = math.hypot(n0 - pn, e0 - pe) < _SAME_POINT and abs(ini[2] - points[-1][2]) < _SAME_POINT
            else:
                same = False
            if not same:
                if points:
                    notes.append(f"mission_step {i} (section): its initial point is not the previous waypoint; "
                                 "flown as a waypoint of its own")
                points.append((*ini, tol, doc.line(man)))
        points.append((_float(doc, man, "final_latitude", ctx, lo=-90.0, hi=90.0),
                       _float(doc, man, "final_longitude", ctx, lo=-180.0, hi=180.0),
                       _float(doc, man, "final_depth", ctx, lo=0.0), tol, doc.line(man)))
        actions = [a for a in step.findall("actions_list/action")]
        for a in actions:
            aid = (a.findtext("action_id") or "").strip() or "(no action_id)"
            notes.append(f"mission_step {i}: action {aid!r} is not executed by the bridge")
    speeds_text = ", ".join(f"{s:g}" for s in sorted(speeds))
    notes.append(f"surge_velocity ({speeds_text} m/s) is not flown per waypoint: the bridge's controller flies "
                 "its own along-track speed (controller.yaml modes.pathframe.cruise_speed)")
    lats = [q[0] for q in points]
    lons = [q[1] for q in points]
    ns, es = geodesy.latlon_to_ned(lats, lons, (lat0, lon0))
    for n, e, q in zip(ns, es, points):
        if max(abs(n), abs(e)) > geodesy.MAX_DISTANCE:
            raise doc.error(q[4], f"a waypoint {math.hypot(n, e) / 1000:.0f} km from the NED origin ({lat0}, {lon0}): "
                            f"beyond the {geodesy.MAX_DISTANCE / 1000:g} km of the bridge's navigation gates "
                            "(is the origin the navigator's?)")
    mapping = {"waypoints": [{"position": [float(n), float(e), q[2]], "acceptance_radius": q[3]}
                             for n, e, q in zip(ns, es, points)]}
    try:
        spec = parse_mission(mapping, origin=str(p))
    except ParameterError as exc:        # name the step's line, not a YAML key
        idx = exc.name.split("[")[1].split("]")[0] if "[" in exc.name else ""
        line = points[int(idx)][4] if idx.isdigit() and int(idx) < len(points) else doc.line(root)
        raise doc.error(line, f"waypoint {idx or '?'} of the mission: {exc.detail}") from None
    for n in notes:
        _LOG.warning("%s: %s", p.name, n)
    return MissionSpec(spec.coverage, spec.waypoints, spec.acceptance_radius, spec.yaw_tolerance_deg,
                       spec.acceptance_radii, spec.yaw_tolerances_deg, spec.origin,
                       latlon_origin=(lat0, lon0), notes=tuple(notes))
