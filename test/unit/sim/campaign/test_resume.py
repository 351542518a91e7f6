"""A campaign folder is resumed only by its own campaign (issue 22): campaign.json keeps the
fingerprint of everything that shapes a run; a rerun of another campaign into it stops with
one line saying what differs (exit 2, results.csv untouched); ``--force`` moves the old
outputs to a dated subfolder and gives the new campaign's own figures."""
from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

from g500_onshore.cli import main
from g500_onshore.params import CONFIG_DIR
from g500_onshore.sim.campaign import load_campaign
from g500_onshore.sim.campaign.fingerprint import differences, fingerprint

from campaign_fixtures import write_campaign

GRID = {"link.delay": [0.0, 0.3]}


def _campaign(tmp_path: Path, name: str = "c.yaml", **over) -> Path:
    data = {"grid": GRID, "seeds": 1, "bars": {"rmse": 0.1}}
    data.update(over)
    return write_campaign(tmp_path / name, **data)


def _run(capsys, f: Path, out: Path, *extra: str) -> tuple[int, dict | None, str]:
    rc = main(["campaign", str(f), "--workers", "1", "--out", str(out), "--json", *extra])
    got = capsys.readouterr()
    return rc, (json.loads(got.out) if got.out.strip() else None), got.err


def _figures(s: dict) -> dict:
    return {(r["link.delay"], r["seed"]): (r["completed"], r["mission_time"], r["rmse"], r["max_abs"])
            for r in s["results"]}


def test_another_scenario_is_refused_with_what_differs_and_force_gives_its_own_figures(tmp_path: Path,
                                                                                        capsys) -> None:
    out = tmp_path / "out"
    harsh, paper = _campaign(tmp_path, scenario="harsh"), _campaign(tmp_path, "p.yaml", scenario="paper")
    rc, first, _ = _run(capsys, harsh, out)
    assert first is not None and first["finished"] == 2
    before = (out / "results.csv").read_text()
    assert "fingerprint" in json.loads((out / "campaign.json").read_text())

    rc, s, err = _run(capsys, paper, out)
    assert rc == 2 and s is None
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("g500 campaign: error: ")
    assert "another campaign" in lines[0] and "scenario harsh -> paper" in lines[0] and "--force" in lines[0]
    assert (out / "results.csv").read_text() == before            # nothing appended, nothing skipped

    rc, forced, err = _run(capsys, paper, out, "--force")
    assert forced is not None and forced["skipped"] == 0 and forced["finished"] == 2 and forced["scenario"] == "paper"
    rc, fresh, _ = _run(capsys, paper, tmp_path / "fresh")
    assert _figures(forced) == _figures(fresh) != _figures(first)  # the new campaign's own figures
    kept = list(out.glob("previous-*"))
    assert len(kept) == 1 and (kept[0] / "results.csv").read_text() == before and "previous-" in err
    rows = list(csv.reader((out / "results.csv").open()))
    assert len(rows) == 3 and rows.count(rows[0]) == 1               # one header, one grid


def test_another_grid_never_appends_a_second_grid(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    _run(capsys, _campaign(tmp_path), out)
    before = (out / "results.csv").read_text()
    rc, _, err = _run(capsys, _campaign(tmp_path, "g.yaml", grid={"link.delay": [0.0, 0.15]}), out)
    assert rc == 2 and "grid" in err and len(err.strip().splitlines()) == 1
    rc, _, err = _run(capsys, _campaign(tmp_path, "s.yaml", seeds=2), out)
    assert rc == 2 and "seeds [1] -> [1,2]" in err
    assert (out / "results.csv").read_text() == before


def test_the_same_campaign_resumes(tmp_path: Path, capsys) -> None:
    out, f = tmp_path / "out", _campaign(tmp_path)
    _, first, _ = _run(capsys, f, out)
    rc, again, err = _run(capsys, f, out)
    assert again is not None and again["skipped"] == 2 and _figures(again) == _figures(first)


def test_a_changed_plant_file_is_a_change_of_campaign(tmp_path: Path, capsys) -> None:
    plant = tmp_path / "plant.yaml"
    shutil.copy(CONFIG_DIR / "coefficients_previous.yaml", plant)
    f = _campaign(tmp_path, grid={"plant.coefficients": [str(plant)]})
    out = tmp_path / "out"
    _run(capsys, f, out)
    plant.write_text(plant.read_text().replace("X_u: -40.0", "X_u: -45.0"))     # one coefficient edited
    rc, _, err = _run(capsys, f, out)
    assert rc == 2 and "configuration" in err and str(plant) in err


def test_results_without_a_fingerprint_are_another_campaign(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").write_text("link.delay,seed\n0.0,1\n")
    rc, _, err = _run(capsys, _campaign(tmp_path), out)
    assert rc == 2 and "no campaign.json" in err


def test_the_fingerprint_names_every_part(tmp_path: Path) -> None:
    spec = load_campaign(_campaign(tmp_path, mode="paper"))
    fp = fingerprint(spec)
    assert {"version", "scenario", "mission", "mode", "grid", "seeds", "bars", "config"} <= set(fp)
    assert {"config/vehicle.yaml", "config/controller.yaml", "config/bridge.yaml",
            "config/coefficients_current.yaml"} <= set(fp["config"])
    assert differences(fp, fp) == []
    assert differences({**fp, "version": "0.0.1"}, fp) == [f"version 0.0.1 -> {fp['version']}"]
    other = {**fp, "config": {**fp["config"], "config/controller.yaml": "0"}}
    assert differences(other, fp) == ["configuration config/controller.yaml"]
    edited = load_campaign(_campaign(tmp_path, "e.yaml", mode="pathframe"))
    assert differences(fp, fingerprint(edited)) == ["mode paper -> pathframe"]


def test_workers_beyond_the_cpus_are_clamped_and_said_truthfully(tmp_path: Path, capsys) -> None:
    from g500_onshore.sim.campaign import default_workers

    n = default_workers()
    main(["campaign", str(_campaign(tmp_path)), "--workers", "64", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert f"--workers 64: this machine has {n} CPU{'s' if n != 1 else ''}, using {n}" in err
    assert f"local pool of {n} worker" in err and "pool of 64" not in err
    # figures without float noise: at most 12 significant digits (230.2, not 230.20000000000002)
    rows = list(csv.DictReader((tmp_path / "o" / "results.csv").open()))
    for r in rows:
        for k in ("mission_time", "rmse", "mae", "sd", "max_abs", "wall_time"):
            digits = r[k].lstrip("-").split("e")[0].replace(".", "").lstrip("0")
            assert r[k] and len(digits) <= 12, (k, r[k])


def test_the_plant_files_are_those_every_run_flies(tmp_path: Path) -> None:
    from g500_onshore.sim.campaign.fingerprint import plant_names
    from g500_onshore.sim.campaign.grid import expand

    for grid in ({"plant.coefficients": ["previous", "config/plants/perturbed_1.yaml"]},
                 {"plant": [{"coefficients": "config/plants/perturbed_2.yaml"}, {"thrust_scale": 0.9}]},
                 {"link.delay": [0.0]}):
        spec = load_campaign(_campaign(tmp_path, grid=grid))
        flown = {str((r.scenario.get("plant") or {}).get("coefficients", "current")) for r in expand(spec)}
        assert flown <= plant_names(spec), grid           # (the base scenario's own is there too)
