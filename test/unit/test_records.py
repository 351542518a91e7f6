"""records.py: the shared records, the Progress JSON codec and the one JSON convention."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from g500_onshore.records import (PROGRESS_KEYS, Driver, MissionState, Phase, Progress, json_safe,
                                  split_stamp)


def full() -> Progress:
    return Progress(t=3.0, source=Driver.AUTONOMY, mission_state=MissionState.RUNNING, phase=Phase.TURNING,
                    segment=1, start=(0.0, 0.0, 4.0), target=(10.0, 0.0, 4.0), active_waypoint=2,
                    n_waypoints=6, reason="", cross_track=0.25, along_track=3.5, psi_d=0.5, saturated=True,
                    frame_id="girona500/base_link", clock="navigation stamps 0.8 s behind the bridge's clock")


def test_progress_round_trips_through_strict_json() -> None:
    p = full()
    text = p.to_json()
    assert json.loads(text)["active_waypoint"] == 2
    assert Progress.from_json(text) == p
    assert set(json.loads(text)) == set(PROGRESS_KEYS)


def test_progress_json_has_every_key_and_writes_nan_as_null() -> None:
    text = Progress(t=1.0).to_json()
    rec = json.loads(text)
    assert set(rec) == set(PROGRESS_KEYS)
    assert "NaN" not in text
    assert rec["cross_track"] is None and rec["psi_d"] is None and rec["start"] is None
    assert rec["source"] == "idle" and rec["mission_state"] == "idle" and rec["phase"] == "tracking"
    back = Progress.from_json(text)
    assert math.isnan(back.cross_track) and math.isnan(back.along_track) and back.start is None


@pytest.mark.parametrize("mode, source, state", [
    ("autonomy", Driver.AUTONOMY, MissionState.RUNNING),
    ("joystick", Driver.JOYSTICK, MissionState.IDLE),
    ("safety", Driver.SAFETY, MissionState.IDLE),
    ("paused", Driver.IDLE, MissionState.PAUSED),
    ("aborted", Driver.IDLE, MissionState.ABORTED),
    ("done", Driver.IDLE, MissionState.COMPLETED),
    ("idle", Driver.IDLE, MissionState.IDLE),
])
def test_old_records_with_a_mode_key_read_back(mode: str, source: Driver, state: MissionState) -> None:
    old = {"t": 2.0, "segment": 0, "start": [0, 0, 4], "target": [40, 0, 4], "active_waypoint": 1,
           "n_waypoints": 3, "phase": "tracking", "mode": mode, "reason": "", "cross_track": None,
           "psi_d": 0.1, "saturated": False}
    p = Progress.from_mapping(old)
    assert (p.source, p.mission_state) == (source, state)
    assert p.start == (0.0, 0.0, 4.0) and math.isnan(p.cross_track) and p.psi_d == 0.1


def test_old_bridge_records_with_source_and_mode_take_source_for_who_drives() -> None:
    p = Progress.from_json('{"t": 1, "mode": "paused", "source": "safety", "phase": "done"}')
    assert p.source is Driver.SAFETY and p.mission_state is MissionState.PAUSED and p.phase is Phase.DONE


def test_malformed_values_take_the_defaults() -> None:
    p = Progress.from_mapping({"t": "x", "segment": True, "start": [1, 2], "source": "pilot", "phase": 3,
                               "saturated": "yes", "reason": 5})
    assert math.isnan(p.t) and p.segment == -1 and p.start is None
    assert p.source is Driver.IDLE and p.phase is Phase.TRACKING and p.saturated is False and p.reason == ""
    with pytest.raises(ValueError):
        Progress.from_json("[1, 2]")


def test_enums_compare_as_their_strings() -> None:
    assert Driver.AUTONOMY == "autonomy" and MissionState.COMPLETED == "completed" and Phase.DONE == "done"
    assert f"{Driver.JOYSTICK}" == "joystick"
    assert json_safe({"d": Driver.STOP}) == {"d": "stop"}


def test_json_safe() -> None:
    assert json_safe({"rmse": float("nan"), "wp": (1.0, 2), "ok": True, "inf": -math.inf}) == \
        {"rmse": None, "wp": [1.0, 2], "ok": True, "inf": None}
    assert json_safe(np.array([1.0, np.nan])) == [1.0, None]
    assert json_safe(np.float32(0.5)) == 0.5


def test_split_stamp() -> None:
    assert split_stamp(12.5) == (12, 500000000)
    assert split_stamp(0.9999999999) == (1, 0)
    for bad in (-1.0, math.nan, math.inf, 2.0**32):
        with pytest.raises(ValueError):
            split_stamp(bad)


def test_bag_progress_round_trip_old_and_new(tmp_path) -> None:
    """The bag writer writes Progress as strict JSON; the reader decodes new and old records alike."""
    from g500_onshore.records import NavSample
    from g500_onshore.trials.bagio import BagWriter, ProgressSeries, read_trial

    new = Progress(t=1.0, source=Driver.AUTONOMY, mission_state=MissionState.RUNNING, segment=0,
                   start=(0.0, 0.0, 4.0), target=(10.0, 0.0, 4.0), active_waypoint=1, n_waypoints=2)
    old = {"t": 2.0, "segment": 0, "mode": "aborted", "phase": "tracking", "cross_track": None}
    p = tmp_path / "p.bag"
    with BagWriter(p) as w:
        for i in range(5):
            w.nav(1.0 + 0.1 * i, NavSample(1.0 + 0.1 * i, 0.0, 0.0, 4.0, 0.0, latitude=41.7, longitude=3.0))
        w.progress(1.0, new)
        w.progress(2.0, old)
    pr = read_trial(p, progress=False).progress
    assert pr is not None and list(pr.source) == ["autonomy", "idle"]
    assert list(pr.mission_state) == ["running", "aborted"]
    assert np.isnan(pr.cross_track).all() and pr.active_waypoint[0] == 1
    assert "NaN" not in (tmp_path / "p.bag").read_bytes().decode("latin-1")
    again = ProgressSeries.from_records([1.0], [new.as_dict()])
    assert list(again.source) == ["autonomy"]


def test_progress_carries_the_cola2_vehicle_fields() -> None:
    p = Progress(t=1.0, output_mode="body_force", sent="body_force", heartbeat_age=0.7, captain="IDLE",
                 vehicle_recovery="NONE")
    back = Progress.from_json(p.to_json())
    assert back == p
    old = Progress.from_json('{"t": 1.0, "source": "autonomy"}')       # a record written before them
    assert old.output_mode == "" and math.isnan(old.heartbeat_age)
