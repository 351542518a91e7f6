"""The bridge's persisted mission progress (gnc/mission_state.py): no ROS needed."""
from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np

from g500_onshore.gnc.mission_state import SAVE_PERIOD, StateFile, describe_snapshot, mission_key, saved_phase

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


def test_a_completed_mission_is_not_restored(tmp_path) -> None:
    path = tmp_path / "state.json"
    sf = StateFile(str(path), mission_key(WPS, "pathframe"))
    sf.save({"guidance": {"active_waypoint": 2, "phase": "done"}}, 3.0)
    assert sf.load()[0] is not None
    assert sf.load_unfinished() == (None, f"saved state {path}: that mission was completed; starting afresh")
    sf.save({"guidance": {"active_waypoint": 1, "phase": "turning"}}, 4.0)
    snap, how = sf.load_unfinished()
    assert saved_phase(snap) == "turning" and how == f"restored from {path}"


def test_snapshot_values_numpy_and_nan_survive(tmp_path) -> None:
    sf = StateFile(str(tmp_path / "s.json"), "k")
    sf.save({"x": np.array([1.0, np.nan]), "k": np.int64(3), "t": (1, 2)}, 0.0)
    got = sf.load()[0]
    assert got["x"][0] == 1.0 and np.isnan(got["x"][1]) and got["k"] == 3 and got["t"] == [1, 2]


def _progress(k: int, phase: str = "tracking") -> SimpleNamespace:
    return SimpleNamespace(active_waypoint=k, phase=phase, source="autonomy", mission_state="running")


def test_save_if_due_on_change_period_clock_jump_and_force(tmp_path) -> None:
    sf = StateFile(str(tmp_path / "s.json"), "k")
    saved = [t for t, k in [(0.0, 0), (0.1, 0), (0.2, 1), (0.3, 1)] if sf.save_if_due({"k": k}, _progress(k), t)]
    assert saved == [0.0, 0.2]                                      # the first, then the change
    assert not sf.save_if_due({}, _progress(1), 0.2 + SAVE_PERIOD - 0.01)
    assert sf.save_if_due({}, _progress(1), 0.2 + SAVE_PERIOD)      # unchanged: every SAVE_PERIOD
    assert sf.save_if_due({}, _progress(1), 1.0)                    # the clock went back
    assert sf.save_if_due({"last": True}, _progress(1), 1.0, force=True)
    assert sf.load()[0] == {"last": True}


def test_describe_snapshot() -> None:
    assert describe_snapshot({"guidance": {"active_waypoint": 2, "n_waypoints": 5, "phase": "tracking"}}) == \
        "was on waypoint 3 of 5 (tracking)"                      # index 2: waypoint 3, numbered 1..n
    assert describe_snapshot({"active_waypoint": 1}) == "was on waypoint 2"
    assert describe_snapshot({"guidance": {}}) == "mission progress restored"
    assert saved_phase({"phase": "done"}) == "done" and saved_phase({"guidance": {"phase": "idle"}}) == "idle"


# ---------------------------------------------------------------- issue 21: resume after a restart
def test_resume_after_restart_only_when_fresh_near_the_path_and_unlatched() -> None:
    from g500_onshore.gnc.mission_state import resume_after_restart

    ok, why = resume_after_restart(100.0, 104.0, 0.4)
    assert ok and "4.0 s old" in why
    assert not resume_after_restart(100.0, 200.0, 0.4)[0]             # stale state
    assert "off the path" in resume_after_restart(100.0, 104.0, -3.5)[1]
    assert not resume_after_restart(100.0, 104.0, float("nan"))[0]
    ok, why = resume_after_restart(100.0, 104.0, 0.1, latched="stop")
    assert not ok and "stop" in why


def test_saved_at_is_read_back(tmp_path) -> None:
    from g500_onshore.gnc.mission_state import StateFile

    f = StateFile(str(tmp_path / "s.json"), "k")
    f.save({"guidance": {"phase": "tracking"}}, 42.5)
    g = StateFile(str(tmp_path / "s.json"), "k")
    assert g.load()[0] is not None and g.saved_at == 42.5


def test_a_snapshot_function_is_called_only_when_a_save_is_due(tmp_path) -> None:
    """The bridge hands its snapshot as a function every cycle: it is made only for a save."""
    sf = StateFile(str(tmp_path / "s.json"), "k")
    made = []

    def snap() -> dict:
        made.append(1)
        return {"k": len(made)}

    assert sf.save_if_due(snap, _progress(0), 0.0)
    assert not sf.save_if_due(snap, _progress(0), 0.1) and not sf.save_if_due(snap, _progress(0), 0.2)
    assert len(made) == 1 and sf.load()[0] == {"k": 1}
