"""trials/analysis/legs.py: who drove each sample and which leg it was on (the age rules)."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from g500_onshore.trials.analysis.legs import (PROGRESS_MAX_AGE, SETPOINT_MAX_AGE, legs_from_progress,
                                               mission_plan, sources_from_setpoints)
from g500_onshore.trials.bagio import BagError


class _Series(SimpleNamespace):
    def __len__(self) -> int:
        return len(self.t)


def test_the_driver_from_the_setpoints_frame_ids() -> None:
    sp = _Series(t=np.array([0.0, 1.0, 2.0]), frame_id=np.array(["girona500/base_link", "open_loop", "radio_open_loop"]))
    t = np.array([-0.5, 0.5, 1.5, 2.0 + SETPOINT_MAX_AGE, 2.0 + SETPOINT_MAX_AGE + 0.1])
    src = sources_from_setpoints(SimpleNamespace(setpoints=sp), t)
    assert src.tolist() == ["idle", "autonomy", "joystick", "joystick", "idle"]
    assert sources_from_setpoints(SimpleNamespace(setpoints=None), t).tolist() == ["autonomy"] * 5


def test_a_sample_takes_the_latest_progress_record_unless_too_old() -> None:
    leg = np.array([[0.0, 0.0, 4.0], [20.0, 0.0, 4.0]])
    pr = _Series(t=np.array([1.0, 2.0]), start=np.array([leg[0], leg[1]]), target=np.array([leg[1], leg[0]]),
                 phase=np.array(["tracking", "turning"], dtype=object),
                 source=np.array(["autonomy", "joystick"], dtype=object), psi_d=np.array([0.0, np.pi]),
                 active_waypoint=np.array([1.0, np.nan]))
    legs = legs_from_progress(SimpleNamespace(progress=pr), np.array([0.5, 1.5, 2.0, 2.0 + PROGRESS_MAX_AGE + 0.1]))
    assert legs.phase.tolist() == ["", "tracking", "turning", ""]
    assert legs.source.tolist() == ["", "autonomy", "joystick", ""]
    assert legs.active.tolist() == [-1, 1, -1, -1]
    assert np.array_equal(legs.target[1], leg[1]) and np.isnan(legs.target[0]).all() and np.isnan(legs.target[3]).all()


def test_without_mission_or_path_the_replay_asks_for_the_mission() -> None:
    with pytest.raises(BagError, match="--mission"):
        mission_plan(None, SimpleNamespace(waypoints=None))
    wps, radii, tols, how = mission_plan(None, SimpleNamespace(waypoints=np.array([[0.0, 0.0, 4.0], [10.0, 0.0, 4.0]])))
    assert len(wps) == len(radii) == len(tols) == 2 and "path topic" in how
