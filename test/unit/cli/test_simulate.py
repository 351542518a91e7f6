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


def test_max_time_is_named_as_the_reason_when_hit(capsys) -> None:
    rc = main(["simulate", "--max-time", "20"])
    out = capsys.readouterr().out
    assert rc == 1 and "NOT completed: time limit 20 s reached (--max-time)" in out.splitlines()[0]
    assert main(["simulate", "--max-time", "20", "--json"]) == 1
    s = json.loads(capsys.readouterr().out)
    assert s["completed"] is False and s["stop_reason"] == "time_limit" and s["max_time"] == 20.0
    assert s["stop"] == "time limit 20 s reached (--max-time)" and s["mission_time"] == pytest.approx(20.0)
    assert 1 <= s["final_waypoint"] < s["waypoints"]            # numbered 1..n: heading to that one


def test_set_changes_the_scenario_as_a_campaign_grid_does(capsys) -> None:
    argv = ["simulate", "--scenario", "harsh", "--max-time", "15", "--json"]
    main(argv)
    base = json.loads(capsys.readouterr().out)
    main(argv + ["--set", "link.delay=0.4", "--set", "current.speed=0.0"])
    changed = json.loads(capsys.readouterr().out)
    assert changed["rmse"] != base["rmse"]
    main(["simulate", "--set", "max_time=15", "--json"])
    s = json.loads(capsys.readouterr().out)
    assert s["max_time"] == 15.0 and s["stop"] == "time limit 15 s reached (--set max_time)"


@pytest.mark.parametrize("argv, named", [
    (["--set", "linkk.delay=1"], "scenario.linkk"),
    (["--set", "link.delay=-1"], "scenario.link.delay"),
    (["--set", "current=3"], "scenario.current"),
    (["--set", "noequals"], "--set"),
    (["--set", "link.delay=[1"], "--set"),
    (["--max-time", "0"], "--max-time"),
    (["--max-time", "1e9"], "config/limits.yaml"),
])
def test_bad_set_or_max_time_is_one_line(argv, named, capsys) -> None:
    try:
        rc = main(["simulate", *argv])
    except SystemExit as exc:                                 # argparse's own errors (Parser.error)
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and err.startswith("g500 simulate: error: ")
    assert named in err
