"""geodesy.py: the one lat/lon <-> NED conversion (WGS-84 local tangent plane)."""
from __future__ import annotations

import math

import numpy as np
import pymap3d
import pytest

from g500_onshore import geodesy
from g500_onshore.geodesy import LocalFrame, latlon_to_ned, ned_to_latlon, parse_origin

ORIGIN = (41.7775, 3.0345)


@pytest.mark.parametrize("origin", [ORIGIN, (-33.9, 18.4), (60.0, -179.999), (5.0, 0.0)])
def test_round_trip_below_a_millimetre_over_5_km(origin):
    rng = np.random.default_rng(1)
    n, e = rng.uniform(-5000, 5000, 500), rng.uniform(-5000, 5000, 500)
    lat, lon = ned_to_latlon(n, e, origin)
    n2, e2 = latlon_to_ned(lat, lon, origin)
    assert np.max(np.hypot(n2 - n, e2 - e)) < 1e-3
    lat2, lon2 = ned_to_latlon(n2, e2, origin)     # and back: the same point of the ellipsoid
    assert np.max(np.abs(lat2 - lat)) < 1e-9 and np.max(np.abs((lon2 - lon + 180) % 360 - 180)) < 1e-9


def test_points_are_on_the_ellipsoid_and_project_onto_the_tangent_plane():
    n, e = 3000.0, -4000.0
    lat, lon = ned_to_latlon(n, e, ORIGIN)
    # pymap3d (an independent path): the point at height 0 projects to (n, e, sagitta)
    pn, pe, pd = pymap3d.geodetic2ned(lat, lon, 0.0, *ORIGIN, 0.0)
    assert (pn, pe) == pytest.approx((n, e), abs=1e-6)
    assert pd == pytest.approx((n * n + e * e) / (2 * 6.37e6), rel=0.01)   # below the plane
    # distances match the geodesic length (~sphere) to 0.5 %
    d = 2 * 6371e3 * math.asin(math.sqrt(math.sin(math.radians(lat - ORIGIN[0]) / 2) ** 2 + math.cos(
        math.radians(lat)) * math.cos(math.radians(ORIGIN[0])) * math.sin(math.radians(lon - ORIGIN[1]) / 2) ** 2))
    assert d == pytest.approx(5000.0, rel=5e-3)


@pytest.mark.parametrize("origin", [ORIGIN, (-33.9, 18.4), (60.0, -179.999), (88.5, 45.0)])
def test_same_as_pymap3d(origin):
    """The reference implementation (pymap3d 3.2.0) agrees to 1e-6 m both ways."""
    rng = np.random.default_rng(3)
    n, e = rng.uniform(-10000, 10000, 200), rng.uniform(-10000, 10000, 200)
    lat, lon = ned_to_latlon(n, e, origin)
    pn, pe, _ = pymap3d.geodetic2ned(lat, lon, np.zeros_like(lat), *origin, 0.0)
    assert np.max(np.hypot(pn - n, pe - e)) < 1e-6
    qn, qe = latlon_to_ned(lat, lon, origin)
    assert np.max(np.hypot(qn - pn, qe - pe)) < 1e-6


def test_scalars_give_floats_arrays_give_arrays():
    lat, lon = ned_to_latlon(10.0, 20.0, ORIGIN)
    assert type(lat) is float and type(lon) is float
    n, e = latlon_to_ned(np.array([ORIGIN[0]]), np.array([ORIGIN[1]]), ORIGIN)
    assert isinstance(n, np.ndarray) and n.shape == (1,) and abs(n[0]) < 1e-9 and abs(e[0]) < 1e-9


def test_fast_expansion_within_0_1_mm_at_1_km():
    f = LocalFrame(*ORIGIN)
    rng = np.random.default_rng(2)
    worst = 0.0
    for n, e in zip(rng.uniform(-1000, 1000, 300), rng.uniform(-1000, 1000, 300)):
        lat, lon = f.fast_latlon(float(n), float(e))
        n2, e2 = latlon_to_ned(lat, lon, ORIGIN)
        worst = max(worst, math.hypot(n2 - n, e2 - e))
    assert worst < 1e-4
    # the flat-earth map it replaces is off by centimetres at 1 km
    rm, rn = geodesy.earth_radii(ORIGIN[0])
    flat = (ORIGIN[0] + math.degrees(0.0 / rm), ORIGIN[1] + math.degrees(1000.0 / (rn * math.cos(math.radians(ORIGIN[0])))))
    assert math.hypot(*(np.subtract(latlon_to_ned(*flat, ORIGIN), (0.0, 1000.0)))) > 0.05


@pytest.mark.parametrize("text,msg", [("41.7", "LAT,LON"), ("a,b", "two numbers"), ("95,3", "latitude"),
                                      ("41,200", "longitude"), ("0,0", "invalid-navigation"), ("nan,3", "latitude")])
def test_bad_origins_say_why(text, msg):
    with pytest.raises(ValueError, match=msg):
        parse_origin(text)
    assert not geodesy.origin_known(0.0, 0.0) and geodesy.origin_known(*ORIGIN)
