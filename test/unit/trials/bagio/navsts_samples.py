"""Random NavSts samples and their typestore messages (shared by the wire and decoder tests)."""
from __future__ import annotations

import math

import numpy as np

from g500_onshore import interfaces
from g500_onshore.records import NavSample

NAVSTS = "cola2_msgs/msg/NavSts"



def random_sample(rng: np.random.Generator, fid_len: int | None = None) -> NavSample:
    f = lambda: float(rng.normal(0, 50))  # noqa: E731
    n = int(rng.integers(0, 12)) if fid_len is None else fid_len
    return NavSample(stamp=float(rng.uniform(0, 2e9)), north=f(), east=f(), depth=abs(f()), yaw=f(), u=f(), v=f(),
                     w=f(), r=f(), altitude=f(), latitude=f(), longitude=f(), origin_latitude=f(),
                     origin_longitude=f(), roll=f(), pitch=f(), position_variance=(f(), f(), f()),
                     orientation_variance=(f(), f(), f()), frame_id="x" * n)


def typestore_msg(s: NavSample, seq: int):
    T = interfaces.typestore().types
    secs = int(math.floor(s.stamp))
    ns = int(round((s.stamp - secs) * 1e9))
    if ns >= 10**9:
        secs, ns = secs + 1, ns - 10**9
    return T[NAVSTS](
        T["std_msgs/msg/Header"](seq, T["builtin_interfaces/msg/Time"](secs, ns), s.frame_id),
        T["cola2_msgs/msg/DecimalLatLon"](s.latitude, s.longitude),
        T["cola2_msgs/msg/DecimalLatLon"](s.origin_latitude, s.origin_longitude),
        T["cola2_msgs/msg/NED"](s.north, s.east, s.depth), s.altitude,
        T["geometry_msgs/msg/Point"](s.u, s.v, s.w), T["cola2_msgs/msg/RPY"](s.roll, s.pitch, s.yaw),
        T["cola2_msgs/msg/RPY"](0.0, 0.0, s.r), T["cola2_msgs/msg/NED"](*s.position_variance),
        T["cola2_msgs/msg/RPY"](*s.orientation_variance))

