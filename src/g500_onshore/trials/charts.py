"""The coverage area and path for a chart: GeoJSON (RFC 7946) and KML 2.2, in latitude/longitude.

QGIS-based tools (COLA2's IQUAview among them) and Google Earth open both. Positions are
converted from the bridge's NED frame with :mod:`g500_onshore.geodesy` about the navigator's
origin. Contents, in both formats:

* the **coverage area**: the rectangle of Section 3.3 (corner 1, corner 2, then the two corners
  at the signed width W), a closed polygon; properties ``width``, ``radius``;
* the **coverage path**: the waypoints as a line, in flying order; property ``depth`` [m]
  (GeoJSON) / the description (KML): depths are not drawn as heights;
* one point per **waypoint** (``index`` counting from 1, as the bridge's "waypoint k of n";
  ``depth``) and the two given **corners** (``corner1``, ``corner2``).

GeoJSON coordinates are [longitude, latitude] (RFC 7946 order), KML's "lon,lat,0".
"""
from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from typing import Any, Sequence

from .. import geodesy

__all__ = ["coverage_geojson", "coverage_kml", "KML_NS"]

KML_NS = "http://www.opengis.net/kml/2.2"


def _lonlat(points_ne: Sequence[Sequence[float]], origin: Sequence[float]) -> list[tuple[float, float]]:
    lat, lon = geodesy.ned_to_latlon([float(p[0]) for p in points_ne], [float(p[1]) for p in points_ne], origin)
    return [(round(float(b), 10), round(float(a), 10)) for a, b in zip(lat, lon)]


def _parts(rectangle_ne: Sequence[Sequence[float]], waypoints: Sequence[Sequence[float]],
           origin: Sequence[float]) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    if len(rectangle_ne) != 4 or not waypoints:
        raise ValueError("a chart needs the 4 corners of the area and at least one waypoint")
    return _lonlat(rectangle_ne, origin), _lonlat(waypoints, origin)


def coverage_geojson(rectangle_ne: Sequence[Sequence[float]], waypoints: Sequence[Sequence[float]],
                     origin: Sequence[float], *, width: float, radius: float) -> str:
    """GeoJSON FeatureCollection text of the area, the path, its waypoints and the two corners.

    >>> import json
    >>> fc = json.loads(coverage_geojson([(0, 0), (10, 0), (10, -4), (0, -4)], [(1, -2, 4), (9, -2, 4)],
    ...                                  (41.7775, 3.0345), width=-4.0, radius=2.0))
    >>> [f["properties"]["name"] for f in fc["features"]][:2]
    ['coverage area', 'coverage path']
    """
    rect, path = _parts(rectangle_ne, waypoints, origin)
    lat0, lon0 = geodesy.check_origin(origin)
    feats: list[dict[str, Any]] = [
        {"type": "Feature", "properties": {"name": "coverage area", "width": width, "radius": radius},
         "geometry": {"type": "Polygon", "coordinates": [[list(p) for p in rect + rect[:1]]]}},
        {"type": "Feature", "properties": {"name": "coverage path", "waypoints": len(path)},
         "geometry": {"type": "LineString", "coordinates": [list(p) for p in path]}},
    ]
    for i, (p, w) in enumerate(zip(path, waypoints), start=1):
        feats.append({"type": "Feature", "properties": {"name": f"waypoint {i}", "index": i, "depth": float(w[2])},
                      "geometry": {"type": "Point", "coordinates": list(p)}})
    for name, p in (("corner1", rect[0]), ("corner2", rect[1])):
        feats.append({"type": "Feature", "properties": {"name": name},
                      "geometry": {"type": "Point", "coordinates": list(p)}})
    return json.dumps({"type": "FeatureCollection", "features": feats,
                       "properties": {"ned_origin": [lat0, lon0]}}, indent=1) + "\n"


def _coords(points: Sequence[tuple[float, float]]) -> str:
    return " ".join(f"{lon:.10f},{lat:.10f},0" for lon, lat in points)


def _placemark(doc: ET.Element, name: str, description: str = "") -> ET.Element:
    pm = ET.SubElement(doc, f"{{{KML_NS}}}Placemark")
    ET.SubElement(pm, f"{{{KML_NS}}}name").text = name
    if description:
        ET.SubElement(pm, f"{{{KML_NS}}}description").text = description
    return pm


def coverage_kml(rectangle_ne: Sequence[Sequence[float]], waypoints: Sequence[Sequence[float]],
                 origin: Sequence[float], *, width: float, radius: float) -> str:
    """KML 2.2 document text with the same contents as :func:`coverage_geojson`."""
    rect, path = _parts(rectangle_ne, waypoints, origin)
    lat0, lon0 = geodesy.check_origin(origin)
    ET.register_namespace("", KML_NS)
    k = f"{{{KML_NS}}}"
    root = ET.Element(f"{k}kml")
    doc = ET.SubElement(root, f"{k}Document")
    ET.SubElement(doc, f"{k}name").text = "g500 coverage"
    ET.SubElement(doc, f"{k}description").text = f"NED origin {lat0:.7f}, {lon0:.7f}"
    area = _placemark(doc, "coverage area", f"width {width:g} m, coverage radius {radius:g} m")
    ring = ET.SubElement(ET.SubElement(ET.SubElement(area, f"{k}Polygon"), f"{k}outerBoundaryIs"), f"{k}LinearRing")
    ET.SubElement(ring, f"{k}coordinates").text = _coords(rect + rect[:1])
    line = _placemark(doc, "coverage path", f"{len(path)} waypoints")
    ET.SubElement(ET.SubElement(line, f"{k}LineString"), f"{k}coordinates").text = _coords(path)
    for i, (p, w) in enumerate(zip(path, waypoints), start=1):
        pm = _placemark(doc, f"waypoint {i}", f"depth {float(w[2]):g} m")
        ET.SubElement(ET.SubElement(pm, f"{k}Point"), f"{k}coordinates").text = _coords([p])
    for name, p in (("corner1", rect[0]), ("corner2", rect[1])):
        pm = _placemark(doc, name)
        ET.SubElement(ET.SubElement(pm, f"{k}Point"), f"{k}coordinates").text = _coords([p])
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
