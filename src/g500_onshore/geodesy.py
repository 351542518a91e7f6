"""Latitude/longitude <-> local NED, once, about the navigator's origin (``NavSts.origin``).

Method (the one COLA2's navigator uses, cola2_lib's ``Ned`` class): a **local tangent plane on
WGS-84**. A point's geodetic (latitude, longitude, height 0) goes to Earth-centred Earth-fixed
(ECEF) coordinates and is rotated into the North-East-Down frame tangent to the ellipsoid at the
origin; (N, E) are its first two coordinates. Written here with NumPy (geodetic -> ECEF in
closed form, ECEF -> geodetic by Bowring's formula iterated twice, below 1e-9 m near the
surface) rather than imported: pymap3d (pinned in requirements.txt) costs 20-90 ms of import on
every ``g500`` start, against a start-up bar of 3x numpy's import; the tests check this module
against pymap3d's ``geodetic2ned`` / ``ned2geodetic`` to 1e-6 m.

* :func:`latlon_to_ned` is exactly that projection (height 0: a mission's depth is its own
  number, never taken from the conversion, as COLA2's captain does);
* :func:`ned_to_latlon` is its exact inverse: the point of the ellipsoid whose projection is
  (N, E), i.e. the tangent-plane point lowered by D = N^2/(2 R_M) + E^2/(2 R_N) (the
  ellipsoid's sagitta below the plane) and taken back to geodetic. The round trip is below
  1e-6 m within 10 km of the origin (tested; 1 mm is the bar).

Accuracy against the ellipsoid itself: exact to floating point (no small-angle step). Against
a flat-earth (degrees per metre) map, the two differ by ~ d^2 tan(lat) / (2 R): 0.14 mm at the
default mission's 45 m, 7 cm at 1 km near 42 deg N, which is why the product converts here and
only here. The simulator's navigator, which fills ``NavSts.global_position`` 20 times a second,
uses :meth:`LocalFrame.fast_latlon`, the second-order Taylor expansion of the same map about the
origin (error below 0.1 mm within 1 km, tested).

Origins: latitude within +-89 deg, longitude within +-180 deg; (0, 0) is COLA2's mark for
invalid navigation and is refused (:func:`check_origin`). Scalars give floats, numpy arrays
give arrays (element-wise).

>>> o = (41.7775, 3.0345)
>>> lat, lon = ned_to_latlon(100.0, -50.0, o)
>>> round(lat, 7), round(lon, 7)
(41.7784003, 3.0338986)
>>> n, e = latlon_to_ned(lat, lon, o)
>>> round(n, 6), round(e, 6)
(100.0, -50.0)
>>> parse_origin("41.7775,3.0345")
(41.7775, 3.0345)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

__all__ = ["MAX_DISTANCE", "WGS84_A", "WGS84_F", "earth_radii", "check_origin", "parse_origin", "origin_known",
           "latlon_to_ned", "ned_to_latlon", "LocalFrame"]

#: Farthest a lat/lon input may lie from the origin [m], as the navigation gates' |N|, |E|
#: bound (gnc/navigation/gates.py MAX_HORIZONTAL): beyond it the bridge would reject the position.
MAX_DISTANCE = 1.0e5
#: WGS-84 semi-major axis [m] and flattening.
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
_E2 = WGS84_F * (2.0 - WGS84_F)
_B = WGS84_A * (1.0 - WGS84_F)          # semi-minor axis [m]
_EP2 = _E2 / (1.0 - _E2)                # second eccentricity squared


def earth_radii(latitude_deg: float) -> tuple[float, float]:
    """WGS-84 (meridian R_M, prime-vertical R_N) radii of curvature [m] at a latitude [deg]."""
    s = math.sin(math.radians(latitude_deg))
    k = 1.0 - _E2 * s * s
    return WGS84_A * (1.0 - _E2) / (k * math.sqrt(k)), WGS84_A / math.sqrt(k)


def check_origin(origin: Sequence[float]) -> tuple[float, float]:
    """(latitude, longitude) [deg] of a NED origin, checked; ValueError says what is wrong."""
    if isinstance(origin, str) or len(origin) != 2:
        raise ValueError(f"origin must be (latitude, longitude) [deg], got {origin!r}")
    lat, lon = float(origin[0]), float(origin[1])
    if not (math.isfinite(lat) and -89.0 <= lat <= 89.0):
        raise ValueError(f"origin latitude must be finite and within +-89 deg, got {lat!r}")
    if not (math.isfinite(lon) and -180.0 <= lon <= 180.0):
        raise ValueError(f"origin longitude must be finite and within +-180 deg, got {lon!r}")
    if lat == 0.0 and lon == 0.0:
        raise ValueError("origin (0, 0) is COLA2's invalid-navigation mark, not an origin")
    return lat, lon


def origin_known(lat: float, lon: float) -> bool:
    """Whether a NavSts origin is a usable origin (finite, in range, not COLA2's (0, 0))."""
    try:
        check_origin((lat, lon))
    except (TypeError, ValueError):
        return False
    return True


def parse_origin(text: str) -> tuple[float, float]:
    """``"LAT,LON"`` [deg] -> a checked origin (ValueError with the reason)."""
    parts = str(text).split(",")
    if len(parts) != 2:
        raise ValueError(f"expected LAT,LON in degrees, got {text!r}")
    try:
        lat, lon = float(parts[0]), float(parts[1])
    except ValueError:
        raise ValueError(f"expected two numbers LAT,LON, got {text!r}") from None
    return check_origin((lat, lon))


def _out(x: Any, like: Any) -> Any:
    return float(x) if np.ndim(like) == 0 else np.asarray(x, dtype=float)


def _ecef(lat: np.ndarray, lon: np.ndarray, h: np.ndarray | float) -> np.ndarray:
    """Geodetic (radians, metres) -> ECEF [m], shape (3, ...)."""
    s, c = np.sin(lat), np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - _E2 * s * s)
    return np.stack([(n + h) * c * np.cos(lon), (n + h) * c * np.sin(lon), (n * (1.0 - _E2) + h) * s])


def _geodetic(xyz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ECEF [m] -> (latitude, longitude) [rad]: Bowring's formula, iterated twice."""
    x, y, z = xyz
    p = np.hypot(x, y)
    beta = np.arctan2(WGS84_A * z, _B * p)
    for _ in range(2):
        lat = np.arctan2(z + _EP2 * _B * np.sin(beta) ** 3, p - _E2 * WGS84_A * np.cos(beta) ** 3)
        beta = np.arctan2((1.0 - WGS84_F) * np.sin(lat), np.cos(lat))
    return lat, np.arctan2(y, x)


def _frame(origin: Sequence[float]) -> tuple[float, float, np.ndarray, np.ndarray]:
    """(lat0, lon0) [deg], the origin's ECEF (3, 1) and the ECEF -> NED rotation (3, 3)."""
    lat0, lon0 = check_origin(origin)
    p, l = math.radians(lat0), math.radians(lon0)
    sp, cp, sl, cl = math.sin(p), math.cos(p), math.sin(l), math.cos(l)
    rot = np.array([[-sp * cl, -sp * sl, cp], [-sl, cl, 0.0], [-cp * cl, -cp * sl, -sp]])
    return lat0, lon0, _ecef(np.array(p), np.array(l), 0.0).reshape(3, 1), rot


def latlon_to_ned(latitude: Any, longitude: Any, origin: Sequence[float]) -> tuple[Any, Any]:
    """(latitude, longitude) [deg] -> (north, east) [m] on the tangent plane at ``origin``."""
    _, _, x0, rot = _frame(origin)
    lat = np.radians(np.asarray(latitude, dtype=float))
    lon = np.radians(np.asarray(longitude, dtype=float))
    xyz = _ecef(lat.ravel(), lon.ravel(), 0.0)
    ned = rot @ (xyz - x0)
    return _out(ned[0].reshape(lat.shape), latitude), _out(ned[1].reshape(lat.shape), latitude)


def ned_to_latlon(north: Any, east: Any, origin: Sequence[float]) -> tuple[Any, Any]:
    """(north, east) [m] from ``origin`` -> (latitude, longitude) [deg]; the exact inverse of
    :func:`latlon_to_ned` (see the module text)."""
    lat0, lon0, x0, rot = _frame(origin)
    rm, rn = earth_radii(lat0)
    n = np.asarray(north, dtype=float)
    e = np.asarray(east, dtype=float)
    nr, er = n.ravel(), e.ravel()
    sag = 0.5 * (nr * nr / rm + er * er / rn)          # the ellipsoid below the tangent plane
    xyz = x0 + rot.T @ np.stack([nr, er, sag])
    lat, lon = _geodetic(xyz)
    lon_deg = (np.degrees(lon) + 180.0) % 360.0 - 180.0
    return _out(np.degrees(lat).reshape(n.shape), north), _out(lon_deg.reshape(n.shape), north)


@dataclass(frozen=True)
class LocalFrame:
    """The tangent plane at one origin, with the second-order expansion of
    :func:`ned_to_latlon` for a hot loop (the simulator's navigator):

        lat ~ lat0 + a_n N + a_e E + a_nn N^2 + a_ne N E + a_ee E^2   (same for lon)

    its coefficients taken from the exact map by central differences at construction.
    Error below 0.1 mm within 1 km of the origin (tested).
    """

    latitude: float
    longitude: float

    def __post_init__(self) -> None:
        lat0, lon0 = check_origin((self.latitude, self.longitude))
        h = 500.0
        n = np.array([h, -h, 0.0, 0.0, h, -h, h, -h])
        e = np.array([0.0, 0.0, h, -h, h, -h, -h, h])
        la, lo = ned_to_latlon(n, e, (lat0, lon0))
        coeffs = []
        for v, v0 in ((la, lat0), (lo, lon0)):
            d = v - v0
            a_n = (d[0] - d[1]) / (2 * h)
            a_e = (d[2] - d[3]) / (2 * h)
            a_nn = (d[0] + d[1]) / (2 * h * h)
            a_ee = (d[2] + d[3]) / (2 * h * h)
            a_ne = (d[4] + d[5] - d[6] - d[7]) / (4 * h * h)
            coeffs.append((float(a_n), float(a_e), float(a_nn), float(a_ne), float(a_ee)))
        object.__setattr__(self, "_lat", coeffs[0])
        object.__setattr__(self, "_lon", coeffs[1])

    @property
    def origin(self) -> tuple[float, float]:
        return (self.latitude, self.longitude)

    def to_latlon(self, north: Any, east: Any) -> tuple[Any, Any]:
        """The exact :func:`ned_to_latlon` at this origin."""
        return ned_to_latlon(north, east, self.origin)

    def to_ned(self, latitude: Any, longitude: Any) -> tuple[Any, Any]:
        """The exact :func:`latlon_to_ned` at this origin."""
        return latlon_to_ned(latitude, longitude, self.origin)

    def fast_latlon(self, north: float, east: float) -> tuple[float, float]:
        """Second-order :meth:`to_latlon` (floats; a few multiplications)."""
        a, b, c, d, f = self._lat   # type: ignore[attr-defined]
        p, q, r, s, t = self._lon   # type: ignore[attr-defined]
        nn, ne, ee = north * north, north * east, east * east
        return (self.latitude + a * north + b * east + c * nn + d * ne + f * ee,
                self.longitude + p * north + q * east + r * nn + s * ne + t * ee)
