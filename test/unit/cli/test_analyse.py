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
    rc = cli.main(["analyse", str(p), "--out", str(out), "--json"])
    assert rc == 0
    m = json.loads(capsys.readouterr().out)
    for k in ("rmse", "mae", "sd", "max_abs", "samples", "nav_rmse", "truth_rmse", "basis"):
        assert k in m
    assert m["rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert m["leg_source"] == "mission_progress" and m["window"] is None
    assert json.loads((out / "metrics.json").read_text())["samples"] == m["samples"]
    assert (out / "report.html").is_file()
    # --mission overrides the bag's progress: the legs come from the given coverage mission
    assert cli.main(["analyse", str(p), "--mission", str(mfile), "--out", str(out), "--json"]) == 0
    g = json.loads(capsys.readouterr().out)
    assert "--mission" in g["leg_source"] and g["mission_source"] == "given"
    assert any("legs replayed from the given mission" in w for w in g["warnings"])
    assert g["rmse"] != pytest.approx(m["rmse"], rel=1e-3)
    assert 0.0 < g["coverage_completeness"] <= 100.0
    assert "overrides the bag" in (out / "report.html").read_text()


def test_mission_override_with_the_flown_legs_reproduces_the_progress(tmp_path: Path,
                                                                      capsys: pytest.CaptureFixture) -> None:
    p = tmp_path / "c.bag"
    tf.write_sine_bag(p, joystick=False)
    mfile = tmp_path / "m.yaml"
    mfile.write_text("waypoints: [[0, 0, 4], [100, 0, 4]]\nacceptance_radius: 1.0\n")
    assert cli.main(["analyse", str(p), "--mission", str(mfile), "--json"]) == 0
    g = json.loads(capsys.readouterr().out)
    assert g["leg_source"].startswith("replay of mission") and g["samples"] == 1600
    assert g["rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-6)


def test_time_window(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """--from/--to: seconds from the bag start; only the window's samples count, times keep the bag's origin."""
    p = tmp_path / "c.bag"
    tf.write_sine_bag(p)
    assert cli.main(["analyse", str(p), "--from", "10", "--to", "30", "--json"]) == 0
    m = json.loads(capsys.readouterr().out)
    assert m["window"] == {"from": 10.0, "to": 30.0}
    assert m["samples"] == 401                               # 10.00 .. 30.00 s at 20 Hz
    assert m["mission_start"] == pytest.approx(10.0) and m["joystick_time"] == 0.0
    assert any("time window 10-30 s" in w for w in m["warnings"])
    # a replayed mission in a window runs from the mission start: the same legs as the progress
    mfile = tmp_path / "m.yaml"
    mfile.write_text("waypoints: [[0, 0, 4], [100, 0, 4]]\nacceptance_radius: 1.0\n")
    assert cli.main(["analyse", str(p), "--mission", str(mfile), "--from", "10", "--to", "30", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["samples"] == m["samples"] and r["rmse"] == pytest.approx(m["rmse"], rel=1e-6)
    assert cli.main(["analyse", str(p), "--from", "85", "--json"]) == 0       # the joystick part only
    j = json.loads(capsys.readouterr().out)
    assert j["samples"] == 0 and j["window"] == {"from": 85.0, "to": None}
    assert cli.main(["analyse", str(p), "--from", "30", "--to", "10"]) == 2
    assert "FROM < TO" in capsys.readouterr().err
    assert cli.main(["analyse", str(p), "--from", "500"]) == 2
    err = capsys.readouterr().err
    assert "no navigation in the window" in err and len(err.strip().splitlines()) == 1


def test_several_bags_overlaid_in_one_report(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    a, b = tmp_path / "a.bag", tmp_path / "b.bag"
    tf.write_sine_bag(a, ground_truth=True)
    tf.write_sine_bag(b, nav_offset=0.3)
    out = tmp_path / "day"
    assert cli.main(["analyse", str(a), str(b), "--out", str(out), "--workers", "1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [t["bag"] for t in d["trials"]] == [str(a), str(b)]
    assert d["trials"][0]["basis"] == "ground_truth" and d["trials"][1]["basis"] == "navigation"
    assert len(d["summary"]) == 2 and d["report"] == str(out / "report.html")
    page = (out / "report.html").read_text()
    assert page.count("<tr><td><a href=") == 2 and "a.bag" in page and "b.bag" in page
    assert (out / "fig_overlay.png").stat().st_size > 10_000
    assert (out / "a" / "track.npz").is_file()


def test_cli_bad_bag_is_an_error_not_a_traceback(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    p = tmp_path / "bad.bag"
    p.write_bytes(b"not a bag")
    assert cli.main(["analyse", str(p), "--json"]) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and "not a ROS 1 bag" in cap.err


def test_truncated_simulator_mcap_is_recovered(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """A simulator-written .mcap cut at several points: a one-line error naming --recover;
    with --recover, the part before the cut, as the same run's windowed analysis gives it."""
    full = tmp_path / "run.mcap"
    assert cli.main(["simulate", "--bag", str(full), "--json"]) == 0
    capsys.readouterr()
    assert cli.main(["analyse", str(full), "--json"]) == 0
    ref = json.loads(capsys.readouterr().out)
    raw = full.read_bytes()
    seen = []
    for frac in (0.25, 0.8):
        cut = tmp_path / f"cut{int(frac * 100)}.mcap"
        cut.write_bytes(raw[: int(len(raw) * frac)])
        assert cli.main(["analyse", str(cut), "--json"]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "truncated" in err and "--recover" in err
        assert cli.main(["analyse", str(cut), "--recover", "--json"]) == 0
        m = json.loads(capsys.readouterr().out)
        assert m["recovered"] and 0 < m["samples"] < ref["samples"]
        assert cli.main(["analyse", str(full), "--to", str(m["duration"]), "--json"]) == 0
        w = json.loads(capsys.readouterr().out)
        assert abs(w["samples"] - m["samples"]) <= 2
        assert m["rmse"] == pytest.approx(w["rmse"], rel=0.02)
        seen.append(m["samples"])
    assert seen == sorted(seen)
