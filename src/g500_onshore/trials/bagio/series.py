"""What :func:`~g500_onshore.trials.bagio.read_trial` returns: one array record per stream.

Times are float seconds: ``t`` the bag (record) time, ``stamp`` the message's header stamp.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import chain
from typing import Any, Mapping, Sequence

import numpy as np

from ...records import NavSample, Progress

__all__ = ["NAV_COLUMNS", "numbers_column", "numbers_readable", "vectors_column", "vectors_readable", "label_values", "NavSeries", "SetpointSeries", "ProgressSeries", "ScalarSeries", "JoySeries",
           "TopicInfo", "TrialData"]

NAV_COLUMNS = ("t", "stamp", "north", "east", "depth", "yaw", "u", "v", "w", "r", "altitude",
                "latitude", "longitude", "roll", "pitch")


@dataclass
class NavSeries:
    """A NavSts stream as arrays (one element per message, in bag-time order).

    ``t``: bag (record) time [s]; ``stamp``: header.stamp [s]; position [m]; angles [rad];
    velocities [m/s, rad/s]. ``var_north``... hold position_variance when present;
    ``origin_latitude``/``origin_longitude`` [deg] the NavSts origin when read from a bag.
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
    origin_latitude: np.ndarray | None = None
    origin_longitude: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @classmethod
    def empty(cls) -> "NavSeries":
        z = np.zeros(0)
        return cls(*([z] * len(NAV_COLUMNS)))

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
                   np.array([s.position_variance[2] for s in samples], dtype=float),
                   a("origin_latitude"), a("origin_longitude"))


@dataclass
class SetpointSeries:
    """Thruster setpoints: bag time, stamp, values ``(n, k)`` (NaN-padded), frame_id per message."""

    t: np.ndarray
    stamp: np.ndarray
    values: np.ndarray
    frame_id: np.ndarray  # dtype object (str)

    def __len__(self) -> int:
        return int(self.t.shape[0])


_NUMERIC = {int, float, type(None)}


def numbers_readable(values: Sequence[Any]) -> np.ndarray:
    """Numbers (not bools) as floats, anything else NaN: one value at a time."""
    out = np.full(len(values), np.nan)
    for i, v in enumerate(values):
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out[i] = v
    return out


def numbers_column(values: Sequence[Any]) -> np.ndarray:
    """:func:`numbers_readable` in one NumPy call when every value is a number or None (the
    progress records of a one-hour bag: 36 000 per column; ``bench/bags.py``)."""
    if set(map(type, values)) <= _NUMERIC:
        return np.array(values, dtype=float).reshape(len(values))   # None -> NaN
    return numbers_readable(values)


def vectors_readable(values: Sequence[Any]) -> np.ndarray:
    """3-vectors as an ``(n, 3)`` float array (None entries NaN), anything else a NaN row."""
    out = np.full((len(values), 3), np.nan)
    for i, v in enumerate(values):
        if isinstance(v, (list, tuple)) and len(v) == 3:
            try:
                out[i] = [float(x) if x is not None else np.nan for x in v]
            except (TypeError, ValueError):
                pass
    return out


def vectors_column(values: Sequence[Any]) -> np.ndarray:
    """:func:`vectors_readable` in one NumPy call when every value is a list of 3 numbers."""
    if values and set(map(type, values)) == {list}:
        try:
            arr = np.array(values, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is not None and arr.shape == (len(values), 3) and \
                set(map(type, chain.from_iterable(values))) <= _NUMERIC:   # no bool, str, list inside
            return arr
    return vectors_readable(values)


def label_values(records: Sequence[Mapping[str, Any]]) -> tuple[list[str], list[str]]:
    """The ``source`` and ``mission_state`` values of each record, as
    :meth:`Progress.labels` gives them, computed once per distinct combination of the four keys
    it reads (a one-hour bag has 36 000 records and a handful of combinations)."""
    memo: dict[tuple, tuple[str, str]] = {}
    source, state = [], []
    for r in records:
        key: tuple | None = (r.get("source"), r.get("mission_state"), r.get("phase"), r.get("mode"))
        try:
            got = memo.get(key)  # type: ignore[arg-type]
        except TypeError:        # an unhashable value in a malformed record
            got, key = None, None
        if got is None:
            s, m, _ = Progress.labels(r)
            got = (s.value, m.value)
            if key is not None:
                memo[key] = got
        source.append(got[0])
        state.append(got[1])
    return source, state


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
    def from_records(cls, t: Sequence[float], records: Sequence[Mapping[str, Any]], *,
                     copy: bool = True) -> "ProgressSeries":
        """Columns of ``records``; ``records`` keeps copies of them unless ``copy=False`` (the
        caller hands over freshly decoded dicts: 36 000 copies are ~8 % of reading a
        one-hour bag)."""
        def num(key: str) -> np.ndarray:
            return numbers_column([r.get(key) for r in records])

        def vec(key: str) -> np.ndarray:
            return vectors_column([r.get(key) for r in records])

        def txt(key: str) -> np.ndarray:
            return np.array([str(r.get(key, "") or "") for r in records], dtype=object)

        source, state = label_values(records)
        return cls(np.asarray(t, dtype=float), num("t"), num("segment"), num("active_waypoint"),
                   num("n_waypoints"), vec("start"), vec("target"), txt("phase"),
                   np.array(source, dtype=object), np.array(state, dtype=object),
                   txt("reason"), num("cross_track"), num("psi_d"),
                   np.array([bool(r.get("saturated", False)) for r in records], dtype=bool),
                   [dict(r) for r in records] if copy else list(records))  # type: ignore[arg-type]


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
