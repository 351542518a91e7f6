"""The campaign file and its grid: expansion, seeds, validation before any run starts."""
from __future__ import annotations

from pathlib import Path

import pytest

from g500_onshore.cli import main
from g500_onshore.params import ParameterError, parse_scenario
from g500_onshore.sim.campaign import apply_dotted, expand, load_campaign
from g500_onshore.sim.campaign.report import heatmap_axes

from campaign_fixtures import SHORT_MISSION, write_campaign


def test_expansion_is_the_product_of_the_grid_times_the_seeds(tmp_path: Path) -> None:
    f = write_campaign(tmp_path / "c.yaml", grid={"link.delay": [0.0, 0.15, 0.3], "current.direction_deg": [0, 90],
                                                  "navigation_noise.position": [0.0, 0.2]}, seeds=3, mode="paper")
    spec = load_campaign(f)
    runs = expand(spec)
    assert spec.runs == len(runs) == 3 * 2 * 2 * 3
    assert spec.seeds == (1, 2, 3)
    assert [r.index for r in runs] == list(range(len(runs)))
    assert len({r.key() for r in runs}) == len(runs)
    r = runs[-1]                                          # last of the product: last value of every key
    assert r.values == (0.3, 90, 0.2) and r.seed == 3
    sc = parse_scenario(r.scenario)
    assert (sc.link.delay, sc.current_direction_deg, sc.navigation_noise.position, sc.seed, sc.mode) == \
           (0.3, 90.0, 0.2, 3, "paper")
    assert sc.link.loss == 0.05 and sc.current_speed == 0.2      # the rest of the harsh base scenario
    assert runs[0].values == (0.0, 0, 0.0) and runs[0].seed == 1


def test_seed_list_and_default_mission(tmp_path: Path) -> None:
    data_f = write_campaign(tmp_path / "c.yaml", seeds=[7, 11], grid={})
    spec = load_campaign(data_f)
    assert [r.seed for r in expand(spec)] == [7, 11]
    f2 = tmp_path / "d.yaml"
    f2.write_text("name: d\nscenario: paper\n")
    spec2 = load_campaign(f2)
    assert spec2.mission_source == "" and spec2.mission.coverage is not None and spec2.runs == 1


def test_apply_dotted_copies_and_creates_sections() -> None:
    base = {"link": {"delay": 0.1}}
    out = apply_dotted(base, "current.speed", 0.4)
    assert out == {"link": {"delay": 0.1}, "current": {"speed": 0.4}} and base == {"link": {"delay": 0.1}}
    with pytest.raises(ParameterError, match="campaign.grid.seed.x"):
        apply_dotted({"seed": 1}, "seed.x", 2)


@pytest.mark.parametrize("grid, seeds, bars, named", [
    ({"link.dleay": [0.1]}, 1, None, "campaign.grid.link.dleay = 0.1"),
    ({"link.loss": [0.1, 1.5]}, 1, None, "campaign.grid.link.loss = 1.5"),
    ({"current.speed": [-0.2]}, 1, None, "scenario.current.speed"),
    ({"current.speed": []}, 1, None, "campaign.grid.current.speed"),
    ({"current.speed": 0.2}, 1, None, "campaign.grid.current.speed"),
    ({"seed": [1, 2]}, 1, None, "campaign.grid.seed"),
    ({"wind.speed": [1.0]}, 1, None, "scenario.wind"),
    ({}, 0, None, "campaign.seeds"),
    ({}, [1, 1], None, "campaign.seeds"),
    ({}, 1, {"rmsee": 0.1}, "campaign.bars.rmsee"),
])
def test_bad_campaign_is_one_error_naming_it(tmp_path: Path, grid, seeds, bars, named) -> None:
    f = write_campaign(tmp_path / "c.yaml", grid=grid, seeds=seeds, bars=bars)
    with pytest.raises(ParameterError) as e:
        load_campaign(f)
    assert named in str(e.value)


def test_cli_bad_grid_exits_2_with_one_line_before_any_run(tmp_path: Path, capsys) -> None:
    f = write_campaign(tmp_path / "c.yaml", grid={"link.delay": [0.0, "slow"]})
    out = tmp_path / "out"
    assert main(["campaign", str(f), "--workers", "1", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("g500 campaign: error:") and "campaign.grid.link.delay = slow" in err[0]
    assert not out.exists()


def test_missing_mission_file_is_named(tmp_path: Path) -> None:
    f = write_campaign(tmp_path / "c.yaml", mission="nowhere.yaml")
    with pytest.raises(ParameterError, match="campaign.mission"):
        load_campaign(f)


def test_files_are_found_beside_the_campaign(tmp_path: Path) -> None:
    (tmp_path / "m.yaml").write_text(SHORT_MISSION.read_text())
    (tmp_path / "s.yaml").write_text("name: mine\nlink: {delay: 0.2}\n")
    spec = load_campaign(write_campaign(tmp_path / "c.yaml", mission="m.yaml", scenario="s.yaml", grid={}))
    assert parse_scenario(expand(spec)[0].scenario).link.delay == 0.2
    assert spec.mission.waypoints is not None and len(spec.mission.waypoints) == 2


def test_heatmap_axes_are_the_keys_with_most_values() -> None:
    grid = [("a", [1, 2]), ("b", [1, 2, 3, 4]), ("c", [1, 2, 3]), ("d", [1, 2, 3])]
    assert heatmap_axes(grid) == ([1, 2], [0, 3])
    assert heatmap_axes([("a", [1])]) == ([0], [])


@pytest.mark.parametrize("section, key", [("link", "dealy"), ("current", "speeed")])
def test_the_scenario_parser_names_an_unknown_key_in_link_and_current(section, key) -> None:
    with pytest.raises(ParameterError, match=f"scenario.{section}.{key}"):
        parse_scenario({section: {key: 0.1}})
