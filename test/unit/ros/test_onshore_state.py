"""The bridge's persisted mission progress (ros/onshore_node.StateFile), without a ROS master."""
from __future__ import annotations

import json

import pytest

pytest.importorskip("rospy")

from g500_onshore.ros.onshore_node import StateFile, _rejection, mission_key  # noqa: E402

WPS = [(0.0, 0.0, 4.0), (40.0, 20.0, 4.0), (35.0, 30.0, 4.0)]


def test_roundtrip(tmp_path) -> None:
    sf = StateFile(str(tmp_path / "sub" / "state.json"), mission_key(WPS, "pathframe"))
    assert sf.load()[0] is None and "no saved state" in sf.load()[1]
    snap = {"guidance": {"active_waypoint": 2, "phase": "tracking", "n_waypoints": 3}}
    sf.save(snap, 12.5)
    got, how = sf.load()
    assert got == snap and "restored" in how
    assert json.loads((tmp_path / "sub" / "state.json").read_text())["saved_at"] == 12.5
    assert not [p for p in (tmp_path / "sub").iterdir() if p.name.startswith(".bridge_state.")]


def test_foreign_corrupt_and_disabled(tmp_path) -> None:
    path = tmp_path / "state.json"
    StateFile(str(path), mission_key(WPS, "pathframe")).save({"guidance": {}}, 1.0)
    other = StateFile(str(path), mission_key(WPS[:2], "pathframe"))
    assert other.load() == (None, f"saved state {path} belongs to another mission; ignored")
    assert StateFile(str(path), mission_key(WPS, "paper")).load()[0] is None   # another mode
    path.write_text("{not json")
    snap, how = StateFile(str(path), mission_key(WPS, "pathframe")).load()
    assert snap is None and "unreadable" in how
    path.write_text(json.dumps({"version": 99, "snapshot": {}}))
    assert "unknown format" in StateFile(str(path), mission_key(WPS, "pathframe")).load()[1]
    off = StateFile("", "k")
    assert off.load() == (None, "persistence disabled")
    off.save({"x": 1}, 0.0)   # no-op


def test_mission_key_is_stable_and_discriminating() -> None:
    assert mission_key(WPS, "paper") == mission_key([list(w) for w in WPS], "paper")
    assert mission_key(WPS, "paper") != mission_key(WPS[::-1], "paper")


def test_rejection_reads_core_answers() -> None:
    from g500_onshore.gnc.navigation import Verdict

    assert _rejection(None) is None and _rejection(True) is None
    assert _rejection((False, "too few axes")) == "too few axes"
    assert _rejection((True, "fine")) is None
    assert _rejection(Verdict(False, "non-finite")) == "non-finite"   # a NamedTuple: truthy, yet rejected
    assert _rejection(Verdict(True, "accepted")) is None
