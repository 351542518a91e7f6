"""``g500 soak`` when roslaunch refuses the launch: a clear error, not a wait for a master that
never comes (ros/soak.py). Runs the real roslaunch, so it is in the ROS part."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from g500_onshore.ros import soak

pytestmark = pytest.mark.rostest


def test_a_launch_roslaunch_refuses_ends_the_soak_with_its_reason(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_HOSTNAME"):   # run_soak sets them for its node
        monkeypatch.setenv(k, os.environ.get(k, ""))
    monkeypatch.setattr(soak, "LAUNCH", tmp_path / "missing" / "demo.launch")
    out = tmp_path / "run"
    assert soak.run_soak(str(out), wall_timeout=120.0) == 2
    err = capsys.readouterr().err
    assert "g500 soak: error: roslaunch exited with status 1 before the mission started" in err
    assert "is not a launch file name" in err and str(out / "roslaunch.log") in err   # roslaunch's own words
    assert not (out / "soak.json").exists()
    left = subprocess.run(["pgrep", "-f", "g500_onshore.bench.soak_reference"], capture_output=True, text=True)
    assert left.stdout.strip() == "", "the soak's peer outlived the soak"
