"""RViz message builders of the bridge (ros/viz.py): frames, pose convention, covariance,
markers per waypoint, and the publisher's re-send rules (no ROS master needed)."""
from __future__ import annotations

import math

import pytest

from g500_onshore import params as P
from g500_onshore.gnc.navigation import Estimate
from g500_onshore.ros import viz

WORLD, BASE = "world_ned", "girona500/onshore/base_link"


def _est(n=3.0, e=-2.0, d=4.0, yaw=math.radians(120.0), t=10.0) -> Estimate:
    cov = (0.01, 0.02, 0.003, 1e-4, 4e-4, 5e-4, 6e-4, 7e-4)
    return Estimate(t, n, e, d, yaw, 0.5, -0.1, 0.05, 0.02, (0.0, 0.0, 0.0), cov, 0.1, True, "ok")


def test_odometry_pose_twist_covariance() -> None:
    m = viz.odometry(_est(), 10.0, WORLD, BASE)
    assert (m.header.frame_id, m.child_frame_id) == (WORLD, BASE)
    p, q = m.pose.pose.position, m.pose.pose.orientation
    assert (p.x, p.y, p.z) == (3.0, -2.0, 4.0)
    assert math.isclose(2 * math.atan2(q.z, q.w), math.radians(120.0)) and q.x == q.y == 0.0
    assert math.isclose(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2, 1.0)
    tw = m.twist.twist
    assert (tw.linear.x, tw.linear.y, tw.linear.z, tw.angular.z) == (0.5, -0.1, 0.05, 0.02)
    diag = [m.pose.covariance[7 * i] for i in range(6)]
    assert diag == [0.01, 0.02, 0.003, viz.UNKNOWN_VARIANCE, viz.UNKNOWN_VARIANCE, 1e-4]
    assert [m.twist.covariance[7 * i] for i in (0, 1, 2, 5)] == [4e-4, 5e-4, 6e-4, 7e-4]
    assert sum(1 for c in m.pose.covariance if c) == 6


def test_transform_matches_odometry() -> None:
    tf = viz.transform(_est(), 10.0, WORLD, BASE)
    (ts,) = tf.transforms
    o = viz.odometry(_est(), 10.0, WORLD, BASE)
    assert (ts.header.frame_id, ts.child_frame_id) == (WORLD, BASE)
    assert (ts.transform.translation.x, ts.transform.translation.y) == (o.pose.pose.position.x, o.pose.pose.position.y)
    assert ts.transform.rotation.z == o.pose.pose.orientation.z


def test_markers_every_waypoint_numbered_active_highlighted() -> None:
    wps = [(0.0, 0.0, 4.0), (40.0, 0.0, 4.0), (40.0, 10.0, 4.0), (0.0, 10.0, 4.0)]
    arr = viz.mission_markers(wps, [1.0, 1.0, 2.0, 1.0], 5.0, WORLD,
                              rectangle=[(0, 0), (40, 0), (40, 10), (0, 10)], rectangle_depth=4.0,
                              active=2, leg=(wps[1], wps[2]))
    ns = {}
    for mk in arr.markers:
        assert mk.header.frame_id == WORLD
        ns.setdefault(mk.ns, []).append(mk)
    assert [mk.id for mk in ns["acceptance"]] == [0, 1, 2, 3]
    assert [mk.text for mk in ns["labels"]] == ["1", "2", "3", "4"]
    assert ns["acceptance"][2].scale.x == 4.0          # 2 R
    alphas = [mk.color.a for mk in ns["acceptance"]]
    assert alphas[2] > max(alphas[:2] + alphas[3:])
    assert len(ns["legs"][0].points) == 6              # three legs, two points each
    assert len(ns["coverage"][0].points) == 5          # closed
    assert [pt.z for pt in ns["coverage"][0].points] == [4.0] * 5
    assert len(ns["active_leg"][0].points) == 2
    none = viz.mission_markers(wps, [1.0] * 4, 5.0, WORLD)
    (al,) = [mk for mk in none.markers if mk.ns == "active_leg"]
    from visualization_msgs.msg import Marker
    assert al.action == Marker.DELETE and not [mk for mk in none.markers if mk.ns == "coverage"]


class _Pub:
    def __init__(self, topic, cls, queue_size=1, latch=False):
        self.topic, self.cls, self.latch, self.sent = topic, cls, latch, []

    def publish(self, msg):
        assert isinstance(msg, self.cls)
        self.sent.append(msg)


def _settings(**over):
    d = {"world_frame": WORLD, "base_frame": BASE, "track_spacing": 0.5, "track_interval": 10.0,
         "track_max_points": 100, "track_period": 1.0}
    d.update(over)
    return P.parse_viz(d)


def test_publisher_resends_markers_on_change_and_throttles_track() -> None:
    pubs: dict[str, _Pub] = {}

    def factory(topic, cls, queue_size=1, latch=False):
        pubs[topic] = _Pub(topic, cls, queue_size, latch)
        return pubs[topic]

    topics = {"odometry": "/o", "tf": "/tf", "markers": "/m", "track": "/t"}
    wps = [(0.0, 0.0, 4.0), (20.0, 0.0, 4.0)]
    vp = viz.VizPublisher(factory, topics, _settings(), wps, [1.0, 1.0])
    assert pubs["/m"].latch and pubs["/t"].latch and not pubs["/o"].latch
    vp.publish(0.0, None, 0, None)                    # no estimate yet: the scene only
    assert len(pubs["/m"].sent) == 1 and not pubs["/o"].sent
    for k in range(1, 101):                            # 10 s at 10 Hz, 1 m/s: a point every 0.5 s
        t = 0.1 * k
        vp.publish(t, _est(n=0.1 * k, e=0.0, t=t), 1, (wps[0], wps[1]))
    assert len(pubs["/m"].sent) == 2                   # changed once, then unchanged
    assert len(pubs["/o"].sent) == 100 and len(pubs["/tf"].sent) == 100
    assert 8 <= len(pubs["/t"].sent) <= 11             # at most one per second
    lens = [len(viz.decoded(m).poses) for m in pubs["/t"].sent]
    assert lens == sorted(lens) and lens[-1] >= 3
    assert [m.n_poses for m in pubs["/t"].sent] == lens


def _wire(msg, seq=7):
    """The bytes rospy sends for ``msg`` (it sets the top-level header's seq, then serializes)."""
    import io

    msg.header.seq = seq
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


@pytest.mark.parametrize("frame", [WORLD, "", "m\u00f3n_ned"])
def test_serialized_track_is_the_readable_track_byte_for_byte(frame) -> None:
    import random

    rng = random.Random(3)
    for n in (0, 1, 5, 2000):
        pts = [(rng.choice([rng.uniform(-5.0, 9000.0), 0.9999999999, 12.0000000004, 2.5e9, -1.0, -0.0, math.nan]),
                rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(0, 100)) for _ in range(n)]
        assert _wire(viz.track_path_serialized(pts, 123.4567, frame)) == _wire(viz.track_path(pts, 123.4567, frame))
    back = viz.decoded(viz.track_path_serialized([(1.5, 2.0, -3.0, 4.0)], 2.0, frame))
    assert type(back).__name__ == "Path" and back.header.frame_id == frame
    (ps,) = back.poses
    assert (ps.header.stamp.secs, ps.header.stamp.nsecs, ps.header.frame_id) == (1, 500_000_000, frame)
    assert (ps.pose.position.x, ps.pose.position.y, ps.pose.position.z, ps.pose.orientation.w) == (2.0, -3.0, 4.0, 1.0)


@pytest.mark.parametrize("t", [math.inf, 2.0 ** 32])
def test_serialized_track_refuses_what_the_readable_one_refuses(t) -> None:
    from g500_onshore.ros.convert import ConversionError

    pts = [(1.0, 0.0, 0.0, 4.0), (t, 1.0, 0.0, 4.0)]
    with pytest.raises(ConversionError) as readable:
        viz.track_path(pts, 2.0, WORLD)
    with pytest.raises(ConversionError) as fast:
        viz.track_path_serialized(pts, 2.0, WORLD)
    assert str(fast.value) == str(readable.value)


@pytest.mark.parametrize("key,value,text", [
    ("base_frame", "girona500/base_link", "frame of its own"),
    ("world_frame", "/world_ned", "no leading"),
    ("track_spacing", 0, "positive"),
    ("track_max_points", 2, ">= 4"),
    ("bogus", 1, "unknown key"),
])
def test_bad_settings_name_the_key(key: str, value, text: str) -> None:
    with pytest.raises(P.ParameterError) as ei:
        _settings(**{key: value})
    assert f"bridge.viz.{key}" in str(ei.value) and text in str(ei.value)


def test_the_bridge_view_of_a_mission_and_of_a_cycle() -> None:
    from types import SimpleNamespace

    from g500_onshore.gnc.coverage import mission_tolerances, mission_waypoints

    pubs: dict[str, _Pub] = {}

    def factory(topic, cls, queue_size=1, latch=False):
        pubs[topic] = _Pub(topic, cls, queue_size, latch)
        return pubs[topic]

    mission = P.load_mission()
    wps = mission_waypoints(mission)
    topics = {"odometry": "/o", "tf": "/tf", "markers": "/m", "track": "/t"}
    vp = viz.VizPublisher.for_mission(factory, topics, _settings(), mission, wps)
    assert vp.radii == [float(r) for r in mission_tolerances(mission)[0]] and len(vp.waypoints) == len(wps)
    assert vp.rectangle is not None and vp.rectangle_depth == mission.coverage.depth
    guidance = SimpleNamespace(start=wps[0], target=wps[1], phase="tracking")
    result = SimpleNamespace(guidance=guidance, estimate=_est(), progress=SimpleNamespace(active_waypoint=1))
    vp.publish_cycle(10.0, result)
    assert vp._scene_key == (1, (tuple(wps[0]), tuple(wps[1]))) and len(pubs["/o"].sent) == 1
    vp.publish_cycle(10.1, SimpleNamespace(guidance=SimpleNamespace(start=wps[0], target=wps[1], phase="done"),
                                           estimate=None, progress=SimpleNamespace(active_waypoint=1)))
    assert vp._scene_key == (1, None) and len(pubs["/m"].sent) == 2 and len(pubs["/o"].sent) == 1
