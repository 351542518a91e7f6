"""bagio.read: read_trial on Debian rosbag bags, foreign files, missing navigation; topics."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from g500_onshore import interfaces
from g500_onshore.records import Command, NavSample
from g500_onshore.params import load_topics
from g500_onshore.trials.bagio import BagError, BagWriter, read_trial


def test_load_topics_defaults_and_errors(tmp_path: Path) -> None:
    t = load_topics()
    assert t.navigation == "/girona500/navigator/navigation"
    assert t.ground_truth == "/girona500/sim/ground_truth"
    bad = tmp_path / "t.yaml"
    bad.write_text("navigaton: /x\n")
    with pytest.raises(ValueError, match="topics.navigaton"):
        load_topics(bad)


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


@pytest.mark.parametrize("content, what", [
    (b"", "empty"),
    (b"SQLite format 3\x00" + b"\x00" * 100, "an SQLite file, not a ROS 1 bag"),
    (b"hello world, this is text\n", "not a bag .not a ROS 1 bag"),
    (b"\x89MCAP0\r\n" + b"\x00" * 100, "MCAP file"),
    (b"#ROSBAG V1.2\n" + b"\x00" * 100, "version"),
])
def test_foreign_files(tmp_path: Path, content: bytes, what: str) -> None:
    p = tmp_path / "f.bag"
    p.write_bytes(content)
    with pytest.raises(BagError, match=what):
        read_trial(p)


def test_missing_file_and_unreadable_rosbag2_folder(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        read_trial(tmp_path / "none.bag")
    (tmp_path / "r2").mkdir()
    (tmp_path / "r2" / "metadata.yaml").write_text("x")
    with pytest.raises(BagError, match=f"rosbag2 folder {tmp_path / 'r2'}: cannot read it"):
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
