"""bagio.formats, bagio.viarosbags, bagio.convert: one trial as ROS 1 bag, rosbag2-sqlite3,
rosbag2-MCAP folder and bare .mcap file gives identical Table 4 figures; what is not a bag."""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from g500_onshore import cli
from g500_onshore.params import load_scenario, parse_mission
from g500_onshore.trials.analysis import analyse_trial, metrics
from g500_onshore.trials.bagio import BagError, BagWriter, read_trial
from g500_onshore.trials.bagio.convert import bag_to_ros1_mcap, convert_bag
from g500_onshore.trials.bagio.formats import BagFormat, bag_format
from g500_onshore.trials.bagio.series import TrialData
from g500_onshore.sim.loop import simulate_mission

import trial_fixtures as tf


def _same_trial(a: TrialData, b: TrialData) -> None:
    """Every stream read from two bags equal element for element."""
    assert a.messages == b.messages and a.topics.keys() == b.topics.keys()
    for name in ("navigation", "ground_truth", "setpoints", "progress", "cross_track", "desired_yaw", "joy"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None), name
        if x is None:
            continue
        for f, u in vars(x).items():
            v = getattr(y, f)
            if isinstance(u, np.ndarray):
                assert u.shape == v.shape and (np.array_equal(u, v) if u.dtype == object
                                               else np.array_equal(u, v, equal_nan=True)), (name, f)
            elif f == "records":
                assert u == v, name
    assert np.array_equal(a.waypoints, b.waypoints) and a.mission_json == b.mission_json


@pytest.fixture(scope="module")
def simulated(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """One simulated trial (short mission, harsh scenario) in the four formats."""
    d = tmp_path_factory.mktemp("formats")
    mission = parse_mission({"coverage": {"corner1": [0, 0], "corner2": [30, 0], "width": 10, "radius": 3,
                                          "depth": 3}})
    ros1 = d / "trial.bag"
    with BagWriter(ros1) as w:
        res = simulate_mission(mission, load_scenario("harsh"), recorder=w)
    assert res.summary["completed"]
    return {"ros1": ros1,
            "rosbag2-sqlite3": convert_bag(ros1, d / "trial_sqlite3", storage="sqlite3"),
            "rosbag2-mcap": convert_bag(ros1, d / "trial_mcap", storage="mcap"),
            "mcap": convert_bag(ros1, d / "trial.mcap")}


def test_formats_are_told_by_content(simulated: dict[str, Path]) -> None:
    assert [bag_format(p) for p in simulated.values()] == [BagFormat.ROS1, BagFormat.ROSBAG2, BagFormat.ROSBAG2,
                                                            BagFormat.MCAP]
    assert (simulated["rosbag2-sqlite3"] / "trial_sqlite3.db3").is_file()
    assert (simulated["rosbag2-mcap"] / "trial_mcap.mcap").is_file()


def test_the_same_trial_in_four_formats_gives_identical_table4_figures(simulated: dict[str, Path]) -> None:
    ref_data = read_trial(simulated["ros1"])
    ref = metrics(analyse_trial(ref_data))
    assert ref["samples"] > 1000 and ref["rmse"] > 0
    for kind, p in simulated.items():
        data = read_trial(p)
        _same_trial(ref_data, data)
        m = metrics(analyse_trial(data))
        assert m.pop("bag") == str(p)
        assert m == {k: v for k, v in ref.items() if k != "bag"}, kind
        assert m["article_table4"] == ref["article_table4"]


def test_bagwriter_writes_mcap_by_suffix(tmp_path: Path) -> None:
    a, b = tmp_path / "s.bag", tmp_path / "s.mcap"
    tf.write_sine_bag(a, ground_truth=True)
    tf.write_sine_bag(b, ground_truth=True)
    assert b.read_bytes()[:8] == b"\x89MCAP0\r\n" and not any(p.name.startswith(".") for p in tmp_path.iterdir())
    _same_trial(read_trial(a), read_trial(b))
    with pytest.raises(ValueError, match="MCAP output is written uncompressed"):
        BagWriter(tmp_path / "c.mcap", compression="bz2")


def test_not_a_bag_is_one_line_and_analyse_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    p = tmp_path / "x.txt"
    p.write_text("hello, these are notes\n")
    with pytest.raises(BagError) as ei:
        read_trial(p)
    msg = str(ei.value)
    assert "\n" not in msg and msg.startswith(f"{p}: not a bag")
    assert "'#ROSBAG V2.0'" in msg and "metadata.yaml" in msg and "MCAP" in msg
    assert cli.main(["analyse", str(p), "--json"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "not a bag" in err and "Traceback" not in err


def test_folders_that_are_not_rosbag2(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagError, match="a directory, not a bag"):
        read_trial(tmp_path / "empty")
    (tmp_path / "nometa").mkdir()
    (tmp_path / "nometa" / "x.db3").write_bytes(b"SQLite format 3\x00")
    with pytest.raises(BagError, match="without its metadata.yaml"):
        read_trial(tmp_path / "nometa")
    with pytest.raises(BagError, match="SQLite file"):
        read_trial(tmp_path / "nometa" / "x.db3")


def test_ros1_profile_mcap_reads_like_the_bag(tmp_path: Path) -> None:
    a, b = tmp_path / "s.bag", tmp_path / "s1.mcap"
    tf.write_sine_bag(a, ground_truth=True)
    bag_to_ros1_mcap(a, b)
    assert bag_format(b) is BagFormat.MCAP
    ref, got = read_trial(a), read_trial(b)
    _same_trial(ref, got)
    assert got.topics[ref.navigation_topic].md5sum == ref.topics[ref.navigation_topic].md5sum
    assert metrics(analyse_trial(got)) == {**metrics(analyse_trial(ref)), "bag": str(b)}
    raw = b.read_bytes()
    b.write_bytes(raw[: len(raw) // 2])
    with pytest.raises(BagError, match="ROS 1 messages"):
        read_trial(b)
    half = read_trial(b, recover=True)           # the mcap library's record-by-record walk
    k = len(half.navigation)
    assert half.recovered and 0 < k < len(ref.navigation)
    assert np.array_equal(half.navigation.north, ref.navigation.north[:k])


def test_other_mcap_profiles_are_refused_clearly(tmp_path: Path) -> None:
    p = tmp_path / "s.mcap"
    tf.write_sine_bag(p)
    raw = bytearray(p.read_bytes())
    at = raw.index(b"ros2", 8)          # the header record's profile string
    raw[at:at + 4] = b"rosX"
    p.write_bytes(bytes(raw))
    with pytest.raises(BagError, match="neither 'ros2' nor 'ros1'"):
        read_trial(p)


@pytest.mark.parametrize("fraction", [0.05, 0.3, 0.5, 0.77, 0.99])
def test_truncated_mcap_is_a_bag_error_and_recoverable(tmp_path: Path, fraction: float) -> None:
    """Like the ROS 1 case (test_recover.py): a clear error naming --recover, and with
    recover=True the navigation written before the cut, equal to the full file's."""
    p = tmp_path / "s.mcap"
    tf.write_sine_bag(p)
    full = read_trial(p)
    raw = p.read_bytes()
    p.write_bytes(raw[: int(len(raw) * fraction)])
    with pytest.raises(BagError, match=f"MCAP file {p}") as ei:
        read_trial(p)
    msg = str(ei.value)
    assert "truncated" in msg and "--recover" in msg and "navigation read up to t=" in msg
    d = read_trial(p, recover=True)
    k = len(d.navigation)
    assert d.recovered and d.warnings and 0 < k <= len(full.navigation)      # 0.99: only the summary is cut
    assert np.array_equal(d.navigation.north, full.navigation.north[:k])
    assert np.array_equal(d.navigation.t, full.navigation.t[:k])


def test_an_mcap_cut_inside_its_header_says_it_cannot(tmp_path: Path) -> None:
    p = tmp_path / "s.mcap"
    tf.write_sine_bag(p)
    p.write_bytes(p.read_bytes()[:30])
    with pytest.raises(BagError, match="no navigation messages") as ei:
        read_trial(p, recover=True)
    assert len(str(ei.value).splitlines()) == 1


def test_damaged_rosbag2_metadata_is_a_bag_error(simulated: dict[str, Path], tmp_path: Path) -> None:
    import shutil

    d = tmp_path / "broken"
    shutil.copytree(simulated["rosbag2-sqlite3"], d)
    (d / "metadata.yaml").write_text("rosbag2_bagfile_information: {version: 9}\n")
    with pytest.raises(BagError, match="rosbag2 folder"):
        read_trial(d)


def test_fast_cdr_converters_equal_rosbags() -> None:
    """The byte-slicing CDR -> ROS 1 converters of the hot types against Typestore.cdr_to_ros1."""
    from g500_onshore import interfaces
    from g500_onshore.trials.bagio.viarosbags import fast_cdr_to_ros1, ros2_typestore
    from g500_onshore.trials.bagio.wire import (FLOAT64, NAVSTS, SETPOINTS, STRING, serialize_float64,
                                                serialize_navsts, serialize_setpoints, serialize_string)

    import navsts_samples as ns

    store = ros2_typestore()
    rng = np.random.default_rng(11)
    cases = [(NAVSTS, serialize_navsts(ns.random_sample(rng, fid_len=k), k)) for k in range(0, 17)]
    cases += [(SETPOINTS, serialize_setpoints(k, 12.5, "f" * (k % 9), rng.normal(size=k % 7))) for k in range(20)]
    cases += [(STRING, serialize_string("é" * k + "x" * (k % 5))) for k in range(20)]
    cases += [(FLOAT64, serialize_float64(v)) for v in (0.0, -1.5, float("nan"), 1e300)]
    for msgtype, ros1 in cases:
        md5 = interfaces.typestore().generate_msgdef(msgtype, ros_version=1)[1]
        fast = fast_cdr_to_ros1(msgtype, md5)
        assert fast is not None and fast_cdr_to_ros1(msgtype, "0" * 32) is None
        cdr = bytes(store.ros1_to_cdr(ros1, msgtype))
        want = bytes(store.cdr_to_ros1(cdr, msgtype))
        assert fast(cdr) == want, (msgtype, ros1)
        # ROS 1 bytes back except the header's seq, which rosbag2 does not carry
        assert want[4:] == ros1[4:] if msgtype in (NAVSTS, SETPOINTS) else want == ros1
        with pytest.raises((ValueError, IndexError, struct.error)):
            fast(cdr[:-4] if msgtype != STRING else cdr[:6])


def test_rosbag2_undecodable_topic_only_matters_when_used(tmp_path: Path) -> None:
    """A topic whose messages cannot be converted does not stop the trial; reading it as the
    navigation says which topic and why."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    from g500_onshore.records import NavSample
    from g500_onshore.params import load_topics
    from g500_onshore.trials.bagio import serialize_navsts
    from g500_onshore.trials.bagio.viarosbags import ros2_typestore
    from g500_onshore.trials.bagio.wire import FLOAT64, NAVSTS

    store = ros2_typestore()
    topics = load_topics()
    for bad_topic in ("/other/thing", topics.navigation):
        d = tmp_path / bad_topic.strip("/").replace("/", "_")
        with Writer(d, version=9, storage_plugin=StoragePlugin.SQLITE3) as w:
            nav = w.add_connection(topics.navigation, NAVSTS, typestore=store)
            other = w.add_connection("/other/thing", FLOAT64, typestore=store)
            for i in range(5):
                data = bytes(store.ros1_to_cdr(serialize_navsts(NavSample(float(i), float(i), 0.0, 4.0, 0.0)), NAVSTS))
                w.write(nav, i * 10**9, data if bad_topic != topics.navigation or i != 3 else data[:20])
                w.write(other, i * 10**9, b"\x00\x01\x00\x00\x01")
        if bad_topic == topics.navigation:
            with pytest.raises(BagError, match=f"topic {topics.navigation}: type {NAVSTS} a message cannot"):
                read_trial(d)
        else:
            data = read_trial(d)
            assert data.navigation.north.tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]
            assert data.topics["/other/thing"].count == 5
