"""`g500 ident-data` in-process: bags and manifest, bad input."""
from __future__ import annotations

import json

import pytest

from g500_onshore.cli import main
from g500_onshore.params import load_coefficients


def test_cli_ident_data_writes_bags_and_manifest(tmp_path, capsys):
    assert main(["ident-data", "--out", str(tmp_path), "--coefficients", "coefficients_previous.yaml",
                 "--seed", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert sorted(out["bags"]) == ["ident_heave.bag", "ident_surge.bag", "ident_sway.bag", "ident_zigzag.bag"]
    man = json.loads((tmp_path / "manifest.json").read_text())
    assert man["coefficients"] == load_coefficients("config/coefficients_previous.yaml").as_dict()
    assert man["seed"] == 4 and man["noise"]["velocity"] == pytest.approx(0.015)
    from g500_onshore.trials.bagio import read_trial
    tr = read_trial(tmp_path / "ident_sway.bag", progress=False)
    assert len(tr.navigation) == man["runs"][1]["navigation_messages"]
    assert tr.setpoints is not None and tr.setpoints.values.shape[1] == 5
    assert tr.ground_truth is not None


def test_cli_ident_data_bad_input(tmp_path, capsys):
    assert main(["ident-data", "--out", str(tmp_path), "--noise", "loud"]) == 2
    assert "noise" in capsys.readouterr().err
    assert main(["ident-data", "--out", str(tmp_path), "--coefficients", str(tmp_path / "nope.yaml")]) == 2
    assert "coefficients" in capsys.readouterr().err
