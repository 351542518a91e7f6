"""`g500 ident-data` in-process: bags, manifest, current and lag, bad input."""
from __future__ import annotations

import json

import pytest

from g500_onshore.cli import main
from g500_onshore.params import load_coefficients
from g500_onshore.trials import ident as R


def test_cli_ident_data_writes_bags_and_manifest(tmp_path, capsys):
    assert main(["ident-data", "--out", str(tmp_path), "--coefficients", "coefficients_previous.yaml",
                 "--seed", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert sorted(out["bags"]) == ["ident_heave.bag", "ident_surge.bag", "ident_sway.bag", "ident_zigzag.bag",
                                   "val_heave.bag", "val_surge.bag", "val_sway.bag", "val_zigzag.bag"]
    assert sorted(out["validation_bags"]) == ["val_heave.bag", "val_surge.bag", "val_sway.bag", "val_zigzag.bag"]
    assert out["current"] is None and out["thruster_time_constant"] == 0.0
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


def test_cli_ident_data_current_and_lag(tmp_path, capsys):
    assert main(["ident-data", "--out", str(tmp_path), "--current", "0.08,-30", "--thruster-time-constant",
                 "0.15", "--no-validation", "--seed", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["bags"]) == 4 and out["validation_bags"] == []
    man = json.loads((tmp_path / "manifest.json").read_text())
    assert man["thruster_time_constant"] == 0.15 and man["current"] == {"speed": 0.08, "direction_deg": -30.0}
    cur = [tuple(r["current_ned"]) for r in man["runs"]]
    assert cur == [pytest.approx(c) for c in R.run_currents(0.08, -30.0, 4, seed=3)]
    assert main(["ident-data", "--out", str(tmp_path), "--current", "-0.1,0"]) == 2
    assert "current.speed" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["ident-data", "--out", str(tmp_path), "--current", "0.1"])
    assert "SPEED,DIRECTION" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["ident-data", "--out", str(tmp_path), "--thruster-time-constant", "-1"])
    assert "--thruster-time-constant: expected a time constant >= 0 s" in capsys.readouterr().err
