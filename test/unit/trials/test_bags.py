"""trials/bags.py: writer layout, fast decoders against the typestore, foreign/broken bags."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from g500_onshore import interfaces
from g500_onshore.records import Command, JoySample, NavSample
from g500_onshore.trials import bags
from g500_onshore.params import load_topics
from g500_onshore.trials.bags import BagError, BagWriter, read_trial

import trial_fixtures as tf

NAVSTS = "cola2_msgs/msg/NavSts"


def _random_sample(rng: np.random.Generator, fid_len: int | None = None) -> NavSample:
    f = lambda: float(rng.normal(0, 50))  # noqa: E731
    n = int(rng.integers(0, 12)) if fid_len is None else fid_len
    return NavSample(stamp=float(rng.uniform(0, 2e9)), north=f(), east=f(), depth=abs(f()), yaw=f(), u=f(), v=f(),
                     w=f(), r=f(), altitude=f(), latitude=f(), longitude=f(), origin_latitude=f(),
                     origin_longitude=f(), roll=f(), pitch=f(), position_variance=(f(), f(), f()),
                     orientation_variance=(f(), f(), f()), frame_id="x" * n)


def _typestore_msg(s: NavSample, seq: int):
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


def test_load_topics_defaults_and_errors(tmp_path: Path) -> None:
    t = load_topics()
    assert t.navigation == "/girona500/navigator/navigation"
    assert t.ground_truth == "/girona500/sim/ground_truth"
    bad = tmp_path / "t.yaml"
    bad.write_text("navigaton: /x\n")
    with pytest.raises(ValueError, match="topics.navigaton"):
        load_topics(bad)


def test_serialize_navsts_equals_typestore() -> None:
    rng = np.random.default_rng(1)
    store = interfaces.typestore()
    for i in range(50):
        s = _random_sample(rng)
        assert bags.serialize_navsts(s, i) == bytes(store.serialize_ros1(_typestore_msg(s, i), NAVSTS))


def test_fast_navsts_decoder_equals_typestore_field_by_field() -> None:
    rng = np.random.default_rng(2)
    store = interfaces.typestore()
    samples = [_random_sample(rng) for _ in range(200)]
    blobs = [bytes(store.serialize_ros1(_typestore_msg(s, i), NAVSTS)) for i, s in enumerate(samples)]
    raw = b"".join(blobs)
    starts = np.cumsum([0] + [len(b) for b in blobs[:-1]]).astype(np.int64)
    lengths = np.array([len(b) for b in blobs], dtype=np.int64)
    buf = np.frombuffer(raw, dtype=np.uint8)
    nav = bags.decode_navsts(buf, starts, lengths, np.arange(200.0))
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


def test_writer_roundtrip_all_streams(tmp_path: Path) -> None:
    p = tmp_path / "w.bag"
    s = NavSample(stamp=12.25, north=1.5, east=-2.25, depth=4.0, yaw=0.5, u=0.25, v=-0.125, w=0.0625, r=0.03125,
                  altitude=7.5, latitude=41.5, longitude=3.25, roll=0.0625, pitch=-0.125,
                  position_variance=(0.01, 0.02, 0.03))
    with BagWriter(p) as w:
        w.nav(12.5, s)
        w.ground_truth(12.25, s)
        w.setpoints(12.5, Command(12.4, (0.1, -0.2, 0.3, -0.4, 1.0), "open_loop", "joystick"))
        w.progress(12.5, tf.progress_record(12.5))
        w.float64("cross_track_error", 12.5, 0.125)
        w.float64("/girona500/onshore/desired_yaw", 12.5, -0.5)
        w.joy(12.5, JoySample(12.45, (0.5, -1.0), (1, 0, 1)))
        w.path(12.0, tf.LEG)
    d = read_trial(p, progress=False)
    n = d.navigation
    assert len(n) == 1 and n.t[0] == pytest.approx(12.5) and n.stamp[0] == pytest.approx(12.25)
    for k in ("north", "east", "depth", "yaw", "u", "v", "w", "r", "altitude", "latitude", "longitude", "roll",
              "pitch"):
        assert getattr(n, k)[0] == getattr(s, k), k
    assert (n.var_north[0], n.var_east[0], n.var_depth[0]) == s.position_variance
    assert d.ground_truth is not None and d.ground_truth.north[0] == 1.5
    assert d.setpoints.values.tolist() == [[0.1, -0.2, 0.3, -0.4, 1.0]]
    assert d.setpoints.frame_id.tolist() == ["open_loop"] and d.setpoints.stamp[0] == pytest.approx(12.4)
    assert d.progress.phase.tolist() == ["tracking"] and d.progress.target[0].tolist() == [100.0, 0.0, 4.0]
    assert d.cross_track.value.tolist() == [0.125] and d.desired_yaw.value.tolist() == [-0.5]
    assert d.joy.axes.tolist() == [[0.5, -1.0]] and d.joy.buttons.tolist() == [[1, 0, 1]]
    assert d.waypoints.tolist() == [list(tf.LEG[0]), list(tf.LEG[1])]
    assert d.messages == 8 and not d.recovered


def test_writer_refuses_to_overwrite_unless_asked(tmp_path: Path) -> None:
    p = tmp_path / "x.bag"
    p.write_bytes(b"keep")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        BagWriter(p)
    assert p.read_bytes() == b"keep"
    with BagWriter(p, overwrite=True) as w:
        w.nav(1.0, NavSample(1.0, 0, 0, 0, 0))
    assert len(read_trial(p).navigation) == 1


@pytest.mark.parametrize("compression", ["bz2", "lz4"])
def test_compressed_bags_read_the_same(tmp_path: Path, compression: str) -> None:
    plain, comp = tmp_path / "p.bag", tmp_path / "c.bag"
    for path, c in ((plain, None), (comp, compression)):
        with BagWriter(path, compression=c) as w:
            for i in range(3000):
                w.nav(i * 0.05, NavSample(i * 0.05, i * 0.1, -i * 0.01, 4.0, 0.1))
                if i % 2 == 0:
                    w.setpoints(i * 0.05, Command(i * 0.05, (0.1,) * 5, "girona500/base_link", "autonomy"))
    a, b = read_trial(plain), read_trial(comp)
    assert np.array_equal(a.navigation.north, b.navigation.north)
    assert np.array_equal(a.setpoints.values, b.setpoints.values)


def test_sequential_scan_equals_indexed_read(tmp_path: Path) -> None:
    p = tmp_path / "s.bag"
    tf.write_sine_bag(p, ground_truth=True)
    raw = p.read_bytes()
    idx = bags._open_raw(p, lambda: None)
    scan = bags._scan(raw, "test", None)
    for cid in idx.conns:
        a = np.concatenate(idx.starts[cid]), np.concatenate(idx.lengths[cid]), np.concatenate(idx.times[cid])
        b = scan.starts[cid][0], scan.lengths[cid][0], scan.times[cid][0]
        oa, ob = np.argsort(a[2], kind="stable"), np.argsort(b[2], kind="stable")
        for x, y in zip(a, b):
            assert np.array_equal(x[oa], y[ob])


def test_debian_rosbag_with_rospy_classes(tmp_path: Path) -> None:
    rosbag = pytest.importorskip("rosbag")
    import rospy
    from std_msgs.msg import String

    NavSts = interfaces.rospy_class("NavSts")
    Setpoints = interfaces.rospy_class("Setpoints")
    p = tmp_path / "deb.bag"
    topics = load_topics()
    b = rosbag.Bag(str(p), "w")
    try:
        for i in range(400):
            t = 100.0 + i * 0.05
            m = NavSts()
            m.header.stamp = rospy.Time.from_sec(t)
            m.header.frame_id = "girona500/base_link" if i % 3 else ""
            m.position.north, m.position.east, m.position.depth = 0.5 * i * 0.05, 0.1, 4.0
            m.orientation.yaw = 0.25
            m.body_velocity.x = 0.5
            m.global_position.latitude, m.global_position.longitude = 41.7, 3.0
            b.write(topics.navigation, m, rospy.Time.from_sec(t + 0.01))
            if i % 2 == 0:
                s = Setpoints()
                s.header.stamp = rospy.Time.from_sec(t)
                s.header.frame_id = "girona500/base_link"
                s.setpoints = [0.1, 0.2, 0.3, 0.4, 0.5]
                b.write(topics.thruster_setpoints, s, rospy.Time.from_sec(t))
                b.write(topics.mission_progress, String(data='{"t": %f, "phase": "tracking"}' % t),
                        rospy.Time.from_sec(t))
    finally:
        b.close()
    d = read_trial(p, progress=False)
    assert len(d.navigation) == 400 and len(d.setpoints) == 200 and len(d.progress) == 200
    assert np.allclose(d.navigation.north, 0.5 * np.arange(400) * 0.05)
    assert np.allclose(d.navigation.stamp, 100.0 + np.arange(400) * 0.05)
    assert np.allclose(d.navigation.t - d.navigation.stamp, 0.01, atol=1e-6)
    assert np.all(d.navigation.yaw == np.float32(0.25))
    assert d.setpoints.values[7].tolist() == [0.1, 0.2, 0.3, 0.4, 0.5]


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


def test_truncated_bag_is_a_clear_error_and_recoverable(tmp_path: Path) -> None:
    p = tmp_path / "full.bag"
    tf.write_sine_bag(p)
    full = read_trial(p)
    raw = p.read_bytes()
    cut = tmp_path / "cut.bag"
    cut.write_bytes(raw[: int(len(raw) * 0.6)])
    with pytest.raises(BagError) as ei:
        read_trial(cut)
    msg = str(ei.value)
    assert "truncated" in msg and "navigation read up to t=" in msg and "recover" in msg
    part = ei.value.partial
    assert part is not None and 0 < len(part.navigation) < len(full.navigation)
    d = read_trial(cut, recover=True)
    k = len(d.navigation)
    assert d.recovered and d.warnings and np.array_equal(d.navigation.north, full.navigation.north[:k])


def test_unindexed_bag_recording_killed(tmp_path: Path) -> None:
    p = tmp_path / "killed.bag"
    w = BagWriter(p).open()
    for i in range(20000):   # > 1 MB: several chunks reach the file
        w.nav(i * 0.05, NavSample(i * 0.05, float(i), 0.0, 4.0, 0.0))
    w._writer.abort()        # the recorder dies: no index written
    with pytest.raises(BagError, match="not indexed"):
        read_trial(p)
    d = read_trial(p, recover=True)
    assert 0 < len(d.navigation) < 20000 and d.navigation.north[-1] == len(d.navigation) - 1


def test_corrupt_chunk_reports_damage(tmp_path: Path) -> None:
    p = tmp_path / "c.bag"
    tf.write_sine_bag(p)
    raw = bytearray(p.read_bytes())
    # clobber the header of a message record in the first chunk (payload bytes carry no
    # checksum in ROS 1 bags: only damaged structure is detectable)
    at = raw.find(b"op=\x02", 20000)
    raw[at - 40:at + 8] = b"\xff" * 48
    p.write_bytes(bytes(raw))
    with pytest.raises(BagError, match="damaged|cannot be decoded|truncated"):
        read_trial(p)


@pytest.mark.parametrize("content, what", [
    (b"", "empty"),
    (b"SQLite format 3\x00" + b"\x00" * 100, "not a ROS 1 bag"),
    (b"hello world, this is text\n", "not a ROS 1 bag"),
    (b"#ROSBAG V1.2\n" + b"\x00" * 100, "version"),
])
def test_foreign_files(tmp_path: Path, content: bytes, what: str) -> None:
    p = tmp_path / "f.bag"
    p.write_bytes(content)
    with pytest.raises(BagError, match=what):
        read_trial(p)


def test_missing_file_and_ros2_folder(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        read_trial(tmp_path / "none.bag")
    (tmp_path / "r2").mkdir()
    (tmp_path / "r2" / "metadata.yaml").write_text("x")
    with pytest.raises(BagError, match="ROS 2"):
        read_trial(tmp_path / "r2")


def test_bag_without_navigation_lists_its_topics(tmp_path: Path) -> None:
    p = tmp_path / "nonav.bag"
    with BagWriter(p) as w:
        w.setpoints(1.0, Command(1.0, (0.0,) * 5, "open_loop", "joystick"))
        w.float64("cross_track_error", 1.0, 0.0)
    with pytest.raises(BagError) as ei:
        read_trial(p)
    msg = str(ei.value)
    assert "no navigation" in msg and "/girona500/controller/thruster_setpoints" in msg
    assert "/girona500/onshore/cross_track_error" in msg


def test_other_navigation_topic_is_found_or_chosen(tmp_path: Path) -> None:
    p = tmp_path / "other.bag"
    with BagWriter(p) as w:
        w.nav(1.0, NavSample(1.0, 1.0, 2.0, 3.0, 0.0), topic="/sparus/navigator/navigation")
    d = read_trial(p)
    assert d.navigation_topic == "/sparus/navigator/navigation" and "using" in d.warnings[0]
    d2 = read_trial(p, navigation_topic="/sparus/navigator/navigation")
    assert len(d2.navigation) == 1 and not d2.warnings
