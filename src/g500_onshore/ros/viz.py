"""The operator's view in RViz (SPEC section 11): the bridge's estimate, the mission, the track.

Message builders only (no rospy: the message classes come from Debian's Python packages), so
that they are unit-tested like the other converters; the bridge node calls them.

Frames: ``world_ned`` (x = North, y = East, z = depth, origin the NavSts origin) and the
bridge's own estimate ``girona500/onshore/base_link`` — a frame of its own, never the vehicle's
``girona500/base_link``, so that the onshore estimate and COLA2's own TF never clash. The
names come from ``config/bridge.yaml`` (``viz.frames``).

* :func:`odometry` — ``nav_msgs/Odometry`` of the filter's estimate: position (N, E, D), the
  yaw as a quaternion about z (z points down, so a positive, clockwise-from-above yaw is a
  positive rotation about it), the body velocities (u, v, w, r) as the twist in the child
  frame, and the filter's variances on the covariance diagonals (roll and pitch, which the
  4-DOF filter does not estimate, get a large variance);
* :func:`transform` — the same pose as ``tf2_msgs/TFMessage`` for ``/tf``;
* :func:`mission_markers` — ``visualization_msgs/MarkerArray``: the coverage rectangle, the
  legs, each waypoint's sphere of acceptance (Eq. 17) with its number, the active target and
  leg highlighted;
* :func:`track_path` — ``nav_msgs/Path`` of the decimated track (``gnc/track.py``);
  :func:`track_path_serialized` the same bytes, serialized by numpy (what the bridge sends:
  building 2000 ``PoseStamped`` a second raised the control cycle's p99 by about 40 %).
"""
from __future__ import annotations

import functools
import math
from typing import Any, Sequence

from ..params import VizSettings
from .convert import to_stamp

__all__ = ["odometry", "transform", "mission_markers", "track_path", "track_path_serialized", "decoded",
           "yaw_quaternion", "UNKNOWN_VARIANCE", "VizPublisher"]

#: variance reported for what the 4-DOF filter does not estimate (roll, pitch, p, q) [rad^2]
UNKNOWN_VARIANCE = 1.0e6

_GREY = (0.6, 0.6, 0.6, 0.8)
_BLUE = (0.2, 0.5, 1.0, 0.9)
_ORANGE = (1.0, 0.55, 0.0, 1.0)
_WHITE = (1.0, 1.0, 1.0, 1.0)


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw`` about z (NED: z down).

    >>> [round(c, 6) for c in yaw_quaternion(math.pi / 2)]
    [0.0, 0.0, 0.707107, 0.707107]
    """
    return (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))


def _pose(pose: Any, n: float, e: float, d: float, yaw: float) -> None:
    pose.position.x, pose.position.y, pose.position.z = float(n), float(e), float(d)
    qx, qy, qz, qw = yaw_quaternion(float(yaw))
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = qx, qy, qz, qw


def odometry(est: Any, stamp: float, frame_id: str, child_frame_id: str) -> Any:
    """``nav_msgs/Odometry`` of a navigation :class:`~g500_onshore.gnc.navigation.Estimate`."""
    from nav_msgs.msg import Odometry

    m = Odometry()
    m.header.stamp = to_stamp(stamp)
    m.header.frame_id = frame_id
    m.child_frame_id = child_frame_id
    _pose(m.pose.pose, est.north, est.east, est.depth, est.yaw)
    m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z = float(est.u), float(est.v), float(est.w)
    m.twist.twist.angular.z = float(est.r)
    p = list(est.covariance)           # diagonal of P: N, E, D, psi, u, v, w, r
    pose_cov = [0.0] * 36
    twist_cov = [0.0] * 36
    for i, v in enumerate((p[0], p[1], p[2], UNKNOWN_VARIANCE, UNKNOWN_VARIANCE, p[3])):
        pose_cov[7 * i] = float(v)
    for i, v in enumerate((p[4], p[5], p[6], UNKNOWN_VARIANCE, UNKNOWN_VARIANCE, p[7])):
        twist_cov[7 * i] = float(v)
    m.pose.covariance = pose_cov
    m.twist.covariance = twist_cov
    return m


def transform(est: Any, stamp: float, frame_id: str, child_frame_id: str) -> Any:
    """``tf2_msgs/TFMessage`` with the estimate as ``frame_id`` -> ``child_frame_id``."""
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage

    ts = TransformStamped()
    ts.header.stamp = to_stamp(stamp)
    ts.header.frame_id = frame_id
    ts.child_frame_id = child_frame_id
    tr = ts.transform
    tr.translation.x, tr.translation.y, tr.translation.z = float(est.north), float(est.east), float(est.depth)
    tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w = yaw_quaternion(float(est.yaw))
    return TFMessage(transforms=[ts])


def _marker(stamp: float, frame_id: str, ns: str, mid: int, kind: int, color: Sequence[float],
            scale: Sequence[float]) -> Any:
    from visualization_msgs.msg import Marker

    mk = Marker()
    mk.header.stamp = to_stamp(stamp)
    mk.header.frame_id = frame_id
    mk.ns, mk.id, mk.type, mk.action = ns, mid, kind, Marker.ADD
    mk.pose.orientation.w = 1.0
    mk.scale.x, mk.scale.y, mk.scale.z = (float(s) for s in scale)
    mk.color.r, mk.color.g, mk.color.b, mk.color.a = (float(c) for c in color)
    mk.frame_locked = False
    return mk


def _point(p: Sequence[float]) -> Any:
    from geometry_msgs.msg import Point

    return Point(x=float(p[0]), y=float(p[1]), z=float(p[2]) if len(p) > 2 else 0.0)


def mission_markers(waypoints: Sequence[Sequence[float]], radii: Sequence[float], stamp: float, frame_id: str,
                    *, rectangle: Sequence[Sequence[float]] | None = None, rectangle_depth: float = 0.0,
                    active: int | None = None, leg: tuple[Sequence[float], Sequence[float]] | None = None) -> Any:
    """The mission scene as a ``visualization_msgs/MarkerArray``.

    ``waypoints``: (N, E, D) of the mission; ``radii``: each one's acceptance radius (Eq. 17);
    ``rectangle``: the coverage rectangle's four (N, E) corners (a coverage mission), drawn at
    ``rectangle_depth``; ``active``: index of the active target waypoint (highlighted);
    ``leg``: (start, target) of the active leg (highlighted). Namespaces: ``coverage``,
    ``legs``, ``active_leg``, ``acceptance``, ``labels``; ids are waypoint indices, stable, so
    that a re-sent array replaces the previous one.
    """
    from visualization_msgs.msg import Marker, MarkerArray

    arr = MarkerArray()
    if rectangle is not None:
        mk = _marker(stamp, frame_id, "coverage", 0, Marker.LINE_STRIP, _WHITE, (0.15, 0.0, 0.0))
        corners = [tuple(c[:2]) + (rectangle_depth,) for c in rectangle]
        mk.points = [_point(c) for c in corners + corners[:1]]
        arr.markers.append(mk)
    legs = _marker(stamp, frame_id, "legs", 0, Marker.LINE_LIST, _GREY, (0.08, 0.0, 0.0))
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        legs.points += [_point(a), _point(b)]
    arr.markers.append(legs)
    al = _marker(stamp, frame_id, "active_leg", 0, Marker.LINE_LIST, _ORANGE, (0.2, 0.0, 0.0))
    if leg is not None:
        al.points = [_point(leg[0]), _point(leg[1])]
    else:
        al.action = Marker.DELETE
    arr.markers.append(al)
    for i, w in enumerate(waypoints):
        r = float(radii[i])
        color = (_ORANGE[0], _ORANGE[1], _ORANGE[2], 0.6) if i == active else (_BLUE[0], _BLUE[1], _BLUE[2], 0.35)
        sph = _marker(stamp, frame_id, "acceptance", i, Marker.SPHERE, color, (2 * r, 2 * r, 2 * r))
        _pose(sph.pose, w[0], w[1], w[2], 0.0)
        arr.markers.append(sph)
        txt = _marker(stamp, frame_id, "labels", i, Marker.TEXT_VIEW_FACING, _ORANGE if i == active else _WHITE,
                      (0.0, 0.0, 1.2))
        _pose(txt.pose, w[0], w[1], float(w[2]) - r - 0.6, 0.0)   # above the sphere (z down)
        txt.text = str(i + 1)
        arr.markers.append(txt)
    return arr


def track_path(points: Sequence[Sequence[float]], stamp: float, frame_id: str) -> Any:
    """``nav_msgs/Path`` of (t, N, E, D) track points (yaw not kept: identity orientation)."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path

    path = Path()
    path.header.stamp = to_stamp(stamp)
    path.header.frame_id = frame_id
    for t, n, e, d in points:
        ps = PoseStamped()
        ps.header.stamp = to_stamp(max(0.0, float(t)))
        ps.header.frame_id = frame_id
        ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = float(n), float(e), float(d)
        ps.pose.orientation.w = 1.0
        path.poses.append(ps)
    return path


def track_path_serialized(points: Sequence[Sequence[float]], stamp: float, frame_id: str) -> Any:
    """:func:`track_path`'s message with its poses serialized at once by numpy: the same bytes
    on the wire, without 2000 ``PoseStamped`` objects built, serialized and dropped every
    second (0.6 ms instead of 13 ms a message of 2000 poses). Built that way, a full track
    raised the p99 CPU time of the control cycles around it by about 40 % (headless, the
    harbour mission twice: 117-174 us without it, 214-269 us with it, 121-157 us with this
    one; ``make soak`` ran 13x -> 16x in lockstep). The message is a
    ``nav_msgs/Path`` whose ``poses`` stay empty in this process (a subscriber receives them);
    :func:`decoded` gives the message a subscriber gets."""
    import numpy as np

    fid = frame_id.encode("utf-8")
    pts = np.array(points, dtype=np.float64).reshape(len(points), -1)[:, :4] if len(points) else np.zeros((0, 4))
    t = np.where(pts[:, 0] > 0.0, pts[:, 0], 0.0)         # max(0.0, t) of track_path (NaN too)
    fields = [("seq", "<u4"), ("secs", "<u4"), ("nsecs", "<u4"), ("frame_len", "<u4")]
    if fid:
        fields.append(("frame", f"S{len(fid)}"))
    rec = np.zeros(len(pts), dtype=np.dtype(fields + [("pose", "<f8", (7,))]))
    if len(pts):
        if not np.isfinite(t).all() or t.max() >= 2.0 ** 32:
            to_stamp(float(t[~(np.isfinite(t) & (t < 2.0 ** 32))][0]))   # ConversionError, as track_path
        secs = np.floor(t)
        nsecs = np.round((t - secs) * 1e9)                 # records.split_stamp, elementwise
        carry = nsecs >= 1e9
        secs, nsecs = np.where(carry, secs + 1.0, secs), np.where(carry, nsecs - 1e9, nsecs)
        rec["secs"], rec["nsecs"] = secs, nsecs
    rec["frame_len"] = len(fid)
    if fid:
        rec["frame"] = fid
    rec["pose"][:, 0:3] = pts[:, 1:4]
    rec["pose"][:, 6] = 1.0
    msg = _serialized_path_class()(rec.tobytes(), len(pts))
    msg.header.stamp = to_stamp(stamp)
    msg.header.frame_id = frame_id
    return msg


@functools.lru_cache(maxsize=None)
def _serialized_path_class() -> Any:
    """``nav_msgs/Path`` whose ``serialize`` writes its header and then poses serialized
    beforehand (rospy sets ``header.seq`` and then calls ``serialize``); made once."""
    import struct

    from nav_msgs.msg import Path

    head, count = struct.Struct("<3I"), struct.Struct("<I")

    class SerializedPath(Path):
        __slots__ = ("_poses_bytes", "_n_poses")

        def __init__(self, poses_bytes: bytes = b"", n_poses: int = 0) -> None:
            super().__init__()
            self._poses_bytes, self._n_poses = poses_bytes, n_poses

        @property
        def n_poses(self) -> int:
            return self._n_poses

        def serialize(self, buff: Any) -> None:
            h = self.header
            fid = h.frame_id.encode("utf-8")
            buff.write(head.pack(h.seq, h.stamp.secs, h.stamp.nsecs))
            buff.write(count.pack(len(fid)))
            buff.write(fid)
            buff.write(count.pack(self._n_poses))
            buff.write(self._poses_bytes)

    return SerializedPath


def decoded(msg: Any) -> Any:
    """The message a subscriber receives for ``msg`` (serialized, then deserialized into its
    ROS type: a :func:`track_path_serialized` message's poses become visible)."""
    import io

    buf = io.BytesIO()
    msg.serialize(buf)
    cls = type(msg).__mro__[1] if type(msg) is _serialized_path_class() else type(msg)
    return cls().deserialize(buf.getvalue())


# --------------------------------------------------------------------------- the node's part

class VizPublisher:
    """What the bridge publishes for RViz each cycle (odometry, /tf, markers, track).

    ``publisher(topic, type, queue_size=..., latch=...)`` is ``rospy.Publisher`` in the node
    (injected, so that this class is tested without a ROS master). Markers are latched and
    re-sent only when the active waypoint or leg changes; the track at most every
    ``track_period`` seconds, when it grew.
    """

    def __init__(self, publisher: Any, topics: dict, settings: VizSettings, waypoints: Sequence[Sequence[float]],
                 radii: Sequence[float], rectangle: Sequence[Sequence[float]] | None = None,
                 rectangle_depth: float = 0.0) -> None:
        from nav_msgs.msg import Odometry, Path
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import MarkerArray

        from ..gnc.track import TrackRecorder

        self.s = settings
        self.waypoints = [tuple(float(c) for c in w) for w in waypoints]
        self.radii = [float(r) for r in radii]
        self.rectangle = rectangle
        self.rectangle_depth = float(rectangle_depth)
        self.track = TrackRecorder(settings.track_spacing, settings.track_max_points, settings.track_interval)
        self.pub_odom = publisher(topics["odometry"], Odometry, queue_size=10)
        self.pub_tf = publisher(topics["tf"], TFMessage, queue_size=10)
        self.pub_markers = publisher(topics["markers"], MarkerArray, queue_size=1, latch=True)
        self.pub_track = publisher(topics["track"], Path, queue_size=1, latch=True)
        self._scene_key: Any = object()
        self._track_sent_at = -math.inf
        self._track_len_sent = -1

    @classmethod
    def for_mission(cls, publisher: Any, topics: dict, settings: VizSettings, mission: Any,
                    waypoints: Sequence[Sequence[float]]) -> "VizPublisher":
        """The bridge's view of a :class:`~g500_onshore.params.MissionSpec`: its ``waypoints``,
        their spheres of acceptance and the coverage rectangle (when it has one)."""
        from ..gnc.coverage import coverage_rectangle, mission_tolerances

        cov = mission.coverage
        radii, _ = mission_tolerances(mission)
        return cls(publisher, topics, settings, waypoints, radii,
                   rectangle=coverage_rectangle(cov) if cov is not None else None,
                   rectangle_depth=cov.depth if cov is not None else 0.0)

    def publish_cycle(self, now: float, result: Any) -> None:
        """One :class:`~g500_onshore.gnc.cycle.CycleResult`: its estimate, active waypoint and
        leg (none once the mission is done)."""
        g = result.guidance
        leg = (g.start, g.target) if g is not None and g.phase != "done" else None
        self.publish(now, result.estimate, result.progress.active_waypoint, leg)

    def publish(self, now: float, estimate: Any, active: int | None,
                leg: tuple[Sequence[float], Sequence[float]] | None) -> None:
        """One cycle: ``estimate`` (None: nothing to show yet), the active target index and leg."""
        key = (active, None if leg is None else (tuple(leg[0]), tuple(leg[1])))
        if key != self._scene_key:
            self._scene_key = key
            self.pub_markers.publish(mission_markers(self.waypoints, self.radii, now, self.s.world_frame,
                                                     rectangle=self.rectangle, rectangle_depth=self.rectangle_depth,
                                                     active=active, leg=leg))
        if estimate is None:
            return
        self.pub_odom.publish(odometry(estimate, now, self.s.world_frame, self.s.base_frame))
        self.pub_tf.publish(transform(estimate, now, self.s.world_frame, self.s.base_frame))
        self.track.add(now, estimate.north, estimate.east, estimate.depth)
        n = len(self.track.points)
        if n != self._track_len_sent and (now - self._track_sent_at >= self.s.track_period or now < self._track_sent_at):
            self._track_sent_at, self._track_len_sent = now, n
            self.pub_track.publish(track_path_serialized(self.track.points, now, self.s.world_frame))
