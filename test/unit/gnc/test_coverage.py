"""Coverage path of Section 3.3: geometry properties over many random rectangles."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from g500_onshore import params
from g500_onshore.gnc.coverage import coverage_path, mission_tolerances, mission_waypoints
from g500_onshore.gnc.guidance import cross_track_error
from g500_onshore.params import CoverageSpec, ParameterError


def polyline_distance(points: np.ndarray, poly: np.ndarray, chunk: int = 16) -> np.ndarray:
    """Distance of each point (k, 2) to the polyline (m, 2), exact: the closest point of every
    segment, taken ``chunk`` segments at a time (small temporaries, 2-3x faster than all at once)."""
    if len(poly) == 1:
        return np.linalg.norm(points - poly[0], axis=1)
    a, b = poly[:-1], poly[1:]                       # segments
    ab = b - a
    ab2 = np.einsum("sj,sj->s", ab, ab)
    best = np.full(len(points), np.inf)              # squared distance to the nearest segment so far
    for i in range(0, len(a), chunk):
        aa, vv, ll = a[i:i + chunk], ab[i:i + chunk], ab2[i:i + chunk]
        ap = points[:, None, :] - aa[None]
        t = np.clip(np.einsum("ksj,sj->ks", ap, vv) / ll, 0.0, 1.0)
        d = ap - t[..., None] * vv[None]
        np.minimum(best, np.einsum("ksj,ksj->ks", d, d).min(axis=1), out=best)
    return np.sqrt(best)


def rectangle_frame(spec: CoverageSpec):
    """corner1, unit along corner1->corner2, unit towards the area, L, |W|."""
    c1 = np.array(spec.corner1, float)
    c2 = np.array(spec.corner2, float)
    L = float(np.linalg.norm(c2 - c1))
    u = (c2 - c1) / L
    right = np.array([-u[1], u[0]])                  # heading alpha: right is (-sin a, cos a)
    w = right if spec.width > 0 else -right
    return c1, u, w, L, abs(spec.width)


def rectangle_samples(spec: CoverageSpec, spacing: float, lanes: int, k: int = 41) -> np.ndarray:
    c1, u, w, L, W = rectangle_frame(spec)
    s = np.linspace(0.0, L, k)
    t = np.linspace(0.0, W, k)
    # the worst places: the edges, the corners and the lines half-way between lanes
    if L >= W:
        t = np.concatenate([t, np.arange(lanes + 1) * spacing])
    else:
        s = np.concatenate([s, np.arange(lanes + 1) * spacing])
    ss, tt = np.meshgrid(s, t)
    return c1 + ss.reshape(-1, 1) * u + tt.reshape(-1, 1) * w


coord = st.floats(-1000.0, 1000.0, allow_nan=False, allow_infinity=False)
magnitude = st.floats(0.5, 200.0, allow_nan=False, allow_infinity=False)
sign = st.sampled_from([-1.0, 1.0])
radius = st.floats(0.3, 60.0, allow_nan=False, allow_infinity=False)


@st.composite
def specs(draw):
    c1 = (draw(coord), draw(coord))
    ang = draw(st.floats(-math.pi, math.pi))
    length = draw(magnitude)
    c2 = (c1[0] + length * math.cos(ang), c1[1] + length * math.sin(ang))
    return CoverageSpec(c1, c2, draw(sign) * draw(magnitude), draw(radius), draw(st.floats(0.0, 50.0)))


PROPS = settings(max_examples=300, derandomize=True, deadline=None, database=None)


@PROPS
@given(specs())
def test_every_point_of_the_rectangle_is_within_radius(spec):
    path = coverage_path(spec)
    poly = np.array([w[:2] for w in path.waypoints])
    pts = rectangle_samples(spec, path.spacing, path.lanes)
    d = polyline_distance(pts, poly)
    assert d.max() <= spec.radius + 1e-9, (d.max(), spec.radius)


@PROPS
@given(specs())
def test_lanes_parallel_to_major_axis_alternate_and_start_at_corner1(spec):
    path = coverage_path(spec)
    _, u, w, L, W = rectangle_frame(spec)
    major_vec, major = (u, L) if L >= W else (w, W)
    wps = np.array([p[:2] for p in path.waypoints])
    assert len(wps) == 2 * path.lanes
    dirs = []
    for i in range(path.lanes):
        seg = wps[2 * i + 1] - wps[2 * i]
        assert np.linalg.norm(seg) == pytest.approx(major, rel=1e-9, abs=1e-9)
        unit = seg / np.linalg.norm(seg)
        assert abs(unit @ major_vec) == pytest.approx(1.0, abs=1e-9)   # parallel to the major axis
        dirs.append(unit @ major_vec)
    assert dirs[0] == pytest.approx(1.0, abs=1e-9)      # lane 0 leaves the corner-1 end
    for a, b in zip(dirs, dirs[1:]):
        assert a * b == pytest.approx(-1.0, abs=1e-9)   # boustrophedon
    assert np.linalg.norm(wps[0] - np.array(spec.corner1)) == pytest.approx(path.spacing / 2, rel=1e-9, abs=1e-9)
    assert all(p[2] == spec.depth for p in path.waypoints)


@PROPS
@given(specs())
def test_no_fewer_lanes_would_do(spec):
    path = coverage_path(spec)
    L, W = path.length, abs(spec.width)
    minor, major = min(L, W), max(L, W)
    assert path.spacing <= 2 * spec.radius * (1 + 1e-12)
    assert path.spacing * path.lanes == pytest.approx(minor, rel=1e-12)
    if path.lanes >= 2:
        # n-1 strips of width 2R, whatever their placement, leave a gap in the mid-length
        # cross-section of the area (the transit legs at the ends are >= major/2 > R away).
        assert minor > 2 * spec.radius * (path.lanes - 1)
        assert major / 2 > spec.radius


@PROPS
@given(specs())
def test_sign_of_width_selects_the_side(spec):
    path = coverage_path(spec)
    c1, u, w, L, W = rectangle_frame(spec)
    centroid = c1 + u * L / 2 + w * W / 2
    e = cross_track_error(centroid[0], centroid[1], spec.corner1, spec.corner2)
    assert math.copysign(1.0, e) == math.copysign(1.0, spec.width)
    assert e == pytest.approx(spec.width / 2, rel=1e-9, abs=1e-9)
    scale = 1e-9 * (1 + max(map(abs, spec.corner1 + spec.corner2)))
    for wp in path.waypoints:   # every waypoint is in the area: on its side of corner1 -> corner2
        ew = cross_track_error(wp[0], wp[1], spec.corner1, spec.corner2)
        assert ew * math.copysign(1.0, spec.width) >= -scale
        assert abs(ew) <= abs(spec.width) + scale


def test_negative_width_is_left_hand_worked_example():
    # corner1 -> corner2 heads north; W < 0: area west (left), W > 0: east (right)
    left = coverage_path(CoverageSpec((0.0, 0.0), (30.0, 0.0), -10.0, 5.0, 2.0))
    right = coverage_path(CoverageSpec((0.0, 0.0), (30.0, 0.0), 10.0, 5.0, 2.0))
    assert left.waypoints == ((0.0, -5.0, 2.0), (30.0, -5.0, 2.0))
    assert right.waypoints == ((0.0, 5.0, 2.0), (30.0, 5.0, 2.0))
    assert left.angle == 0.0 and left.lanes == 1


def test_width_larger_than_length_lanes_run_across():
    p = coverage_path(CoverageSpec((0.0, 0.0), (10.0, 0.0), 40.0, 5.0))
    assert p.lanes == 1
    assert p.waypoints == ((5.0, 0.0, 0.0), (5.0, 40.0, 0.0))


def test_default_mission():
    spec = params.load_mission()
    path = coverage_path(spec.coverage)
    assert path.length == pytest.approx(math.hypot(40, 20))
    assert path.angle == pytest.approx(math.atan2(20, 40))
    assert path.lanes == 2 and path.spacing == pytest.approx(10.0)
    s5, c5 = 1 / math.sqrt(5), 2 / math.sqrt(5)          # sin, cos of alpha_area
    expected = [
        (5 * s5, -5 * c5, 4.0),
        (40 + 5 * s5, 20 - 5 * c5, 4.0),
        (40 + 15 * s5, 20 - 15 * c5, 4.0),
        (15 * s5, -15 * c5, 4.0),
    ]
    assert np.allclose(path.waypoints, expected, atol=1e-12)
    assert path.path_length == pytest.approx(2 * math.hypot(40, 20) + 10.0)
    assert mission_waypoints(spec) == list(path.waypoints)
    radii, tols = mission_tolerances(spec)
    assert radii == [1.0] * 4 and tols == pytest.approx([math.radians(1.0)] * 4)
    print("default mission waypoints:", [tuple(round(v, 3) for v in w) for w in path.waypoints],
          "path length", round(path.path_length, 3))


def test_explicit_waypoint_mission_and_per_waypoint_tolerances():
    spec = params.parse_mission({"waypoints": [[0, 0, 1], {"position": [10, 0, 2], "acceptance_radius": 2.5,
                                                             "yaw_tolerance_deg": 3}, [10, 10, 2]],
                                 "acceptance_radius": 1.5})
    assert mission_waypoints(spec) == [(0.0, 0.0, 1.0), (10.0, 0.0, 2.0), (10.0, 10.0, 2.0)]
    radii, tols = mission_tolerances(spec)
    assert radii == [1.5, 2.5, 1.5]
    assert tols == pytest.approx([math.radians(1), math.radians(3), math.radians(1)])


@pytest.mark.parametrize("kwargs, name", [
    (dict(corner1=(0.0, 0.0), corner2=(0.0, 0.0), width=5.0, radius=1.0), "coverage.corner2"),
    (dict(corner1=(0.0, 0.0), corner2=(10.0, 0.0), width=0.0, radius=1.0), "coverage.width"),
    (dict(corner1=(0.0, 0.0), corner2=(10.0, 0.0), width=5.0, radius=0.0), "coverage.radius"),
    (dict(corner1=(0.0, 0.0), corner2=(10.0, 0.0), width=5.0, radius=-1.0), "coverage.radius"),
    (dict(corner1=(math.nan, 0.0), corner2=(10.0, 0.0), width=5.0, radius=1.0), "coverage.corner1[0]"),
    (dict(corner1=(0.0, 0.0), corner2=(10.0, math.inf), width=5.0, radius=1.0), "coverage.corner2[1]"),
    (dict(corner1=(0.0, 0.0), corner2=(10.0, 0.0), width=math.nan, radius=1.0), "coverage.width"),
    (dict(corner1=(0.0, 0.0), corner2=(10.0, 0.0), width=5.0, radius=math.inf), "coverage.radius"),
    (dict(corner1=(0.0, 0.0), corner2=(10.0, 0.0), width=5.0, radius=1.0, depth=-1.0), "coverage.depth"),
    (dict(corner1=(0.0,), corner2=(10.0, 0.0), width=5.0, radius=1.0), "coverage.corner1"),
])
def test_bad_geometry_names_the_parameter(kwargs, name):
    with pytest.raises(ParameterError) as err:
        coverage_path(CoverageSpec(**kwargs))
    assert err.value.name == name
    assert name in str(err.value)
