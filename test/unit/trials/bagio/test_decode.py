"""bagio.decode: the bulk decoders against the typestore, foreign definitions."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from g500_onshore import interfaces
from g500_onshore.params import load_topics
from g500_onshore.trials.bagio import decode_navsts, read_trial

import navsts_samples as ns

NAVSTS = ns.NAVSTS


def test_fast_navsts_decoder_equals_typestore_field_by_field() -> None:
    rng = np.random.default_rng(2)
    store = interfaces.typestore()
    samples = [ns.random_sample(rng) for _ in range(200)]
    blobs = [bytes(store.serialize_ros1(ns.typestore_msg(s, i), NAVSTS)) for i, s in enumerate(samples)]
    raw = b"".join(blobs)
    starts = np.cumsum([0] + [len(b) for b in blobs[:-1]]).astype(np.int64)
    lengths = np.array([len(b) for b in blobs], dtype=np.int64)
    buf = np.frombuffer(raw, dtype=np.uint8)
    nav = decode_navsts(buf, starts, lengths, np.arange(200.0))
    for i, b in enumerate(blobs):
        m = store.deserialize_ros1(b, NAVSTS)
        expect = {
            "north": m.position.north, "east": m.position.east, "depth": m.position.depth, "yaw": m.orientation.yaw,
            "u": m.body_velocity.x, "v": m.body_velocity.y, "w": m.body_velocity.z, "r": m.orientation_rate.yaw,
            "altitude": m.altitude, "latitude": m.global_position.latitude,
            "longitude": m.global_position.longitude, "roll": m.orientation.roll, "pitch": m.orientation.pitch,
            "var_north": m.position_variance.north, "var_east": m.position_variance.east,
            "var_depth": m.position_variance.depth,
        }
        for k, v in expect.items():
            assert getattr(nav, k)[i] == float(v), (i, k)
        assert nav.stamp[i] == m.header.stamp.sec + m.header.stamp.nanosec * 1e-9


def test_foreign_but_compatible_definition(tmp_path: Path) -> None:
    """A NavSts with another definition (extra field, other md5) is read through the bag's own text."""
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    text = ("Header header\nNED position\nfloat32 altitude\nRPY orientation\nuint8 status\n"
            "================================================================================\n"
            "MSG: cola2_msgs/NED\nfloat64 north\nfloat64 east\nfloat64 depth\n"
            "================================================================================\n"
            "MSG: cola2_msgs/RPY\nfloat32 roll\nfloat32 pitch\nfloat32 yaw\n")
    store = get_typestore(Stores.ROS1_NOETIC)
    store.register(get_types_from_msg(text, NAVSTS))
    T = store.types
    p = tmp_path / "foreign.bag"
    with Writer(p) as w:
        c = w.add_connection(load_topics().navigation, NAVSTS, typestore=store)
        for i in range(10):
            m = T[NAVSTS](T["std_msgs/msg/Header"](i, T["builtin_interfaces/msg/Time"](i, 0), "base"),
                          T["cola2_msgs/msg/NED"](float(i), 2.0, 3.0), 5.0, T["cola2_msgs/msg/RPY"](0.0, 0.0, 0.5), 1)
            w.write(c, i * 10**9, store.serialize_ros1(m, NAVSTS))
    assert c.digest != interfaces.msg_definition("NavSts")[1]
    d = read_trial(p)
    assert d.navigation.north.tolist() == [float(i) for i in range(10)]
    assert np.all(d.navigation.yaw == np.float32(0.5)) and np.all(d.navigation.altitude == 5.0)
    assert np.all(np.isnan(d.navigation.u))   # the foreign definition has no body_velocity


def test_progress_columns_fast_path_equals_readable() -> None:
    from g500_onshore.trials.bagio.series import (numbers_column, numbers_readable, vectors_column,
                                                   vectors_readable)

    cases = [
        [1, 2.5, None, 3],                     # the fast path
        [1, True, 2.0],                        # a bool: NaN, not 1.0
        [1, "2", None, [3]],                   # strings and lists: NaN
        [],
    ]
    for vals in cases:
        assert np.array_equal(numbers_column(vals), numbers_readable(vals), equal_nan=True), vals
    vcases = [
        [[0, 0, 4], [40.5, 0, None]],          # the fast path
        [[0, 0, 4], [1, 2]],                   # a short vector: a NaN row
        [[0, 0, 4], None, (1, 2, 3)],          # a tuple and a None
        [[0, True, 4], [1, "2", 3]],           # bool and numeric string, as float() reads them
        [[0, [1], 4]],
        [],
    ]
    for vals in vcases:
        a, b = vectors_column(vals), vectors_readable(vals)
        assert a.shape == b.shape == (len(vals), 3) and np.array_equal(a, b, equal_nan=True), vals


def test_gather_equals_elementwise_indexing() -> None:
    from g500_onshore.trials.bagio.rawbag import gather

    rng = np.random.default_rng(3)
    buf = np.frombuffer(rng.bytes(5000), dtype=np.uint8)
    idx = rng.integers(0, 5000 - 144, 300).astype(np.int64)
    assert np.array_equal(gather(buf, idx, 144), buf[idx[:, None] + np.arange(144)])
    assert gather(buf, idx[:0], 144).shape == (0, 144)


def test_progress_decoding_takes_old_nan_tokens_and_skips_malformed_records() -> None:
    from g500_onshore.trials.bagio.decode import decode_progress

    t = np.arange(5, dtype=float)
    strict = ['{"t":0.0,"source":"autonomy","cross_track":null}', '{"t":1.0,"source":"autonomy","cross_track":0.5}']
    w: list[str] = []
    s = decode_progress(strict, t[:2], w)                     # all records in one call
    assert not w and s.source.tolist() == ["autonomy", "autonomy"]
    assert np.isnan(s.cross_track[0]) and s.cross_track[1] == 0.5
    old = ['{"t":0.0,"mode":"autonomy","cross_track":NaN}', '{"t":1.0,"mode":"joystick","cross_track":1.5}']
    s = decode_progress(old, t[:2], w)                        # NaN tokens of old records
    assert not w and s.source.tolist() == ["autonomy", "joystick"] and np.isnan(s.cross_track[0])
    mixed = [strict[0], "{broken", None, "[1, 2]", strict[1]]
    s = decode_progress(mixed, t, w)                          # one record at a time
    assert s.t.tolist() == [0.0, 4.0]
    assert w == ["mission_progress: 3 of 5 messages are not JSON objects and were skipped"]
