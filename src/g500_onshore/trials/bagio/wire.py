"""ROS 1 wire packing of the hot trial-bag types (NavSts, Setpoints, String, Float64).

The simulator and the bridge write tens of messages per second: these are packed with
``struct`` directly instead of through the ``rosbags`` typestore (tested equal to its bytes
byte for byte). ``NAVSTS_BODY`` is the same layout as a NumPy dtype for bulk reading.
"""
from __future__ import annotations

import struct
from typing import Sequence

import numpy as np

from ...records import NavSample, split_stamp

__all__ = ["NAVSTS", "SETPOINTS", "STRING", "FLOAT64", "JOY", "PATH", "TELEOP_FRAMES", "NAVSTS_BODY",
           "header_bytes", "serialize_navsts", "serialize_setpoints", "serialize_string",
           "serialize_float64", "time_ns"]

#: Setpoint ``frame_id`` values COLA2's selector treats as operator teleoperation.
TELEOP_FRAMES = frozenset({"open_loop", "radio_open_loop"})

#: rosbags type names of the trial-bag layout.
NAVSTS = "cola2_msgs/msg/NavSts"
SETPOINTS = "cola2_msgs/msg/Setpoints"
STRING = "std_msgs/msg/String"
FLOAT64 = "std_msgs/msg/Float64"
JOY = "sensor_msgs/msg/Joy"
PATH = "nav_msgs/msg/Path"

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


def header_bytes(seq: int, stamp: float, frame_id: str) -> bytes:
    """``std_msgs/Header`` bytes (ROS 1: seq, stamp, frame_id)."""
    s, ns = split_stamp(stamp, "header.stamp")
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
    return header_bytes(seq, s.stamp, s.frame_id) + _NAV_STRUCT.pack(
        s.latitude, s.longitude, s.origin_latitude, s.origin_longitude,
        s.north, s.east, s.depth, s.altitude, s.u, s.v, s.w,
        s.roll, s.pitch, s.yaw, 0.0, 0.0, s.r,
        pv[0], pv[1], pv[2], ov[0], ov[1], ov[2])


def time_ns(t: float) -> int:
    """Bag time in float seconds -> integer nanoseconds (non-negative, finite)."""
    s, ns = split_stamp(t, "bag time")
    return s * 1_000_000_000 + ns


def serialize_setpoints(seq: int, stamp: float, frame_id: str, values: Sequence[float]) -> bytes:
    """``cola2_msgs/Setpoints`` bytes: header then ``float64[] setpoints``."""
    vals = [float(v) for v in values]
    return header_bytes(seq, stamp, frame_id) + struct.pack(f"<I{len(vals)}d", len(vals), *vals)


def serialize_string(text: str) -> bytes:
    """``std_msgs/String`` bytes."""
    b = text.encode("utf-8")
    return struct.pack("<I", len(b)) + b


def serialize_float64(value: float) -> bytes:
    """``std_msgs/Float64`` bytes."""
    return struct.pack("<d", float(value))
