"""Navigation sensor model: NavSts fields, geodesy, seeded noise statistics."""
import math

import numpy as np
import pytest

from g500_onshore.params import NavigationNoise, ParameterError
from g500_onshore.records import NavSample
from g500_onshore.vehicle.sensors import NavigationSensor, latlon_to_ned, ned_to_latlon

X = np.array([12.0, -7.5, 4.2, 3.5, 0.6, -0.1, 0.05, 0.02])   # yaw 3.5 rad: wraps to 3.5 - 2 pi


def haversine(lat1, lon1, lat2, lon2, r=6371008.8):
    p1, p2 = math.radians(lat1), math.radians(lat2)
    a = math.sin((p2 - p1) / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(math.radians(lon2 - lon1) / 2) ** 2
    return 2 * r * math.asin(math.sqrt(a))


def test_truth_fields():
    s = NavigationSensor(seed=0).truth(3.25, X)
    assert isinstance(s, NavSample)
    assert s.stamp == 3.25
    assert (s.north, s.east, s.depth) == (12.0, -7.5, 4.2)
    assert s.yaw == pytest.approx(3.5 - 2 * math.pi) and -math.pi <= s.yaw < math.pi
    assert (s.u, s.v, s.w, s.r) == (0.6, -0.1, 0.05, 0.02)
    assert s.altitude == pytest.approx(20.0 - 4.2)
    assert (s.origin_latitude, s.origin_longitude) == (41.7775, 3.0345)
    assert s.latitude > 41.7775 and s.longitude < 3.0345        # north and west of the origin
    assert s.position_variance == (0.0, 0.0, 0.0) and s.orientation_variance == (0.0, 0.0, 0.0)
    assert (s.roll, s.pitch) == (0.0, 0.0)
    # At the origin the position is the origin, never COLA2's invalid (0, 0).
    s0 = NavigationSensor(seed=0).truth(0.0, np.zeros(8))
    assert (s0.latitude, s0.longitude) == (41.7775, 3.0345)
    assert NavigationSensor(seed=0, seabed_depth=3.0).truth(0.0, X).altitude == 0.0


def test_geodesy_against_haversine():
    origin = (41.7775, 3.0345)
    for n, e in [(100.0, 0.0), (0.0, 100.0), (-300.0, 400.0)]:
        lat, lon = ned_to_latlon(n, e, origin)
        d = haversine(origin[0], origin[1], lat, lon)
        assert d == pytest.approx(math.hypot(n, e), rel=5e-3)    # sphere vs ellipsoid
        assert latlon_to_ned(lat, lon, origin) == pytest.approx((n, e), abs=1e-8)   # ECEF coordinates (6e6 m) carry ~1e-9 m of rounding
    # 1 degree of latitude near 41.8 N is about 111.07 km on WGS84.
    assert latlon_to_ned(42.7775, 3.0345, origin)[0] == pytest.approx(111_070, rel=1e-3)
    with pytest.raises(ValueError, match="latitude"):
        ned_to_latlon(0, 0, (math.nan, 0.0))


def test_noise_statistics_and_variances():
    noise = NavigationNoise(position=0.1, depth=0.05, yaw_deg=0.5, velocity=0.02, yaw_rate_deg=0.3)
    sensor = NavigationSensor(noise, seed=42)
    x = np.array([5.0, 3.0, 4.0, 0.2, 0.5, 0.0, 0.0, 0.0])
    n = 20000
    samples = [sensor.measure(0.05 * k, x) for k in range(n)]
    a = np.array([[s.north, s.east, s.depth, s.yaw, s.u, s.v, s.w, s.r] for s in samples])
    sigma = np.array([0.1, 0.1, 0.05, math.radians(0.5), 0.02, 0.02, 0.02, math.radians(0.3)])
    err = a - x
    assert np.all(np.abs(err.mean(axis=0)) < 4 * sigma / math.sqrt(n))
    assert err.std(axis=0) == pytest.approx(sigma, rel=0.03)
    assert abs(np.corrcoef(err[:, 0], err[:, 1])[0, 1]) < 0.05      # independent errors
    s = samples[0]
    assert s.position_variance == pytest.approx((0.01, 0.01, 0.0025))
    assert s.orientation_variance == pytest.approx((0.0, 0.0, math.radians(0.5) ** 2))
    # lat/lon follow the noisy position.
    assert latlon_to_ned(s.latitude, s.longitude, sensor.origin) == pytest.approx((s.north, s.east), abs=1e-6)


def test_seeded_and_reproducible():
    noise = NavigationNoise(position=0.1, yaw_deg=0.5)
    a = NavigationSensor(noise, seed=5)
    b = NavigationSensor(noise, seed=5)
    c = NavigationSensor(noise, seed=6)
    ra = [a.measure(k, X) for k in range(10)]
    assert ra == [b.measure(k, X) for k in range(10)]
    assert ra != [c.measure(k, X) for k in range(10)]
    # Noise-free sensor: measure == truth.
    z = NavigationSensor(seed=1)
    assert z.measure(1.0, X) == z.truth(1.0, X)


def test_yaw_noise_wraps():
    sensor = NavigationSensor(NavigationNoise(yaw_deg=5.0), seed=3)
    x = np.array([0, 0, 0, math.pi - 1e-3, 0, 0, 0, 0])
    yaws = [sensor.measure(0.0, x).yaw for _ in range(500)]
    assert all(-math.pi <= y < math.pi for y in yaws)
    assert min(yaws) < -3.0 and max(yaws) > 3.0          # noise crossed the +-pi seam


@pytest.mark.parametrize("x", [np.zeros(7), [0, 0, math.nan, 0, 0, 0, 0, 0], np.zeros((8, 1)), "12345678"])
def test_bad_state_raises(x):
    with pytest.raises(ValueError, match="x must"):
        NavigationSensor(seed=0).measure(0.0, x)


def test_bad_construction_raises():
    with pytest.raises(ParameterError, match="navigation_noise.position"):
        NavigationSensor(NavigationNoise(position=-1.0), seed=0)
    with pytest.raises(ParameterError, match="origin"):
        NavigationSensor(seed=0, origin_latitude=0.0, origin_longitude=0.0)
    with pytest.raises(ParameterError, match="seed"):
        NavigationSensor(seed=-1)
    with pytest.raises(ParameterError, match="seabed"):
        NavigationSensor(seed=0, seabed_depth=math.nan)
    with pytest.raises(ValueError, match="t must"):
        NavigationSensor(seed=0).measure(math.nan, X)


def test_block_drawn_noise_is_the_per_call_stream_and_fast_path_matches():
    """Errors are drawn in blocks, yet sample k carries exactly the k-th 8 values of
    default_rng(seed).standard_normal; measure_unchecked (the simulator's path) is measure."""
    noise = NavigationNoise(0.1, 0.05, 0.5, 0.02, 0.1)
    a, b = NavigationSensor(noise, seed=7), NavigationSensor(noise, seed=7)
    rng = np.random.default_rng(7)
    sig = np.array([0.1, 0.1, 0.05, math.radians(0.5), 0.02, 0.02, 0.02, math.radians(0.1)])
    xs = tuple(X.tolist())
    for k in range(600):                       # more than one block
        t = 0.05 * k
        s = a.measure(t, X) if k % 2 else a.measure_unchecked(t, xs)
        z = X + sig * rng.standard_normal(8)
        assert (s.north, s.east, s.depth, s.u, s.v, s.w, s.r) == (z[0], z[1], z[2], z[4], z[5], z[6], z[7])
        assert s.yaw == pytest.approx(math.remainder(z[3], 2 * math.pi), abs=1e-12)
        assert s == b.measure(t, X)
