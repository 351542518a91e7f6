"""``g500 analyse BAG BAG ... --out DIR``: bags analysed in parallel into summary.csv and a
report per bag, each bag's figures as its own ``g500 analyse BAG --json``; a bad bag is a row
with its error and the others go on."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import trial_fixtures as tf
from g500_onshore.sim.campaign.results import format_float

from g500_onshore.cli import main
from g500_onshore.sim.campaign.batch import SUMMARY_COLUMNS, report_dirs


def test_several_bags_in_parallel_give_each_bags_own_figures(tmp_path: Path, capsys) -> None:
    a, b = tmp_path / "a" / "trial.bag", tmp_path / "b" / "trial.bag"
    a.parent.mkdir(), b.parent.mkdir()
    tf.write_sine_bag(a)
    tf.write_sine_bag(b, ground_truth=True, nav_offset=0.1, joystick=False)
    bad = tmp_path / "broken.bag"
    bad.write_bytes(b"#ROSBAG V2.0\nnot a bag at all")
    out = tmp_path / "day"
    rc = main(["analyse", str(a), str(bad), str(b), "--out", str(out), "--workers", "2", "--json"])
    s = json.loads(capsys.readouterr().out)
    assert rc == 1 and s["bags"] == 3 and s["analysed"] == 2
    assert [f["bag"] for f in s["failed"]] == [str(bad)] and s["failed"][0]["error"]
    rows = list(csv.DictReader((out / "summary.csv").open()))
    assert [r["bag"] for r in rows] == [str(a), str(bad), str(b)] and list(rows[0]) == list(SUMMARY_COLUMNS)
    assert rows[1]["error"] and not rows[1]["rmse"]
    for bag, row, folder in ((a, rows[0], "trial"), (b, rows[2], "trial-2")):
        assert (out / folder / "report.html").is_file() and row["report"] == str(out / folder / "report.html")
        assert main(["analyse", str(bag), "--json"]) == 0
        alone = json.loads(capsys.readouterr().out)
        # summary.csv's figures carry SIGNIFICANT_DIGITS digits (no float noise such as 230.20000000000002)
        assert row["rmse"] == format_float(alone["rmse"]) and int(row["samples"]) == alone["samples"]
        assert row["basis"] == alone["basis"]
    assert rows[0]["basis"] != rows[2]["basis"]


def test_several_bags_need_out(tmp_path: Path, capsys) -> None:
    assert main(["analyse", "x.bag", "y.bag"]) == 2
    assert "--out" in capsys.readouterr().err


def test_report_dirs_are_unique_per_bag_name() -> None:
    assert [p.name for p in report_dirs(["d1/t.bag", "d2/t.bag", "x.mcap", "d3/t.bag"], "o")] == \
           ["t", "t-2", "x", "t-3"]
