"""`g500 simulate` in-process: the JSON contract, the bag it writes, a bad scenario."""
from __future__ import annotations

import json

import pytest

from g500_onshore.cli import main


def test_cli_simulate_json_and_bag(tmp_path, capsys) -> None:
    bag = tmp_path / "sim.bag"
    rc = main(["simulate", "--scenario", "paper", "--bag", str(bag), "--json"])
    out = capsys.readouterr().out
    assert rc == 0
    lines = out.strip().splitlines()
    assert len(lines) == 1                          # --json: one object and nothing else
    s = json.loads(lines[0])
    for k in ("completed", "mission_time", "rmse", "mae", "sd", "max_abs", "nav_rmse", "depth_rmse"):
        assert k in s
    assert bag.stat().st_size > 10_000
    # the bag analyses to the same indicators (same samples, true position)
    rc = main(["analyse", str(bag), "--json"])
    a = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert rc == 0
    assert a["rmse"] == pytest.approx(s["rmse"], rel=0.02)
    assert a["samples"] == pytest.approx(s["samples"], rel=0.02)
    # the bag carries the mission flown: coverage completeness without --mission
    assert a["mission_source"] == "bag" and a["coverage_completeness"] == pytest.approx(100.0, abs=0.5)


def test_cli_simulate_bad_scenario_is_a_clear_error(capsys) -> None:
    rc = main(["simulate", "--scenario", "no-such-scenario"])
    err = capsys.readouterr().err
    assert rc == 2 and "scenario" in err and "Traceback" not in err
