"""Shared campaign files for the campaign tests (a short 2-waypoint mission, ~20 s simulated)."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

HERE = Path(__file__).resolve().parent
SHORT_MISSION = HERE / "short_mission.yaml"


def write_campaign(path: Path, **over) -> Path:
    data = {"name": "t", "mission": str(SHORT_MISSION), "scenario": "harsh",
            "grid": {"link.delay": [0.0, 0.3], "current.speed": [0.0, 0.2]}, "seeds": 2, "bars": {"rmse": 0.1}}
    data.update(over)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture
def campaign_file(tmp_path: Path) -> Path:
    return write_campaign(tmp_path / "campaign.yaml")


def worker_pid(_: object) -> int:
    """The process a pool job ran in (module-level, so a pool can pickle it)."""
    import os

    return os.getpid()


def write_broken_plant(path: Path) -> Path:
    """A plant coefficients file that the scenario parser accepts (it is a readable file) but
    that fails when a run loads it: such a run raises in its worker."""
    path.write_text("X_u: not a number\n")
    return path
