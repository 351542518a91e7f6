"""report.html from given rows (no missions flown): one heat map per value of the other keys,
or their worst case; the worst runs first, each with a replay command and its scenario file."""
from __future__ import annotations

import math
from pathlib import Path

import yaml

from g500_onshore.params import parse_scenario
from g500_onshore.sim.campaign import CampaignOutcome, expand, load_campaign
from g500_onshore.sim.campaign.report import worst_runs, write_report
from g500_onshore.sim.campaign.results import columns

from campaign_fixtures import write_campaign

REPO = Path(__file__).resolve().parents[4]


def _outcome(tmp_path: Path, grid: dict, seeds: int = 1) -> CampaignOutcome:
    spec = load_campaign(write_campaign(tmp_path / "c.yaml", grid=grid, seeds=seeds))
    runs = expand(spec)
    out = CampaignOutcome(spec, tmp_path / "out", runs)
    out.out.mkdir()
    for r in runs:
        rmse = 0.01 * (r.index + 1)
        row = {**dict(zip(spec.keys, r.values)), "seed": r.seed, "completed": r.index != 1, "mission_time": 20.0,
               "rmse": rmse if r.index != 1 else math.nan, "mae": rmse, "sd": rmse, "max_abs": rmse,
               "depth_rmse": 0.01, "saturation_share": 0.0, "wall_time": 0.1, "passed": r.index != 1,
               "error": "ValueError: boom" if r.index == 1 else ""}
        out.rows[r.index] = {c: row[c] for c in columns(spec.keys)}
    return out


def test_one_map_per_value_of_the_third_key(tmp_path: Path) -> None:
    o = _outcome(tmp_path, {"link.delay": [0.0, 0.1, 0.2], "current.speed": [0.0, 0.2, 0.4],
                            "link.loss": [0.0, 0.1]})
    html = write_report(o).read_text()
    assert html.count("<img") == 2 and "link.loss = 0.1 (mean over seeds)" in html


def test_one_worst_case_map_when_the_others_have_many_combinations(tmp_path: Path) -> None:
    o = _outcome(tmp_path, {"link.delay": [0.0, 0.1, 0.2], "current.speed": [0.0, 0.2, 0.4],
                            "link.loss": [0.0, 0.1, 0.2], "current.direction_deg": [0, 90, 180]})
    html = write_report(o).read_text()
    assert html.count("<img") == 1 and "worst case over link.loss, current.direction_deg" in html


def test_worst_runs_first_with_their_scenario_saved(tmp_path: Path) -> None:
    o = _outcome(tmp_path, {"link.delay": [0.0, 0.1, 0.2, 0.3]}, seeds=3)
    order = worst_runs(o.rows)
    assert len(order) == 10 and order[0] == 1 and order[1:4] == [11, 10, 9]   # the error, then highest RMSE
    write_report(o)
    saved = yaml.safe_load((o.out / "worst" / "run-0011.yaml").read_text())
    assert saved == o.runs[11].scenario and parse_scenario(saved).link.delay == 0.3 and saved["seed"] == 3
    assert not (o.out / "worst" / "run-0000.yaml").exists()                    # the best two are not worst


def test_the_example_campaign_is_valid() -> None:
    spec = load_campaign(REPO / "config" / "campaigns" / "example.yaml")
    assert spec.runs == len(expand(spec)) > 1 and spec.bars
