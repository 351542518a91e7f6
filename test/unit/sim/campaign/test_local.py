"""Campaigns on the local process pool: same figures for 1 and 2 workers, a run that raises is
recorded and the campaign goes on, results.csv / campaign.json / report.html, resume, Ctrl-C."""
from __future__ import annotations

import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from g500_onshore.cli import main
from g500_onshore.sim.campaign import LocalPool, load_campaign, run_campaign
from g500_onshore.sim.campaign.results import columns, round_float
from g500_onshore.sim.campaign.runs import warm_up

from campaign_fixtures import write_broken_plant, write_campaign

FIGURES = ("completed", "mission_time", "rmse", "mae", "sd", "max_abs", "depth_rmse", "saturation_share",
           "passed", "error")


def _fly(spec, out: Path, workers: int):
    with LocalPool(workers, initializer=warm_up) as pool:
        return run_campaign(spec, pool, out, clock=time.perf_counter, progress=False)


def _figures(rows):
    """Every run's figures but its wall time, keyed by its grid values and seed."""
    return {tuple(json.dumps(v) for k, v in r.items() if k not in FIGURES + ("wall_time",)):
            tuple("nan" if isinstance(r[k], float) and math.isnan(r[k]) else r[k] for k in FIGURES) for r in rows}


def _csv(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


def test_one_and_two_workers_give_identical_figures_per_run(campaign_file: Path, tmp_path: Path) -> None:
    spec = load_campaign(campaign_file)
    one = _fly(spec, tmp_path / "one", 1)
    two = _fly(spec, tmp_path / "two", 2)
    assert len(one.rows) == len(two.rows) == spec.runs == 8
    assert _figures(one.ordered()) == _figures(two.ordered())
    rm = {(r["link.delay"], r["current.speed"], r["seed"]): r["rmse"] for r in one.ordered()}
    assert rm[(0.0, 0.0, 1)] != rm[(0.0, 0.0, 2)]            # the seed matters ...
    assert rm[(0.0, 0.0, 1)] < rm[(0.3, 0.2, 1)]              # ... and so does the case
    # the csv holds the same rows, every column of the spec
    rows = _csv(tmp_path / "two" / "results.csv")
    assert list(rows[0]) == columns(spec.keys) == ["link.delay", "current.speed", "seed", "completed",
                                                   "mission_time", "rmse", "mae", "sd", "max_abs", "depth_rmse",
                                                   "saturation_share", "wall_time", "passed", "error"]
    assert sorted(float(r["rmse"]) for r in rows) == sorted(r["rmse"] for r in two.ordered())


def test_a_run_that_raises_is_recorded_and_the_campaign_goes_on(tmp_path: Path) -> None:
    bad = str(write_broken_plant(tmp_path / "broken_plant.yaml"))
    f = write_campaign(tmp_path / "c.yaml", grid={"plant.coefficients": ["current", bad, "previous"]}, seeds=1)
    out = _fly(load_campaign(f), tmp_path / "out", 2)
    rows = {r["plant.coefficients"]: r for r in out.ordered()}
    assert len(rows) == 3
    assert rows[bad]["error"].startswith("ParameterError") and not rows[bad]["completed"] and not rows[bad]["passed"]
    assert math.isnan(rows[bad]["rmse"])
    assert rows["current"]["completed"] and rows["previous"]["completed"] and rows["current"]["error"] == ""
    assert [r["error"] != "" for r in _csv(tmp_path / "out" / "results.csv")].count(True) == 1


def test_cli_json_report_and_replay(campaign_file: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    rc = main(["campaign", str(campaign_file), "--workers", "2", "--out", str(out), "--json"])
    s = json.loads(capsys.readouterr().out)
    assert rc == (0 if s["passed"] == s["runs"] else 1)
    assert {"name", "runs", "completed", "passed", "failed", "wall_time", "out", "results"} <= set(s)
    assert s["name"] == "t" and s["runs"] == 8 and len(s["results"]) == 8 and s["out"] == str(out)
    assert all(list(r) == columns(["link.delay", "current.speed"]) for r in s["results"])
    assert len(s["failed"]) == 8 - s["passed"] and s["passed"] == sum(r["passed"] for r in s["results"])
    failed = {(f["link.delay"], f["current.speed"], f["seed"]) for f in s["failed"]}
    assert failed == {(r["link.delay"], r["current.speed"], r["seed"]) for r in s["results"]
                      if not (r["completed"] and r["rmse"] <= 0.1)}
    assert json.loads((out / "campaign.json").read_text())["runs"] == 8
    html = (out / "report.html").read_text()
    assert "<img" in html and "data:image/png;base64," in html and 'src="http' not in html
    cmds = re.findall(r"<code>(g500 simulate [^<]*)</code>", html)
    assert len(cmds) == 8
    # the worst run, replayed by its exact command, gives the campaign's figures
    worst = max(s["results"], key=lambda r: r["rmse"])
    argv = cmds[0].split()[1:]
    assert main(argv + ["--json"]) in (0, 1)
    replay = json.loads(capsys.readouterr().out)
    assert round_float(replay["rmse"]) == worst["rmse"] and round_float(replay["mission_time"]) == worst["mission_time"]


def test_rerun_with_the_same_out_skips_finished_runs(campaign_file: Path, tmp_path: Path) -> None:
    spec = load_campaign(campaign_file)
    out = tmp_path / "out"
    full = _fly(spec, out, 2)
    path = out / "results.csv"
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:4]) + lines[4][:15])       # 3 rows kept, a 4th cut while written
    again = _fly(spec, out, 2)
    assert again.skipped == 3 and len(again.rows) == 8
    assert _figures(again.ordered()) == _figures(full.ordered())
    assert len(_csv(path)) == 8
    third = _fly(spec, out, 1)                                 # nothing left to fly
    assert third.skipped == 8 and len(_csv(path)) == 8


def test_another_campaigns_out_is_refused(campaign_file: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").write_text("a,b\n1,2\n")
    assert main(["campaign", str(campaign_file), "--workers", "1", "--out", str(out)]) == 2
    assert "another campaign" in capsys.readouterr().err


def _interruptible() -> None:
    """In the child before exec: SIGINT delivered and at its default, as at a terminal, whatever
    this test process (a pytest-xdist worker that ran other tests) did to its own disposition
    or mask; both are inherited across exec. Twice on a fresh clone's full unit part the
    campaign ran all 60 runs and exited 0 after the SIGINT, which never happens alone."""
    signal.pthread_sigmask(signal.SIG_UNBLOCK, [signal.SIGINT])
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_keeps_finished_rows_and_the_rerun_finishes(tmp_path: Path) -> None:
    f = write_campaign(tmp_path / "c.yaml", grid={"link.delay": [0.0, 0.1]}, seeds=30)
    out = tmp_path / "out"
    # the readable engine (~0.3 s a run): the fast one flies these 60 runs in about a second,
    # so the interrupt could land after the last (the runner's Ctrl-C handling is the same)
    g500 = [str(Path(sys.executable).with_name("g500")), "campaign", str(f), "--workers", "1", "--out", str(out),
            "--engine", "readable"]
    proc = subprocess.Popen(g500, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_interruptible)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            p = out / "results.csv"
            if p.exists() and len(p.read_text().splitlines()) >= 3:      # header + 2 rows
                break
            time.sleep(0.05)
        assert proc.poll() is None, "the campaign ended before it could be interrupted"
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    kept = _csv(out / "results.csv")
    assert 2 <= len(kept) < 60 and all(r["completed"] in ("true", "false") for r in kept)
    assert json.loads((out / "campaign.json").read_text())["interrupted"] is True
    spec = load_campaign(f)
    again = _fly(spec, out, 2)
    assert again.skipped == len(kept) and len(_csv(out / "results.csv")) == 60


def test_pool_workers_are_started_once_and_run_many_jobs() -> None:
    from campaign_fixtures import worker_pid

    with LocalPool(2) as pool:
        got = dict(pool.unordered(worker_pid, range(40)))
    assert sorted(got) == list(range(40))
    assert 1 <= len(set(got.values())) <= 2 and os.getpid() not in got.values()


def test_plant_coefficients_as_a_grid_key(tmp_path: Path) -> None:
    f = write_campaign(tmp_path / "c.yaml", grid={"plant.coefficients": ["current", "previous"]}, seeds=1)
    rows = {r["plant.coefficients"]: r for r in _fly(load_campaign(f), tmp_path / "out", 2).ordered()}
    assert set(rows) == {"current", "previous"} and all(r["error"] == "" for r in rows.values())
    assert rows["current"]["rmse"] != rows["previous"]["rmse"]       # the plant changed, the model did not
