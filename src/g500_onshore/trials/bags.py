"""ROS 1 trial bags: writing (:class:`BagWriter`) and fast bulk reading (:func:`read_trial`).

Bag layout (SPEC section 3 and ``config/topics.yaml``; the simulator, the bridge's recording
and the tests follow it):

=====================  ==========================  ==========================================
topic key              type                        content
=====================  ==========================  ==========================================
navigation             cola2_msgs/NavSts           ``header.stamp`` = the navigation's own time;
                                                   bag (record) time = when the bridge got it
ground_truth           cola2_msgs/NavSts           the simulator's true state (sim bags only)
thruster_setpoints     cola2_msgs/Setpoints        5 values; ``header.frame_id`` = COLA2 key
mission_progress       std_msgs/String             one JSON object per control cycle
cross_track_error      std_msgs/Float64            e [m] (Eq. 16)
desired_yaw            std_msgs/Float64            psi_d [rad] (Eq. 13)
joy                    sensor_msgs/Joy             operator joystick
path                   nav_msgs/Path               the waypoints, once (x = N, y = E, z = D)
=====================  ==========================  ==========================================

Reading is built for speed: the bag's index (one record per connection per chunk) gives
every message's record offset; the records are validated and the fields the analysis needs
are gathered in bulk with NumPy at computed offsets (``NavSts`` is a fixed 144-byte block
after the header's ``frame_id``). Messages whose layout differs (another definition, odd
lengths) are deserialised one by one with a ``rosbags`` typestore built from the bag's own
connection definitions, so a foreign-but-compatible bag still reads. A bag whose index is
missing or damaged (recording killed, file cut) is scanned record by record instead; by
default that raises :class:`BagError` saying what was recovered (``recover=True`` returns it).

Times: bag times and stamps are float seconds (ROS time). Nothing here imports rospy.
"""
from __future__ import annotations

import bz2
import json
import math
import os
import struct
import sys
import time as _time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from .. import interfaces
from ..params import Topics, load_topics
from ..records import Command, JoySample, NavSample, Progress, json_safe, split_stamp

__all__ = [
    "BagError",
    "BagWriter",
    "NavSeries",
    "SetpointSeries",
    "ProgressSeries",
    "ScalarSeries",
    "JoySeries",
    "TrialData",
    "TopicInfo",
    "read_trial",
    "serialize_navsts",
    "decode_navsts",
    "TELEOP_FRAMES",
    "benchmarks",
]

#: Setpoint ``frame_id`` values COLA2's selector treats as operator teleoperation.
TELEOP_FRAMES = frozenset({"open_loop", "radio_open_loop"})

_NAVSTS = "cola2_msgs/msg/NavSts"
_SETPOINTS = "cola2_msgs/msg/Setpoints"
_STRING = "std_msgs/msg/String"
_FLOAT64 = "std_msgs/msg/Float64"
_JOY = "sensor_msgs/msg/Joy"
_PATH = "nav_msgs/msg/Path"


class BagError(ValueError):
    """A bag that cannot be used as asked: not a ROS 1 bag, truncated, corrupt, no navigation.

    ``partial`` holds the :class:`TrialData` recovered before the problem, when there is any.
    """

    def __init__(self, message: str, partial: "TrialData | None" = None) -> None:
        super().__init__(message)
        self.partial = partial


# =========================================================================== binary layouts

#: ``cola2_msgs/NavSts`` after the header (fixed layout, 144 bytes, little endian, packed).
NAVSTS_BODY = np.dtype([
    ("latitude", "<f8"), ("longitude", "<f8"), ("origin_latitude", "<f8"), ("origin_longitude", "<f8"),
    ("north", "<f8"), ("east", "<f8"), ("depth", "<f8"), ("altitude", "<f4"),
    ("u", "<f8"), ("v", "<f8"), ("w", "<f8"),
    ("roll", "<f4"), ("pitch", "<f4"), ("yaw", "<f4"),
    ("roll_rate", "<f4"), ("pitch_rate", "<f4"), ("r", "<f4"),
    ("var_north", "<f8"), ("var_east", "<f8"), ("var_depth", "<f8"),
    ("var_roll", "<f4"), ("var_pitch", "<f4"), ("var_yaw", "<f4"),
])
assert NAVSTS_BODY.itemsize == 144
_NAV_STRUCT = struct.Struct("<4d3df3d3f3f3d3f")
_HDR_STRUCT = struct.Struct("<3I")


def _stamp(t: float, what: str = "time") -> tuple[int, int]:
    """Float seconds -> (secs, nsecs) of a ROS 1 time (non-negative, finite)."""
    return split_stamp(t, what)


def _header_bytes(seq: int, stamp: float, frame_id: str) -> bytes:
    s, ns = _stamp(stamp, "header.stamp")
    fid = frame_id.encode("utf-8")
    return _HDR_STRUCT.pack(seq & 0xFFFFFFFF, s, ns) + struct.pack("<I", len(fid)) + fid


def serialize_navsts(sample: NavSample, seq: int = 0) -> bytes:
    """``cola2_msgs/NavSts`` bytes (ROS 1 wire format) of a :class:`NavSample`.

    Mapping: global_position = (latitude, longitude), origin = (origin_latitude,
    origin_longitude), position = (north, east, depth), body_velocity = (u, v, w),
    orientation = (roll, pitch, yaw), orientation_rate = (0, 0, r), position_variance and
    orientation_variance as given. Equal byte for byte to the typestore's serialisation.
    """
    s = sample
    pv, ov = s.position_variance, s.orientation_variance
    return _header_bytes(seq, s.stamp, s.frame_id) + _NAV_STRUCT.pack(
        s.latitude, s.longitude, s.origin_latitude, s.origin_longitude,
        s.north, s.east, s.depth, s.altitude, s.u, s.v, s.w,
        s.roll, s.pitch, s.yaw, 0.0, 0.0, s.r,
        pv[0], pv[1], pv[2], ov[0], ov[1], ov[2])


def _time_ns(t: float) -> int:
    s, ns = _stamp(t, "bag time")
    return s * 1_000_000_000 + ns


# =========================================================================== writing

class BagWriter:
    """Write a trial bag with the layout of the module text (a context manager).

    ``BagWriter(path, topics=None, overwrite=False, compression=None, callerid="/g500_onshore")``.
    An existing ``path`` is an error unless ``overwrite=True``. Every method takes the bag
    (record) time ``t`` in seconds; the message's ``header.stamp`` comes from the sample.
    The hot types (NavSts, Setpoints, String, Float64) are packed directly (tested equal to the
    typestore's bytes); Joy and Path go through the ``rosbags`` typestore. Leaving the ``with``
    block, also by an exception, closes the bag with its index, so what was written stays
    readable.
    """

    def __init__(self, path: str | os.PathLike[str], *, topics: Topics | None = None,
                 overwrite: bool = False, compression: str | None = None,
                 callerid: str = "/g500_onshore") -> None:
        from rosbags.rosbag1 import Writer

        self.filename = Path(path)
        if self.filename.exists():
            if not overwrite:
                raise FileExistsError(f"bag {self.filename} exists already; pass overwrite=True to replace it")
            if self.filename.is_dir():
                raise IsADirectoryError(f"bag path {self.filename} is a directory")
            self.filename.unlink()
        self.topics = topics or load_topics()
        self._writer = Writer(self.filename)
        if compression:
            if compression not in ("bz2", "lz4"):
                raise ValueError(f"compression must be None, 'bz2' or 'lz4', got {compression!r}")
            self._writer.set_compression(getattr(Writer.CompressionFormat, compression.upper()))
        self._store = interfaces.typestore()
        self._callerid = callerid
        self._conns: dict[tuple[str, str], Any] = {}
        self._seq: dict[str, int] = {}
        self._open = False
        self.count = 0

    # -- context management
    def open(self) -> "BagWriter":
        if not self._open:
            self._writer.open()
            self._open = True
        return self

    def close(self) -> None:
        if self._open:
            self._open = False
            self._writer.close()

    def __enter__(self) -> "BagWriter":
        return self.open()

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # -- plumbing
    def _conn(self, topic: str, msgtype: str, latching: int | None = None) -> Any:
        key = (topic, msgtype)
        c = self._conns.get(key)
        if c is None:
            if not self._open:
                raise RuntimeError("BagWriter is not open (use it in a 'with' block or call open())")
            c = self._writer.add_connection(topic, msgtype, typestore=self._store,
                                            callerid=self._callerid, latching=latching)
            self._conns[key] = c
        return c

    def _next_seq(self, topic: str) -> int:
        s = self._seq.get(topic, 0)
        self._seq[topic] = s + 1
        return s

    def write_raw(self, topic: str, msgtype: str, t: float, data: bytes, latching: int | None = None) -> None:
        """Write already serialised bytes of ``msgtype`` (rosbags name) on ``topic`` at time ``t``."""
        self._writer.write(self._conn(topic, msgtype, latching), _time_ns(t), data)
        self.count += 1

    def write_msg(self, topic: str, msgtype: str, t: float, msg: Any, latching: int | None = None) -> None:
        """Serialise a typestore message object with the typestore and write it."""
        self.write_raw(topic, msgtype, t, self._store.serialize_ros1(msg, msgtype), latching)

    # -- the layout's streams
    def nav(self, t: float, sample: NavSample, topic: str | None = None) -> None:
        """A ``cola2_msgs/NavSts`` (default topic: navigation) received at bag time ``t``."""
        topic = topic or self.topics.navigation
        self.write_raw(topic, _NAVSTS, t, serialize_navsts(sample, self._next_seq(topic)))

    def ground_truth(self, t: float, sample: NavSample) -> None:
        """The simulator's true state as ``cola2_msgs/NavSts`` on the ground_truth topic."""
        self.nav(t, sample, self.topics.ground_truth)

    def setpoints(self, t: float, cmd: Command, topic: str | None = None) -> None:
        """``cola2_msgs/Setpoints``: stamp = ``cmd.stamp``, frame_id = ``cmd.frame_id``."""
        topic = topic or self.topics.thruster_setpoints
        vals = [float(v) for v in cmd.setpoints]
        data = (_header_bytes(self._next_seq(topic), cmd.stamp, cmd.frame_id)
                + struct.pack(f"<I{len(vals)}d", len(vals), *vals))
        self.write_raw(topic, _SETPOINTS, t, data)

    def string(self, topic: str, t: float, text: str) -> None:
        """A ``std_msgs/String``."""
        b = text.encode("utf-8")
        self.write_raw(topic, _STRING, t, struct.pack("<I", len(b)) + b)

    def mission(self, t: float, spec: Any) -> None:
        """The mission flown (a :class:`~g500_onshore.params.MissionSpec`), latched
        ``std_msgs/String`` JSON on the mission topic: ``g500 analyse`` reads it back."""
        from ..params import mission_to_mapping

        b = json.dumps(mission_to_mapping(spec), separators=(",", ":")).encode("utf-8")
        self.write_raw(self.topics.mission, _STRING, t, struct.pack("<I", len(b)) + b, latching=1)

    def progress(self, t: float, record: Progress | Mapping[str, Any]) -> None:
        """One mission-progress record (``std_msgs/String``, strict JSON) on mission_progress."""
        text = (record.to_json() if isinstance(record, Progress)
                else json.dumps(json_safe(record), separators=(",", ":"), allow_nan=False))
        self.string(self.topics.mission_progress, t, text)

    def float64(self, topic: str, t: float, value: float) -> None:
        """A ``std_msgs/Float64`` (topic may be a :class:`Topics` key such as ``"desired_yaw"``)."""
        topic = getattr(self.topics, topic, topic) if not topic.startswith("/") else topic
        self.write_raw(topic, _FLOAT64, t, struct.pack("<d", float(value)))

    def joy(self, t: float, sample: JoySample, topic: str | None = None) -> None:
        """A ``sensor_msgs/Joy`` with header.stamp = ``sample.stamp``."""
        topic = topic or self.topics.joy
        T = self._store.types
        s, ns = _stamp(sample.stamp, "joy stamp")
        msg = T[_JOY](T["std_msgs/msg/Header"](self._next_seq(topic), T["builtin_interfaces/msg/Time"](s, ns), ""),
                      np.asarray(sample.axes, dtype=np.float32), np.asarray(sample.buttons, dtype=np.int32))
        self.write_msg(topic, _JOY, t, msg)

    def path(self, t: float, waypoints: Sequence[Sequence[float]], frame_id: str = "world_ned",
             topic: str | None = None) -> None:
        """``nav_msgs/Path`` of the waypoints (pose.position x = N, y = E, z = D), latched."""
        topic = topic or self.topics.path
        T = self._store.types
        s, ns = _stamp(t, "path time")
        stamp = T["builtin_interfaces/msg/Time"](s, ns)
        hdr = T["std_msgs/msg/Header"](0, stamp, frame_id)
        poses = []
        for w in waypoints:
            n, e, d = (float(v) for v in w)
            poses.append(T["geometry_msgs/msg/PoseStamped"](
                hdr, T["geometry_msgs/msg/Pose"](T["geometry_msgs/msg/Point"](n, e, d),
                                                 T["geometry_msgs/msg/Quaternion"](0.0, 0.0, 0.0, 1.0))))
        self.write_msg(topic, _PATH, t, T[_PATH](hdr, poses), latching=1)


# =========================================================================== data records

_NAV_COLUMNS = ("t", "stamp", "north", "east", "depth", "yaw", "u", "v", "w", "r", "altitude",
                "latitude", "longitude", "roll", "pitch")


@dataclass
class NavSeries:
    """A NavSts stream as arrays (one element per message, in bag-time order).

    ``t``: bag (record) time [s]; ``stamp``: header.stamp [s]; position [m]; angles [rad];
    velocities [m/s, rad/s]. ``var_north``... hold position_variance when present.
    """

    t: np.ndarray
    stamp: np.ndarray
    north: np.ndarray
    east: np.ndarray
    depth: np.ndarray
    yaw: np.ndarray
    u: np.ndarray
    v: np.ndarray
    w: np.ndarray
    r: np.ndarray
    altitude: np.ndarray
    latitude: np.ndarray
    longitude: np.ndarray
    roll: np.ndarray
    pitch: np.ndarray
    var_north: np.ndarray | None = None
    var_east: np.ndarray | None = None
    var_depth: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @classmethod
    def empty(cls) -> "NavSeries":
        z = np.zeros(0)
        return cls(*([z] * len(_NAV_COLUMNS)))

    def sample(self, i: int) -> NavSample:
        """Message ``i`` as a :class:`NavSample`."""
        pv = (0.0, 0.0, 0.0)
        if self.var_north is not None:
            pv = (float(self.var_north[i]), float(self.var_east[i]), float(self.var_depth[i]))  # type: ignore[index]
        return NavSample(stamp=float(self.stamp[i]), north=float(self.north[i]), east=float(self.east[i]),
                         depth=float(self.depth[i]), yaw=float(self.yaw[i]), u=float(self.u[i]),
                         v=float(self.v[i]), w=float(self.w[i]), r=float(self.r[i]),
                         altitude=float(self.altitude[i]), latitude=float(self.latitude[i]),
                         longitude=float(self.longitude[i]), roll=float(self.roll[i]),
                         pitch=float(self.pitch[i]), position_variance=pv)

    @classmethod
    def from_samples(cls, t: Sequence[float], samples: Sequence[NavSample]) -> "NavSeries":
        """Arrays from bag times and :class:`NavSample` records (for tests and simulators)."""
        a = lambda f: np.array([getattr(s, f) for s in samples], dtype=float)  # noqa: E731
        return cls(np.asarray(t, dtype=float), a("stamp"), a("north"), a("east"), a("depth"), a("yaw"),
                   a("u"), a("v"), a("w"), a("r"), a("altitude"), a("latitude"), a("longitude"),
                   a("roll"), a("pitch"),
                   np.array([s.position_variance[0] for s in samples], dtype=float),
                   np.array([s.position_variance[1] for s in samples], dtype=float),
                   np.array([s.position_variance[2] for s in samples], dtype=float))


@dataclass
class SetpointSeries:
    """Thruster setpoints: bag time, stamp, values ``(n, k)`` (NaN-padded), frame_id per message."""

    t: np.ndarray
    stamp: np.ndarray
    values: np.ndarray
    frame_id: np.ndarray  # dtype object (str)

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class ProgressSeries:
    """Mission progress records (:class:`~g500_onshore.records.Progress`) as columns
    (``t`` = bag time, ``stamp`` = the record's "t").

    Missing keys become NaN / "" / False; ``source`` / ``mission_state`` follow
    :meth:`Progress.labels` (old records' ``mode`` included). ``records`` keeps the decoded dicts.
    """

    t: np.ndarray
    stamp: np.ndarray
    segment: np.ndarray
    active_waypoint: np.ndarray
    n_waypoints: np.ndarray
    start: np.ndarray      # (n, 3)
    target: np.ndarray     # (n, 3)
    phase: np.ndarray      # object (str)
    source: np.ndarray     # object (str): who drove (Driver)
    mission_state: np.ndarray  # object (str): MissionState
    reason: np.ndarray     # object (str)
    cross_track: np.ndarray
    psi_d: np.ndarray
    saturated: np.ndarray  # bool
    records: list[dict] = field(default_factory=list, repr=False)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @classmethod
    def from_records(cls, t: Sequence[float], records: Sequence[Mapping[str, Any]]) -> "ProgressSeries":
        n = len(records)

        def num(key: str) -> np.ndarray:
            out = np.full(n, np.nan)
            for i, r in enumerate(records):
                v = r.get(key)
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    out[i] = v
            return out

        def vec(key: str) -> np.ndarray:
            out = np.full((n, 3), np.nan)
            for i, r in enumerate(records):
                v = r.get(key)
                if isinstance(v, (list, tuple)) and len(v) == 3:
                    try:
                        out[i] = [float(x) if x is not None else np.nan for x in v]
                    except (TypeError, ValueError):
                        pass
            return out

        def txt(key: str) -> np.ndarray:
            return np.array([str(r.get(key, "") or "") for r in records], dtype=object)

        labels = [Progress.labels(r) for r in records]
        return cls(np.asarray(t, dtype=float), num("t"), num("segment"), num("active_waypoint"),
                   num("n_waypoints"), vec("start"), vec("target"), txt("phase"),
                   np.array([s.value for s, _, _ in labels], dtype=object),
                   np.array([m.value for _, m, _ in labels], dtype=object),
                   txt("reason"), num("cross_track"), num("psi_d"),
                   np.array([bool(r.get("saturated", False)) for r in records], dtype=bool),
                   [dict(r) for r in records])


@dataclass
class ScalarSeries:
    """A ``std_msgs/Float64`` stream: bag time and value."""

    t: np.ndarray
    value: np.ndarray

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class JoySeries:
    """Joystick: bag time, stamp, axes ``(n, a)`` and buttons ``(n, b)`` (NaN/-1 padded)."""

    t: np.ndarray
    stamp: np.ndarray
    axes: np.ndarray
    buttons: np.ndarray

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass(frozen=True)
class TopicInfo:
    """One topic of a bag: type (rosbags name), message count, md5sum of its definition."""

    topic: str
    msgtype: str
    count: int
    md5sum: str


@dataclass
class TrialData:
    """Everything :func:`read_trial` reads from a trial bag (None: the stream is absent)."""

    navigation: NavSeries
    ground_truth: NavSeries | None = None
    setpoints: SetpointSeries | None = None
    progress: ProgressSeries | None = None
    cross_track: ScalarSeries | None = None
    desired_yaw: ScalarSeries | None = None
    joy: JoySeries | None = None
    waypoints: np.ndarray | None = None   # (k, 3) N, E, D from the path topic
    mission_json: str | None = None        # the mission topic's last message (JSON), if any
    path: str = ""
    navigation_topic: str = ""
    topics: dict[str, TopicInfo] = field(default_factory=dict)
    messages: int = 0
    recovered: bool = False
    warnings: list[str] = field(default_factory=list)


# =========================================================================== raw bag parsing

_OP_MSGDATA, _OP_BAGHEADER, _OP_IDXDATA, _OP_CHUNK, _OP_CHUNK_INFO, _OP_CONNECTION = 2, 3, 4, 5, 6, 7
_MAGIC = b"#ROSBAG V2.0\n"
_IDX_DT = np.dtype([("sec", "<u4"), ("nsec", "<u4"), ("off", "<u4")])
_U32 = struct.Struct("<I")


class _Corrupt(Exception):
    """Internal: a record cannot be parsed at ``pos``."""

    def __init__(self, what: str, pos: int) -> None:
        super().__init__(f"{what} at byte {pos}")
        self.what, self.pos = what, pos


def _read_header(raw: bytes, pos: int, end: int) -> tuple[dict[str, bytes], int]:
    """Parse a record header at ``pos``; return (fields, position after the header)."""
    if pos + 4 > end:
        raise _Corrupt("record header cut off", pos)
    (hl,) = _U32.unpack_from(raw, pos)
    p, hend = pos + 4, pos + 4 + hl
    if hend > end or hl > 1 << 26:
        raise _Corrupt(f"record header of {hl} bytes runs past the end", pos)
    out: dict[str, bytes] = {}
    while p < hend:
        if p + 4 > hend:
            raise _Corrupt("header field cut off", p)
        (fl,) = _U32.unpack_from(raw, p)
        if p + 4 + fl > hend:
            raise _Corrupt("header field runs past its header", p)
        name, eq, val = raw[p + 4:p + 4 + fl].partition(b"=")
        if not eq:
            raise _Corrupt("header field without '='", p)
        out[name.decode("latin-1")] = val
        p += 4 + fl
    return out, hend


def _hu32(h: Mapping[str, bytes], k: str, pos: int) -> int:
    v = h.get(k)
    if v is None or len(v) != 4:
        raise _Corrupt(f"record lacks a 4-byte '{k}' field", pos)
    return _U32.unpack(v)[0]


def _hop(h: Mapping[str, bytes], pos: int) -> int:
    v = h.get("op")
    if v is None or len(v) != 1:
        raise _Corrupt("record has no 'op' field", pos)
    return v[0]


@dataclass
class _Conn:
    cid: int
    topic: str
    msgtype: str   # rosbags name pkg/msg/Type
    md5sum: str
    msgdef: str


@dataclass
class _Raw:
    """A parsed bag: connections and per-connection message arrays into ``buf``."""

    buf: np.ndarray                 # uint8 view of the (possibly extended) bytes
    raw: bytes
    conns: dict[int, _Conn]
    times: dict[int, list[np.ndarray]]
    starts: dict[int, list[np.ndarray]]
    lengths: dict[int, list[np.ndarray]]
    problem: str = ""               # non-empty: truncated/damaged, what and where
    bytes_read: int = 0


def _parse_conn(raw: bytes, pos: int, end: int) -> tuple[_Conn, int]:
    h, p = _read_header(raw, pos, end)
    if _hop(h, pos) != _OP_CONNECTION:
        raise _Corrupt("expected a connection record", pos)
    cid = _hu32(h, "conn", pos)
    topic = h.get("topic", b"").decode("utf-8", "replace")
    (dl,) = _U32.unpack_from(raw, p) if p + 4 <= end else (None,)
    if dl is None or p + 4 + dl > end:
        raise _Corrupt("connection record cut off", pos)
    d, _ = _read_header(raw, p, end)
    typ = d.get("type", b"").decode("utf-8", "replace")
    pkg, _, name = typ.partition("/")
    msgtype = f"{pkg}/msg/{name}" if name and "/msg/" not in typ else typ
    return (_Conn(cid, topic, msgtype, d.get("md5sum", b"").decode("latin-1"),
                  d.get("message_definition", b"").decode("utf-8", "replace")), p + 4 + dl)


def _decompress(compression: str, data: bytes, pos: int) -> bytes:
    if compression == "bz2":
        return bz2.decompress(data)
    if compression == "lz4":
        import lz4.frame

        return lz4.frame.decompress(data)
    raise _Corrupt(f"unsupported chunk compression {compression!r}", pos)


def _u32_at(buf: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Little-endian uint32 at each byte offset of ``idx`` (bounds checked by the caller)."""
    return np.ascontiguousarray(buf[idx[:, None] + np.arange(4)]).view("<u4").ravel().astype(np.int64)


def _gather(buf: np.ndarray, idx: np.ndarray, nbytes: int) -> np.ndarray:
    return np.ascontiguousarray(buf[idx[:, None] + np.arange(nbytes)])


def _parse_indexed(raw: bytes, index_pos: int, conn_count: int, chunk_count: int, bar: Any) -> _Raw:
    """Read a bag through its index: connections, chunk infos, per-chunk index records."""
    end = len(raw)
    conns: dict[int, _Conn] = {}
    pos = index_pos
    for _ in range(conn_count):
        c, pos = _parse_conn(raw, pos, end)
        conns[c.cid] = c
    chunk_infos: list[tuple[int, int]] = []
    for _ in range(chunk_count):
        h, p = _read_header(raw, pos, end)
        if _hop(h, pos) != _OP_CHUNK_INFO:
            raise _Corrupt("expected a chunk-info record", pos)
        chunk_pos = struct.unpack("<Q", h["chunk_pos"])[0]
        ncon = _hu32(h, "count", pos)
        (dl,) = _U32.unpack_from(raw, p)
        chunk_infos.append((chunk_pos, ncon))
        pos = p + 4 + dl
        if pos > end:
            raise _Corrupt("chunk-info record cut off", pos)
    extra: list[bytes] = []
    ext_len = end
    times: dict[int, list[np.ndarray]] = {c: [] for c in conns}
    starts: dict[int, list[np.ndarray]] = {c: [] for c in conns}
    lengths: dict[int, list[np.ndarray]] = {c: [] for c in conns}
    pending: list[tuple[int, np.ndarray, int, int]] = []  # (cid, idx rows, base, chunk end)
    for chunk_pos, ncon in chunk_infos:
        h, p = _read_header(raw, chunk_pos, end)
        if _hop(h, chunk_pos) != _OP_CHUNK:
            raise _Corrupt("expected a chunk record", chunk_pos)
        comp = h.get("compression", b"none").decode("latin-1")
        (dl,) = _U32.unpack_from(raw, p)
        dpos = p + 4
        if dpos + dl > end:
            raise _Corrupt("chunk runs past the end of the file", chunk_pos)
        if comp == "none":
            base, cend = dpos, dpos + dl
        else:
            data = _decompress(comp, raw[dpos:dpos + dl], chunk_pos)
            base, cend = ext_len, ext_len + len(data)
            extra.append(data)
            ext_len += len(data)
        pos = dpos + dl
        for _ in range(ncon):
            ih, ip = _read_header(raw, pos, end)
            if _hop(ih, pos) != _OP_IDXDATA:
                raise _Corrupt("expected an index-data record", pos)
            cid = _hu32(ih, "conn", pos)
            count = _hu32(ih, "count", pos)
            (il,) = _U32.unpack_from(raw, ip)
            if il != 12 * count or ip + 4 + il > end:
                raise _Corrupt("index-data record has a wrong size", pos)
            rows = np.frombuffer(raw, dtype=_IDX_DT, count=count, offset=ip + 4)
            pending.append((cid, rows, base, cend))
            pos = ip + 4 + il
        if bar is not None:
            bar.update(sum(len(x[1]) for x in pending[-ncon:]) if ncon else 0)
    if extra:
        raw = raw + b"".join(extra)
    buf = np.frombuffer(raw, dtype=np.uint8)
    for cid, rows, base, cend in pending:
        if cid not in conns:
            raise _Corrupt(f"index refers to unknown connection {cid}", index_pos)
        t = rows["sec"].astype(np.int64) * 1_000_000_000 + rows["nsec"].astype(np.int64)
        rec = base + rows["off"].astype(np.int64)
        s, ln, bad = _locate(raw, buf, rec, cend)
        if bad.any():
            # Slow path: a record the bulk check did not accept (e.g. a connection record at the
            # indexed offset, written by some recorders before a connection's first message).
            for j in np.flatnonzero(bad):
                s[j], ln[j] = _walk_to_msgdata(raw, int(rec[j]), cend, cid)
        times[cid].append(t)
        starts[cid].append(s)
        lengths[cid].append(ln)
    return _Raw(buf, raw, conns, times, starts, lengths, "", end)


def _locate(raw: bytes, buf: np.ndarray, rec: np.ndarray, cend: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Data start/length of message-data records at ``rec``; ``bad`` marks records to walk."""
    n = rec.shape[0]
    s = np.zeros(n, dtype=np.int64)
    ln = np.zeros(n, dtype=np.int64)
    bad = np.ones(n, dtype=bool)
    if n == 0:
        return s, ln, bad[:0]
    ok = rec + 4 <= cend
    hl = np.zeros(n, dtype=np.int64)
    hl[ok] = _u32_at(buf, rec[ok])
    # Learn the op-field position from one record of the most common header length.
    vals, counts = np.unique(hl[ok], return_counts=True)
    if vals.size:
        common = int(vals[np.argmax(counts)])
        j = int(np.flatnonzero(ok & (hl == common))[0])
        try:
            h, _ = _read_header(raw, int(rec[j]), cend)
            op_ok = _hop(h, int(rec[j])) == _OP_MSGDATA
        except _Corrupt:
            op_ok = False
        if op_ok:
            hdr = raw[int(rec[j]) + 4:int(rec[j]) + 4 + common]
            op_off = hdr.find(b"op=\x02") + 3
            sel = ok & (hl == common) & (rec + 8 + common <= cend)
            sel_idx = np.flatnonzero(sel)
            good = buf[rec[sel_idx] + 4 + op_off] == _OP_MSGDATA
            sel_idx = sel_idx[good]
            dl = _u32_at(buf, rec[sel_idx] + 4 + common)
            st = rec[sel_idx] + 8 + common
            fit = st + dl <= cend
            sel_idx, dl, st = sel_idx[fit], dl[fit], st[fit]
            s[sel_idx], ln[sel_idx] = st, dl
            bad[sel_idx] = False
    return s, ln, bad


def _walk_to_msgdata(raw: bytes, pos: int, cend: int, cid: int) -> tuple[int, int]:
    """Skip connection records from ``pos`` to the message-data record of ``cid``."""
    for _ in range(64):
        h, p = _read_header(raw, pos, cend)
        op = _hop(h, pos)
        if p + 4 > cend:
            raise _Corrupt("record cut off", pos)
        (dl,) = _U32.unpack_from(raw, p)
        if p + 4 + dl > cend:
            raise _Corrupt("message data runs past its chunk", pos)
        if op == _OP_MSGDATA:
            if _hu32(h, "conn", pos) != cid:
                raise _Corrupt("index points at a message of another connection", pos)
            return p + 4, dl
        if op != _OP_CONNECTION:
            raise _Corrupt(f"index points at a record of type {op}, not message data", pos)
        pos = p + 4 + dl
    raise _Corrupt("no message data after connection records", pos)


def _scan(raw: bytes, problem: str, bar: Any) -> _Raw:
    """Recover a bag without a usable index: walk every record from the start, in order."""
    end = len(raw)
    conns: dict[int, _Conn] = {}
    msgs: dict[int, list[tuple[int, int, int]]] = {}
    extra: list[bytes] = []
    ext_len = end
    pos = len(_MAGIC)
    stop = ""
    last_good = pos

    def walk(data_raw: bytes, p: int, dend: int, base_shift: int) -> tuple[int, str]:
        """Records inside a chunk; returns (last good position, problem or '')."""
        while p < dend:
            try:
                h, hp = _read_header(data_raw, p, dend)
                op = _hop(h, p)
                if hp + 4 > dend:
                    raise _Corrupt("record cut off", p)
                (dl,) = _U32.unpack_from(data_raw, hp)
                if hp + 4 + dl > dend:
                    raise _Corrupt("record data cut off", p)
                if op == _OP_CONNECTION:
                    c, _ = _parse_conn(data_raw, p, dend)
                    conns.setdefault(c.cid, c)
                elif op == _OP_MSGDATA:
                    cid = _hu32(h, "conn", p)
                    tv = h.get("time", b"")
                    if len(tv) != 8:
                        raise _Corrupt("message record without a time", p)
                    sec, nsec = struct.unpack("<II", tv)
                    msgs.setdefault(cid, []).append((sec * 1_000_000_000 + nsec, hp + 4 + base_shift, dl))
                p = hp + 4 + dl
            except _Corrupt as exc:
                return p, exc.args[0]
        return p, ""

    while pos < end:
        try:
            h, hp = _read_header(raw, pos, end)
            op = _hop(h, pos)
            if hp + 4 > end:
                raise _Corrupt("record cut off", pos)
            (dl,) = _U32.unpack_from(raw, hp)
            dpos = hp + 4
            if op == _OP_CHUNK:
                comp = h.get("compression", b"none").decode("latin-1")
                if dpos + dl > end:
                    if comp != "none":
                        raise _Corrupt(f"{comp}-compressed chunk cut off", pos)
                    _, why = walk(raw, dpos, end, 0)
                    stop = f"last chunk cut off at byte {end} ({why or 'incomplete'})"
                    last_good = end
                    break
                if comp == "none":
                    _, why = walk(raw, dpos, dpos + dl, 0)
                else:
                    data = _decompress(comp, raw[dpos:dpos + dl], pos)
                    _, why = walk(data, 0, len(data), ext_len)
                    extra.append(data)
                    ext_len += len(data)
                if why:
                    stop = f"chunk at byte {pos} is damaged ({why})"
                    break
            elif op == _OP_CONNECTION:
                c, _ = _parse_conn(raw, pos, end)
                conns.setdefault(c.cid, c)
            elif op not in (_OP_BAGHEADER, _OP_IDXDATA, _OP_CHUNK_INFO, _OP_MSGDATA):
                raise _Corrupt(f"unknown record type {op}", pos)
            if dpos + dl > end:
                raise _Corrupt("record data cut off", pos)
            pos = dpos + dl
            last_good = pos
            if bar is not None:
                bar.update(0)
        except _Corrupt as exc:
            stop = f"{exc.args[0]}"
            break
    if extra:
        raw = raw + b"".join(extra)
    buf = np.frombuffer(raw, dtype=np.uint8)
    times = {c: [np.array([m[0] for m in v], dtype=np.int64)] for c, v in msgs.items()}
    starts = {c: [np.array([m[1] for m in v], dtype=np.int64)] for c, v in msgs.items()}
    lengths = {c: [np.array([m[2] for m in v], dtype=np.int64)] for c, v in msgs.items()}
    for c in list(msgs):
        if c not in conns:  # messages of a connection whose record was lost
            conns[c] = _Conn(c, f"<unknown connection {c}>", "", "", "")
    full = f"{problem}; {stop}" if stop else problem
    return _Raw(buf, raw, conns, times, starts, lengths, full, last_good)


def _open_raw(path: Path, bar_factory: Any) -> _Raw:
    if path.is_dir():
        if any(path.glob("*.db3")) or any(path.glob("*.mcap")) or (path / "metadata.yaml").exists():
            raise BagError(f"{path} is a ROS 2 bag folder; g500 reads ROS 1 bags (.bag)")
        raise BagError(f"{path} is a directory, not a ROS 1 bag")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise BagError(f"cannot read bag {path}: {exc.strerror or exc}") from exc
    if not raw:
        raise BagError(f"{path} is empty (0 bytes), not a ROS 1 bag")
    if not raw.startswith(_MAGIC):
        head = raw[:16]
        hint = ""
        if head.startswith(b"SQLite format 3"):
            hint = " (it is an SQLite file: a ROS 2 .db3 bag?)"
        elif head.startswith(b"\x89MCAP"):
            hint = " (it is an MCAP file: a ROS 2 bag?)"
        elif head.startswith(b"#ROSBAG"):
            hint = f" (ROS bag version {head[7:12].decode('latin-1', 'replace').strip()!r}; only V2.0 is supported)"
        raise BagError(f"{path} is not a ROS 1 bag: it starts with {head!r}, expected {_MAGIC!r}{hint}")
    try:
        h, _ = _read_header(raw, len(_MAGIC), len(raw))
        if _hop(h, len(_MAGIC)) != _OP_BAGHEADER:
            raise _Corrupt("first record is not the bag header", len(_MAGIC))
        index_pos = struct.unpack("<Q", h["index_pos"])[0]
        conn_count = _hu32(h, "conn_count", len(_MAGIC))
        chunk_count = _hu32(h, "chunk_count", len(_MAGIC))
    except (_Corrupt, KeyError, struct.error) as exc:
        raise BagError(f"{path} has a damaged bag header ({exc}); cannot read it") from None
    if index_pos == 0:
        problem = "bag is not indexed (the recording was not closed: recorder killed or still running)"
    elif index_pos >= len(raw):
        problem = (f"bag is truncated: its index should start at byte {index_pos} but the file "
                   f"has only {len(raw)} bytes")
    else:
        bar = bar_factory()
        try:
            return _parse_indexed(raw, index_pos, conn_count, chunk_count, bar)
        except (_Corrupt, struct.error, KeyError, OSError, ValueError) as exc:
            problem = f"bag index or chunks are damaged ({exc})"
        finally:
            if bar is not None:
                bar.close()
    return _scan(raw, problem, None)


# =========================================================================== decoding

def _typestore_for(conn: _Conn) -> Any:
    """A typestore that knows ``conn``'s type: ours when the md5 agrees, else the bag's own."""
    store = interfaces.typestore()
    try:
        if conn.msgtype in store.types and store.generate_msgdef(conn.msgtype, ros_version=1)[1] == conn.md5sum:
            return store
    except Exception:  # noqa: BLE001 - fall through to the bag's definition
        pass
    if not conn.msgdef:
        raise BagError(f"topic {conn.topic}: type {conn.msgtype} has no definition in the bag and "
                       f"differs from the shipped one")
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    own = get_typestore(Stores.ROS1_NOETIC)
    try:
        own.register(get_types_from_msg(conn.msgdef, conn.msgtype))
    except Exception as exc:  # noqa: BLE001
        raise BagError(f"topic {conn.topic}: cannot use the bag's definition of {conn.msgtype}: {exc}") from exc
    return own


def _stamps(buf: np.ndarray, start: np.ndarray) -> np.ndarray:
    hdr = _gather(buf, start + 4, 8).view("<u4")
    return hdr[:, 0].astype(np.float64) + hdr[:, 1].astype(np.float64) * 1e-9


def _strings_at(buf: np.ndarray, start: np.ndarray, length: np.ndarray) -> np.ndarray:
    """Decode byte strings buf[start:start+length] in bulk (by distinct length)."""
    out = np.empty(start.shape[0], dtype=object)
    for L in np.unique(length):
        sel = np.flatnonzero(length == L)
        if L == 0:
            out[sel] = ""
            continue
        rows = _gather(buf, start[sel], int(L)).view(f"S{int(L)}").ravel()
        uniq, inv = np.unique(rows, return_inverse=True)
        dec = np.array([u.decode("utf-8", "replace") for u in uniq], dtype=object)
        out[sel] = dec[inv.ravel()]
    return out


def _attr(msg: Any, path: str, default: float = np.nan) -> float:
    for part in path.split("."):
        msg = getattr(msg, part, None)
        if msg is None:
            return default
    try:
        return float(msg)
    except (TypeError, ValueError):
        return default


_NAV_PATHS = {
    "north": "position.north", "east": "position.east", "depth": "position.depth", "yaw": "orientation.yaw",
    "u": "body_velocity.x", "v": "body_velocity.y", "w": "body_velocity.z", "r": "orientation_rate.yaw",
    "altitude": "altitude", "latitude": "global_position.latitude", "longitude": "global_position.longitude",
    "roll": "orientation.roll", "pitch": "orientation.pitch", "var_north": "position_variance.north",
    "var_east": "position_variance.east", "var_depth": "position_variance.depth",
}


def decode_navsts(buf: np.ndarray, start: np.ndarray, length: np.ndarray, t: np.ndarray,
                  conn: _Conn | None = None, raw: bytes | None = None) -> NavSeries:
    """NavSts messages at ``start``/``length`` in ``buf`` -> :class:`NavSeries` (bulk).

    Messages with the standard layout (``16 + len(frame_id) + 144`` bytes, and a definition
    whose md5 equals the shipped ``cola2_msgs/NavSts``) are gathered with NumPy; any other is
    deserialised with a typestore (the bag's own definition) and its fields looked up by name.
    """
    n = start.shape[0]
    cols = {k: np.full(n, np.nan) for k in _NAV_COLUMNS[2:] + ("var_north", "var_east", "var_depth")}
    stamp = np.full(n, np.nan)
    std_md5 = interfaces.msg_definition("NavSts")[1]
    fast_ok = conn is None or conn.md5sum in ("", std_md5)
    fast = np.zeros(n, dtype=bool)
    if n and fast_ok:
        okh = length >= 16
        fid = np.zeros(n, dtype=np.int64)
        fid[okh] = _u32_at(buf, start[okh] + 12)
        fast = okh & (length == 16 + fid + 144)
        idx = np.flatnonzero(fast)
        if idx.size:
            body = _gather(buf, start[idx] + 16 + fid[idx], 144).view(NAVSTS_BODY).ravel()
            for k in cols:
                cols[k][idx] = body[k]
            stamp[idx] = _stamps(buf, start[idx])
    slow = np.flatnonzero(~fast)
    if slow.size:
        store = _typestore_for(conn) if conn is not None else interfaces.typestore()
        typ = conn.msgtype if conn is not None else _NAVSTS
        rawb = raw if raw is not None else buf.tobytes()
        for j in slow:
            s, L = int(start[j]), int(length[j])
            try:
                m = store.deserialize_ros1(rawb[s:s + L], typ)
            except Exception as exc:  # noqa: BLE001
                where = f"topic {conn.topic}, " if conn is not None else ""
                raise BagError(f"{where}message {j} (bag time {t[j]:.3f} s) cannot be decoded as {typ}: {exc}") from None
            for k, pth in _NAV_PATHS.items():
                cols[k][j] = _attr(m, pth, 0.0 if k.startswith("var_") else np.nan)
            hs = getattr(getattr(m, "header", None), "stamp", None)
            stamp[j] = (hs.sec + hs.nanosec * 1e-9) if hs is not None else t[j]
    return NavSeries(t, stamp, cols["north"], cols["east"], cols["depth"], cols["yaw"], cols["u"], cols["v"],
                     cols["w"], cols["r"], cols["altitude"], cols["latitude"], cols["longitude"], cols["roll"],
                     cols["pitch"], cols["var_north"], cols["var_east"], cols["var_depth"])


def _decode_setpoints(buf: np.ndarray, raw: bytes, start: np.ndarray, length: np.ndarray, t: np.ndarray,
                      conn: _Conn) -> SetpointSeries:
    n = start.shape[0]
    std_md5 = interfaces.msg_definition("Setpoints")[1]
    fid = np.zeros(n, dtype=np.int64)
    cnt = np.full(n, -1, dtype=np.int64)
    fast = np.zeros(n, dtype=bool)
    if n and conn.md5sum in ("", std_md5):
        okh = length >= 20
        fid[okh] = _u32_at(buf, start[okh] + 12)
        ok2 = okh & (length >= 20 + fid)
        cnt[ok2] = _u32_at(buf, start[ok2] + 16 + fid[ok2])
        fast = ok2 & (length == 20 + fid + 8 * cnt)
    width = int(cnt[fast].max()) if fast.any() else 0
    vals_list: dict[int, np.ndarray] = {}
    frames = np.empty(n, dtype=object)
    stamp = np.full(n, np.nan)
    idx = np.flatnonzero(fast)
    if idx.size:
        stamp[idx] = _stamps(buf, start[idx])
        frames[idx] = _strings_at(buf, start[idx] + 16, fid[idx])
        for c in np.unique(cnt[idx]):
            sel = idx[cnt[idx] == c]
            if c:
                vals_list[int(c)] = sel
    slow = np.flatnonzero(~fast)
    slow_vals: dict[int, np.ndarray] = {}
    if slow.size:
        store = _typestore_for(conn)
        for j in slow:
            s, L = int(start[j]), int(length[j])
            try:
                m = store.deserialize_ros1(raw[s:s + L], conn.msgtype)
            except Exception as exc:  # noqa: BLE001
                raise BagError(f"topic {conn.topic}: message {j} (bag time {t[j]:.3f} s) cannot be decoded as "
                               f"{conn.msgtype}: {exc}") from None
            v = np.asarray(getattr(m, "setpoints", []), dtype=float).ravel()
            slow_vals[int(j)] = v
            width = max(width, v.size)
            hdr = getattr(m, "header", None)
            stamp[j] = hdr.stamp.sec + hdr.stamp.nanosec * 1e-9 if hdr is not None else t[j]
            frames[j] = hdr.frame_id if hdr is not None else ""
    values = np.full((n, width), np.nan)
    for c, sel in vals_list.items():
        base = start[sel] + 20 + fid[sel]
        values[sel, :c] = _gather(buf, base, 8 * c).view("<f8").reshape(-1, c)
    for j, v in slow_vals.items():
        values[j, :v.size] = v
    return SetpointSeries(t, stamp, values, frames)


def _decode_strings(buf: np.ndarray, raw: bytes, start: np.ndarray, length: np.ndarray, conn: _Conn) -> list[str | None]:
    n = start.shape[0]
    if n == 0:
        return []
    ok = length >= 4
    sl = np.full(n, -1, dtype=np.int64)
    sl[ok] = _u32_at(buf, start[ok])
    out: list[str | None] = []
    for s, L, k in zip(start.tolist(), length.tolist(), sl.tolist()):
        if k < 0 or 4 + k != L:
            out.append(None)
        else:
            out.append(raw[s + 4:s + 4 + k].decode("utf-8", "replace"))
    return out


def _decode_progress(texts: list[str | None], t: np.ndarray, warnings: list[str]) -> ProgressSeries:
    good = [i for i, x in enumerate(texts) if x]
    recs: list[Any] | None = None
    if good:
        try:  # one C call for all records; per-record only if some record is malformed
            recs = json.loads("[" + ",".join(texts[i] for i in good) + "]")  # type: ignore[misc]
            if len(recs) != len(good):
                recs = None
        except ValueError:
            recs = None
    if recs is None:
        recs = []
        for i in good:
            try:
                recs.append(json.loads(texts[i]))  # type: ignore[arg-type]
            except ValueError:
                recs.append(None)
    keep_t, keep = [], []
    bad = len(texts) - len(good)
    for i, r in zip(good, recs):
        if isinstance(r, dict):
            keep_t.append(t[i])
            keep.append(r)
        else:
            bad += 1
    if bad:
        warnings.append(f"mission_progress: {bad} of {len(texts)} messages are not JSON objects and were skipped")
    return ProgressSeries.from_records(np.asarray(keep_t, dtype=float), keep)


def _decode_float64(buf: np.ndarray, start: np.ndarray, length: np.ndarray, t: np.ndarray, topic: str,
                    warnings: list[str]) -> ScalarSeries:
    ok = length == 8
    if (~ok).any():
        warnings.append(f"{topic}: {int((~ok).sum())} messages are not 8-byte Float64 and were skipped")
    vals = _gather(buf, start[ok], 8).view("<f8").ravel() if ok.any() else np.zeros(0)
    return ScalarSeries(t[ok], vals.astype(float))


def _decode_generic(raw: bytes, start: np.ndarray, length: np.ndarray, conn: _Conn) -> list[Any]:
    store = _typestore_for(conn)
    out = []
    for j, (s, L) in enumerate(zip(start.tolist(), length.tolist())):
        try:
            out.append(store.deserialize_ros1(raw[s:s + L], conn.msgtype))
        except Exception as exc:  # noqa: BLE001
            raise BagError(f"topic {conn.topic}: message {j} cannot be decoded as {conn.msgtype}: {exc}") from None
    return out


def _decode_joy(raw: bytes, start: np.ndarray, length: np.ndarray, t: np.ndarray, conn: _Conn) -> JoySeries:
    msgs = _decode_generic(raw, start, length, conn)
    na = max((len(m.axes) for m in msgs), default=0)
    nb = max((len(m.buttons) for m in msgs), default=0)
    axes = np.full((len(msgs), na), np.nan)
    buttons = np.full((len(msgs), nb), -1, dtype=np.int64)
    stamp = np.empty(len(msgs))
    for i, m in enumerate(msgs):
        axes[i, :len(m.axes)] = m.axes
        buttons[i, :len(m.buttons)] = m.buttons
        stamp[i] = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
    return JoySeries(t, stamp, axes, buttons)


# =========================================================================== read_trial

def _bar_factory(total: int | None, enabled: bool, desc: str) -> Any:
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, desc=desc, unit="msg", file=sys.stderr, leave=False, mininterval=0.2)


def _topic_messages(rb: _Raw, topic: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[_Conn]]:
    """All messages of ``topic`` over its connections, sorted by bag time (stable)."""
    cids = [c for c, k in rb.conns.items() if k.topic == topic and rb.times.get(c)]
    if not cids:
        z = np.zeros(0, dtype=np.int64)
        return z, z, z, []
    ts = [np.concatenate(rb.times[c]) for c in cids]
    ss = [np.concatenate(rb.starts[c]) for c in cids]
    ls = [np.concatenate(rb.lengths[c]) for c in cids]
    if len(cids) > 1:
        # Different definitions on one topic: decode per connection, merged by time below.
        md5s = {rb.conns[c].md5sum for c in cids}
        if len(md5s) > 1:
            raise BagError(f"topic {topic} has {len(cids)} connections with different message definitions "
                           f"({', '.join(sorted(rb.conns[c].msgtype for c in cids))}); cannot merge them")
    t = np.concatenate(ts)
    s = np.concatenate(ss)
    ln = np.concatenate(ls)
    order = np.argsort(t, kind="stable")
    return t[order], s[order], ln[order], [rb.conns[c] for c in cids]


def read_trial(path: str | os.PathLike[str], topics: Topics | None = None, *, progress: bool = True,
               recover: bool = False, navigation_topic: str | None = None) -> TrialData:
    """Read a trial bag into arrays (see :class:`TrialData`).

    ``topics``: topic names (default ``config/topics.yaml``); ``navigation_topic`` overrides
    the navigation topic. If the configured navigation topic is absent but the bag has exactly
    one other NavSts topic (not ground truth), that one is used and a warning says so.
    ``progress``: show a tqdm bar on stderr for long bags (only when stderr is a terminal).
    A bag with no usable index is scanned record by record: with ``recover=False`` (default)
    that raises :class:`BagError` naming the problem and what was recovered (``.partial``);
    with ``recover=True`` the recovered data is returned (``recovered=True``, ``warnings``).
    Raises :class:`BagError` for files that are not ROS 1 bags, corrupt messages and bags
    without navigation (the message lists the topics the bag has).
    """
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"bag {p} does not exist")
    topics = topics or load_topics()
    if navigation_topic:
        topics = replace(topics, navigation=navigation_topic)
    show = progress and sys.stderr.isatty() and p.stat().st_size > 8 << 20
    rb = _open_raw(p, lambda: _bar_factory(None, show, "reading index"))
    warnings: list[str] = []
    infos: dict[str, TopicInfo] = {}
    for cid, c in rb.conns.items():
        cnt = sum(int(a.shape[0]) for a in rb.times.get(cid, []))
        prev = infos.get(c.topic)
        infos[c.topic] = TopicInfo(c.topic, c.msgtype, cnt + (prev.count if prev else 0), c.md5sum)
    total = sum(i.count for i in infos.values())

    nav_topic = topics.navigation
    if nav_topic not in infos or infos[nav_topic].count == 0:
        cands = [k for k, i in infos.items()
                 if i.msgtype.endswith("/NavSts") and i.count > 0 and k != topics.ground_truth]
        if len(cands) == 1 and not navigation_topic:
            warnings.append(f"navigation topic {nav_topic} not in the bag; using {cands[0]} (the only NavSts topic)")
            nav_topic = cands[0]
        else:
            listing = ", ".join(f"{k} ({i.msgtype or '?'}, {i.count})" for k, i in sorted(infos.items())) or "none"
            more = f"; NavSts topics: {', '.join(cands)} (choose one with --navigation-topic)" if cands else ""
            cut = f" ({rb.problem})" if rb.problem else ""
            raise BagError(f"bag {p} has no navigation messages on {nav_topic}{cut}; its topics: {listing}{more}")

    def bar_for(n: int, desc: str) -> Any:
        return _bar_factory(n, show and total > 200_000, desc)

    def get(topic: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[_Conn]]:
        tn, s, ln, cs = _topic_messages(rb, topic)
        return tn.astype(np.float64) * 1e-9, s, ln, cs

    try:
        bar = bar_for(total, "decoding")
        t, s, ln, cs = get(nav_topic)
        nav = decode_navsts(rb.buf, s, ln, t, cs[0], rb.raw)
        if bar is not None:
            bar.update(len(t))
        gt = None
        if topics.ground_truth != nav_topic and topics.ground_truth in infos:
            t, s, ln, cs = get(topics.ground_truth)
            if cs:
                gt = decode_navsts(rb.buf, s, ln, t, cs[0], rb.raw)
        sp = None
        t, s, ln, cs = get(topics.thruster_setpoints)
        if cs:
            sp = _decode_setpoints(rb.buf, rb.raw, s, ln, t, cs[0])
        prog = None
        t, s, ln, cs = get(topics.mission_progress)
        if cs:
            prog = _decode_progress(_decode_strings(rb.buf, rb.raw, s, ln, cs[0]), t, warnings)
        xte = yawd = None
        t, s, ln, cs = get(topics.cross_track_error)
        if cs:
            xte = _decode_float64(rb.buf, s, ln, t, topics.cross_track_error, warnings)
        t, s, ln, cs = get(topics.desired_yaw)
        if cs:
            yawd = _decode_float64(rb.buf, s, ln, t, topics.desired_yaw, warnings)
        joy = None
        t, s, ln, cs = get(topics.joy)
        if cs:
            joy = _decode_joy(rb.raw, s, ln, t, cs[0])
        wps = None
        t, s, ln, cs = get(topics.path)
        if cs:
            msgs = _decode_generic(rb.raw, s[-1:], ln[-1:], cs[0])
            wps = np.array([[q.pose.position.x, q.pose.position.y, q.pose.position.z] for q in msgs[0].poses],
                           dtype=float).reshape(-1, 3)
        mission_json = None
        t, s, ln, cs = get(topics.mission)
        if cs:
            texts = _decode_strings(rb.buf, rb.raw, s[-1:], ln[-1:], cs[0])
            mission_json = texts[0] if texts else None
        if bar is not None:
            bar.update(total - len(nav))
            bar.close()
    except BagError as exc:
        if rb.problem:
            raise BagError(f"bag {p}: {rb.problem}; and then: {exc}") from None
        raise

    data = TrialData(nav, gt, sp, prog, xte, yawd, joy, wps, mission_json, str(p), nav_topic, infos, total,
                     bool(rb.problem), warnings)
    if rb.problem:
        tn = f"t={nav.t[-1]:.3f} s (bag time; {nav.t[-1] - nav.t[0]:.1f} s after its first)" if len(nav) else "nothing"
        msg = (f"bag {p}: {rb.problem}. Recovered by a sequential scan: {total:,} messages in "
               f"{rb.bytes_read:,} of {p.stat().st_size:,} bytes; "
               f"navigation read up to {tn} ({len(nav):,} messages)").replace(",", " ")
        if not recover:
            raise BagError(msg + ". Pass recover=True (g500 analyse --recover) to analyse the recovered part.",
                           partial=data)
        warnings.append(msg)
    return data


# =========================================================================== benchmarks

def _synthetic_trial_bag(path: Path, duration_s: float = 3600.0, nav_hz: float = 20.0,
                         ctrl_hz: float = 10.0) -> int:
    """A one-hour bag like the bridge records: nav 20 Hz, setpoints and progress 10 Hz (144 001 msgs)."""
    rng = np.random.default_rng(7)
    n_nav = int(duration_s * nav_hz)
    n_ctl = int(duration_s * ctrl_hz)
    with BagWriter(path, overwrite=True) as w:
        w.path(0.0, [(0, 0, 4), (40, 0, 4), (40, 10, 4)])
        tn = np.arange(n_nav) / nav_hz
        noise = rng.normal(0, 0.1, n_nav)
        tc = np.arange(n_ctl) / ctrl_hz
        i = j = 0
        while i < n_nav or j < n_ctl:
            if j >= n_ctl or (i < n_nav and tn[i] <= tc[j]):
                tt = float(tn[i])
                w.nav(tt + 0.05, NavSample(stamp=tt, north=0.3 * tt % 40, east=noise[i], depth=4.0, yaw=0.01,
                                           u=0.3, latitude=41.7, longitude=3.0))
                i += 1
            else:
                tt = float(tc[j])
                w.setpoints(tt, Command(tt, (-0.4, -0.4, 0.1, 0.1, 0.0), "girona500/base_link", "autonomy"))
                w.progress(tt, {"t": tt, "segment": 0, "start": [0, 0, 4], "target": [40, 0, 4],
                                "active_waypoint": 1, "n_waypoints": 3, "phase": "tracking", "mode": "autonomy",
                                "reason": "", "cross_track": 0.0, "psi_d": 0.0, "saturated": False})
                j += 1
        return w.count


def benchmarks() -> list[dict[str, Any]]:
    """Bag reading speed on a generated one-hour trial bag, beside Debian's ``rosbag``.

    Bars (SPEC section 8): ``read_trial`` >= 150 000 messages/s end to end, and faster than
    Debian's ``rosbag`` Python reader merely iterating the same bag (``raw=True``).
    """
    import tempfile

    out: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory() as d:
        bag = Path(d) / "hour.bag"
        t0 = _time.perf_counter()
        n = _synthetic_trial_bag(bag)
        wt = _time.perf_counter() - t0
        out.append({"name": "bags.write_rate", "value": n / wt, "unit": "msg/s", "bar": None, "holds": None})
        best = math.inf
        for _ in range(3):
            t0 = _time.perf_counter()
            data = read_trial(bag, progress=False)
            best = min(best, _time.perf_counter() - t0)
        rate = data.messages / best
        out.append({"name": "bags.read_trial_rate", "value": rate, "unit": "msg/s", "bar": ">= 150000",
                    "holds": rate >= 150_000})
        try:
            sys.path.append("/usr/lib/python3/dist-packages")
            import rosbag  # type: ignore[import-not-found]

            t0 = _time.perf_counter()
            b = rosbag.Bag(str(bag))
            cnt = sum(1 for _ in b.read_messages(raw=True))
            b.close()
            rt = _time.perf_counter() - t0
            rrate = cnt / rt
            out.append({"name": "bags.debian_rosbag_iterate_rate", "value": rrate, "unit": "msg/s",
                        "bar": None, "holds": None})
            out.append({"name": "bags.read_trial_vs_rosbag", "value": rate / rrate, "unit": "x",
                        "bar": "> 1", "holds": rate > rrate})
        except ImportError:
            out.append({"name": "bags.read_trial_vs_rosbag", "value": None, "unit": "x", "bar": "> 1",
                        "holds": None})
    return out
