"""Writing trial bags: :class:`BagWriter`."""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ... import interfaces
from ...records import Command, JoySample, NavSample, Progress, json_safe, split_stamp
from .formats import BagFormat, format_for_output
from ...params import Topics, load_topics
from .viarosbags import ros2_typestore
from .wire import (FLOAT64, JOY, NAVSTS, PATH, SETPOINTS, STRING, serialize_float64,
                   serialize_navsts, serialize_setpoints, serialize_string, time_ns)

__all__ = ["BagWriter"]


class _Ros1Sink:
    """A ROS 1 bag through ``rosbags.rosbag1.Writer``."""

    def __init__(self, path: Path, compression: str | None, callerid: str) -> None:
        from rosbags.rosbag1 import Writer

        self._w = Writer(path)
        if compression:
            if compression not in ("bz2", "lz4"):
                raise ValueError(f"compression must be None, 'bz2' or 'lz4', got {compression!r}")
            self._w.set_compression(getattr(Writer.CompressionFormat, compression.upper()))
        self._callerid = callerid

    def open(self) -> None:
        self._w.open()

    def close(self) -> None:
        self._w.close()

    def abort(self) -> None:
        self._w.abort()

    def add(self, topic: str, msgtype: str, latching: int | None) -> Any:
        return self._w.add_connection(topic, msgtype, typestore=interfaces.typestore(),
                                      callerid=self._callerid, latching=latching)

    def write(self, conn: Any, t_ns: int, data: bytes) -> None:
        self._w.write(conn, t_ns, data)


class _McapSink:
    """A single MCAP file (profile ros2, CDR, ``ros2msg`` schemas) through ``rosbags``' rosbag2
    writer: written into a scratch rosbag2 folder beside ``path``, whose one ``.mcap`` file
    becomes ``path`` on close. Messages are packed as ROS 1 bytes and converted to CDR
    (``Typestore.ros1_to_cdr``)."""

    def __init__(self, path: Path, compression: str | None) -> None:
        if compression:
            raise ValueError(f"compression {compression!r} is for ROS 1 bags; MCAP output is written uncompressed")
        self._path = path
        self._dir = path.with_name(f".{path.name}.rosbag2")
        if self._dir.exists():
            shutil.rmtree(self._dir)
        self._w: Any = None
        self._store = ros2_typestore()

    def open(self) -> None:
        from rosbags.rosbag2 import StoragePlugin, Writer

        self._w = Writer(self._dir, version=9, storage_plugin=StoragePlugin.MCAP)
        self._w.open()

    def close(self) -> None:
        self._w.close()
        files = sorted(self._dir.glob("*.mcap"))
        if len(files) != 1:  # pragma: no cover - rosbags writes exactly one storage file
            raise RuntimeError(f"expected one .mcap file in {self._dir}, found {len(files)}")
        files[0].replace(self._path)
        shutil.rmtree(self._dir)

    def abort(self) -> None:
        self._w.abort()
        shutil.rmtree(self._dir, ignore_errors=True)

    def add(self, topic: str, msgtype: str, latching: int | None) -> Any:
        from rosbags.convert.converter import LATCH  # the QoS rosbags gives latched ROS 1 topics

        qos = LATCH if latching else []
        return (self._w.add_connection(topic, msgtype, typestore=self._store, offered_qos_profiles=qos), msgtype)

    def write(self, conn: Any, t_ns: int, data: bytes) -> None:
        c, msgtype = conn
        self._w.write(c, t_ns, self._store.ros1_to_cdr(data, msgtype))


class BagWriter:
    """Write a trial bag with the layout of the package text (a context manager).

    ``BagWriter(path, topics=None, overwrite=False, compression=None, callerid="/g500_onshore")``.
    The format follows the path: a single MCAP file when it ends in ``.mcap`` (ROS 2 profile,
    CDR: what Foxglove, PlotJuggler and rosbag2 read), else a ROS 1 bag (``compression``
    ``"bz2"`` or ``"lz4"`` for ROS 1 only). An existing ``path`` is an error unless
    ``overwrite=True``. Every method takes the bag (record) time ``t`` in seconds; the
    message's ``header.stamp`` comes from the sample. The hot types (NavSts, Setpoints, String,
    Float64) are packed directly (tested equal to the typestore's bytes); Joy and Path go
    through the ``rosbags`` typestore. Leaving the ``with`` block, also by an exception, closes
    the bag with its index, so what was written stays readable.
    """

    def __init__(self, path: str | os.PathLike[str], *, topics: Topics | None = None,
                 overwrite: bool = False, compression: str | None = None,
                 callerid: str = "/g500_onshore") -> None:
        self.filename = Path(path)
        if self.filename.exists():
            if not overwrite:
                raise FileExistsError(f"bag {self.filename} exists already; pass overwrite=True to replace it")
            if self.filename.is_dir():
                raise IsADirectoryError(f"bag path {self.filename} is a directory")
            self.filename.unlink()
        self.format = format_for_output(self.filename)
        self._sink: _Ros1Sink | _McapSink = (_McapSink(self.filename, compression) if self.format is BagFormat.MCAP
                                             else _Ros1Sink(self.filename, compression, callerid))
        self.topics = topics or load_topics()
        self._store = interfaces.typestore()
        self._conns: dict[tuple[str, str], Any] = {}
        self._seq: dict[str, int] = {}
        self._open = False
        self.count = 0

    # -- context management
    def open(self) -> "BagWriter":
        if not self._open:
            self._sink.open()
            self._open = True
        return self

    def close(self) -> None:
        if self._open:
            self._open = False
            self._sink.close()

    def abort(self) -> None:
        """Stop without writing the index, as a killed recorder leaves a bag (ROS 1: the
        recovery scan reads it back; MCAP: nothing is left)."""
        if self._open:
            self._open = False
            self._sink.abort()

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
            c = self._sink.add(topic, msgtype, latching)
            self._conns[key] = c
        return c

    def _next_seq(self, topic: str) -> int:
        s = self._seq.get(topic, 0)
        self._seq[topic] = s + 1
        return s

    def write_raw(self, topic: str, msgtype: str, t: float, data: bytes, latching: int | None = None) -> None:
        """Write already serialised bytes of ``msgtype`` (rosbags name) on ``topic`` at time ``t``."""
        self._sink.write(self._conn(topic, msgtype, latching), time_ns(t), data)
        self.count += 1

    def write_msg(self, topic: str, msgtype: str, t: float, msg: Any, latching: int | None = None) -> None:
        """Serialise a typestore message object with the typestore and write it."""
        self.write_raw(topic, msgtype, t, self._store.serialize_ros1(msg, msgtype), latching)

    # -- the layout's streams
    def nav(self, t: float, sample: NavSample, topic: str | None = None) -> None:
        """A ``cola2_msgs/NavSts`` (default topic: navigation) received at bag time ``t``."""
        topic = topic or self.topics.navigation
        self.write_raw(topic, NAVSTS, t, serialize_navsts(sample, self._next_seq(topic)))

    def ground_truth(self, t: float, sample: NavSample) -> None:
        """The simulator's true state as ``cola2_msgs/NavSts`` on the ground_truth topic."""
        self.nav(t, sample, self.topics.ground_truth)

    def setpoints(self, t: float, cmd: Command, topic: str | None = None) -> None:
        """``cola2_msgs/Setpoints``: stamp = ``cmd.stamp``, frame_id = ``cmd.frame_id``."""
        topic = topic or self.topics.thruster_setpoints
        self.write_raw(topic, SETPOINTS, t,
                       serialize_setpoints(self._next_seq(topic), cmd.stamp, cmd.frame_id, cmd.setpoints))

    def string(self, topic: str, t: float, text: str) -> None:
        """A ``std_msgs/String``."""
        self.write_raw(topic, STRING, t, serialize_string(text))

    def mission(self, t: float, spec: Any) -> None:
        """The mission flown (a :class:`~g500_onshore.params.MissionSpec`), latched
        ``std_msgs/String`` JSON on the mission topic: ``g500 analyse`` reads it back."""
        from ...params import mission_to_mapping

        text = json.dumps(mission_to_mapping(spec), separators=(",", ":"))
        self.write_raw(self.topics.mission, STRING, t, serialize_string(text), latching=1)

    def progress(self, t: float, record: Progress | Mapping[str, Any]) -> None:
        """One mission-progress record (``std_msgs/String``, strict JSON) on mission_progress."""
        text = (record.to_json() if isinstance(record, Progress)
                else json.dumps(json_safe(record), separators=(",", ":"), allow_nan=False))
        self.string(self.topics.mission_progress, t, text)

    def float64(self, topic: str, t: float, value: float) -> None:
        """A ``std_msgs/Float64`` (topic may be a :class:`Topics` key such as ``"desired_yaw"``)."""
        topic = getattr(self.topics, topic, topic) if not topic.startswith("/") else topic
        self.write_raw(topic, FLOAT64, t, serialize_float64(value))

    def joy(self, t: float, sample: JoySample, topic: str | None = None) -> None:
        """A ``sensor_msgs/Joy`` with header.stamp = ``sample.stamp``."""
        topic = topic or self.topics.joy
        T = self._store.types
        s, ns = split_stamp(sample.stamp, "joy stamp")
        msg = T[JOY](T["std_msgs/msg/Header"](self._next_seq(topic), T["builtin_interfaces/msg/Time"](s, ns), ""),
                      np.asarray(sample.axes, dtype=np.float32), np.asarray(sample.buttons, dtype=np.int32))
        self.write_msg(topic, JOY, t, msg)

    def path(self, t: float, waypoints: Sequence[Sequence[float]], frame_id: str = "world_ned",
             topic: str | None = None) -> None:
        """``nav_msgs/Path`` of the waypoints (pose.position x = N, y = E, z = D), latched."""
        topic = topic or self.topics.path
        T = self._store.types
        s, ns = split_stamp(t, "path time")
        stamp = T["builtin_interfaces/msg/Time"](s, ns)
        hdr = T["std_msgs/msg/Header"](0, stamp, frame_id)
        poses = []
        for w in waypoints:
            n, e, d = (float(v) for v in w)
            poses.append(T["geometry_msgs/msg/PoseStamped"](
                hdr, T["geometry_msgs/msg/Pose"](T["geometry_msgs/msg/Point"](n, e, d),
                                                 T["geometry_msgs/msg/Quaternion"](0.0, 0.0, 0.0, 1.0))))
        self.write_msg(topic, PATH, t, T[PATH](hdr, poses), latching=1)
