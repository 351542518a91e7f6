"""`g500 analyse` in-process: JSON and report outputs, a bad bag."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from g500_onshore import cli

import trial_fixtures as tf

A = tf.AMP


def test_cli_json_and_out(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    p = tmp_path / "c.bag"
    tf.write_sine_bag(p, ground_truth=True)
    mfile = tmp_path / "m.yaml"
    mfile.write_text("coverage: {corner1: [0, 0], corner2: [100, 0], width: 10, radius: 5, depth: 4}\n")
    out = tmp_path / "rep"
    rc = cli.main(["analyse", str(p), "--mission", str(mfile), "--out", str(out), "--json"])
    assert rc == 0
    m = json.loads(capsys.readouterr().out)
    for k in ("rmse", "mae", "sd", "max_abs", "samples", "nav_rmse", "truth_rmse", "basis"):
        assert k in m
    assert m["rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert 0.0 < m["coverage_completeness"] <= 100.0
    assert json.loads((out / "metrics.json").read_text())["samples"] == m["samples"]
    assert (out / "report.html").is_file()


def test_cli_bad_bag_is_an_error_not_a_traceback(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    p = tmp_path / "bad.bag"
    p.write_bytes(b"not a bag")
    assert cli.main(["analyse", str(p), "--json"]) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and "not a ROS 1 bag" in cap.err
