"""The same campaign on a real Dask cluster: a ``dask scheduler`` and two ``dask worker``
processes started from the project's environment on localhost (free ports, always torn
down), run through ``g500 campaign --scheduler`` and compared run by run with the local pool."""
from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from g500_onshore.cli import main

from campaign_fixtures import write_broken_plant, write_campaign

DASK = Path(sys.executable).with_name("dask")
FIGURES = ("completed", "mission_time", "rmse", "mae", "sd", "max_abs", "depth_rmse", "saturation_share",
           "passed", "error")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(procs: list[subprocess.Popen], grace: float) -> None:
    """Lets the processes end by themselves for ``grace`` seconds, then terminates what is left
    (a SIGTERM during a worker's own close hangs it: 20 s each, seen under the full unit part)."""
    end = time.monotonic() + grace
    for p in procs:
        try:
            p.wait(timeout=max(0.0, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            pass
    for p in reversed(procs):
        if p.poll() is None:
            p.terminate()
    for p in reversed(procs):
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=10)


@pytest.fixture
def cluster(tmp_path: Path):
    if not DASK.exists():
        pytest.fail(f"{DASK} is missing: make setup installs dask and distributed")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ)
    log = (tmp_path / "dask.log").open("w")
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=log, stderr=subprocess.STDOUT, env=env)]
    try:
        for i in range(2):
            procs.append(subprocess.Popen([str(DASK), "worker", address, "--nthreads", "1", "--no-nanny",
                                           "--no-dashboard", "--memory-limit", "0", "--name", f"w{i}",
                                           "--local-directory", str(tmp_path / f"w{i}")],
                                          stdout=log, stderr=subprocess.STDOUT, env=env))
        from distributed import Client

        with Client(address, timeout=60) as c:
            c.wait_for_workers(2, timeout=120)
        yield address
        grace = 0.0
        try:   # as a cluster's users stop it: the scheduler closes its workers (SIGTERM takes ~20 s)
            with Client(address, timeout=10) as c:
                c.shutdown()
            grace = 15.0
        except OSError:
            pass
    finally:
        _stop(procs, grace)
        log.close()


def _by_run(results: list[dict]) -> dict:
    return {(r["link.delay"], r["plant.coefficients"], r["seed"]): tuple(r[k] for k in FIGURES) for r in results}


def test_dask_cluster_gives_the_local_figures_run_by_run(cluster: str, tmp_path: Path, capsys) -> None:
    bad = str(write_broken_plant(tmp_path / "broken_plant.yaml"))
    f = write_campaign(tmp_path / "c.yaml", grid={"link.delay": [0.0, 0.3], "plant.coefficients": ["current", "previous", bad]},
                       seeds=2)
    main(["campaign", str(f), "--scheduler", cluster, "--out", str(tmp_path / "dask"), "--json"])
    on_dask = json.loads(capsys.readouterr().out)
    main(["campaign", str(f), "--workers", "2", "--out", str(tmp_path / "local"), "--json"])
    local = json.loads(capsys.readouterr().out)
    assert "Dask cluster" in on_dask["executor"] and "2 workers" in on_dask["executor"]
    assert on_dask["runs"] == local["runs"] == 12 and len(on_dask["results"]) == 12
    assert _by_run(on_dask["results"]) == _by_run(local["results"])
    errors = [r for r in on_dask["results"] if r["error"]]
    assert len(errors) == 4 and all(r["rmse"] is None for r in errors)   # the broken plant raised, on the cluster too


def test_unreachable_scheduler_is_one_error_line(tmp_path: Path, capsys) -> None:
    f = write_campaign(tmp_path / "c.yaml")
    rc = main(["campaign", str(f), "--scheduler", f"tcp://127.0.0.1:{_free_port()}", "--connect-timeout", "1",
               "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and err[-1].startswith("g500 campaign: error: cannot reach the Dask scheduler")


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "soon"])
def test_bad_connect_timeout_is_one_usage_error(tmp_path: Path, value: str, capsys) -> None:
    f = write_campaign(tmp_path / "c.yaml")
    with pytest.raises(SystemExit) as e:
        main(["campaign", str(f), "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", value,
              "--out", str(tmp_path / "o")])
    assert e.value.code == 2
    assert "--connect-timeout" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
