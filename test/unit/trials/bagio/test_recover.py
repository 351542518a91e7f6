"""bagio.recover and bagio.index: the scan equals the index; truncated, unindexed and damaged bags."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from g500_onshore.records import NavSample
from g500_onshore.trials.bagio import BagError, BagWriter, read_trial
from g500_onshore.trials.bagio.index import open_raw
from g500_onshore.trials.bagio.recover import scan

import trial_fixtures as tf


def test_sequential_scan_equals_indexed_read(tmp_path: Path) -> None:
    p = tmp_path / "s.bag"
    tf.write_sine_bag(p, ground_truth=True)
    raw = p.read_bytes()
    idx = open_raw(p, lambda: None)
    scanned = scan(raw, "test", None)
    for cid in idx.conns:
        a = np.concatenate(idx.starts[cid]), np.concatenate(idx.lengths[cid]), np.concatenate(idx.times[cid])
        b = scanned.starts[cid][0], scanned.lengths[cid][0], scanned.times[cid][0]
        oa, ob = np.argsort(a[2], kind="stable"), np.argsort(b[2], kind="stable")
        for x, y in zip(a, b):
            assert np.array_equal(x[oa], y[ob])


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
    w.abort()                # the recorder dies: no index written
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
