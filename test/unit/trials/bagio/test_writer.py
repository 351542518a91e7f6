"""bagio.writer: every stream of the layout written and read back; overwrite; compression."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from g500_onshore.records import Command, JoySample, NavSample
from g500_onshore.trials.bagio import BagWriter, read_trial

import trial_fixtures as tf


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
