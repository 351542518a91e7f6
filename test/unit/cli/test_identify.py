"""`g500 identify` in-process: the JSON contract and outputs, partial results, bad bags."""
from __future__ import annotations

import json

import pytest

from g500_onshore.cli import main
from g500_onshore.params import HydroCoefficients, load_coefficients, load_vehicle
from g500_onshore.records import Command
from g500_onshore.trials import identruns as R
from g500_onshore.trials.bags import BagWriter

CURRENT = load_coefficients("config/coefficients_current.yaml")
ADDED = ("X_udot", "Y_vdot", "Z_wdot", "N_rdot")
QUAD = ("X_uu", "Y_vv", "Z_ww", "N_rr")
SHORT = dict(hold=12.0, coast=8.0, zigzag_hold=10.0, zigzag_cycles=1)    # as test/unit/trials/test_estimation.py


def _write_bag(path, seconds=30.0, setpoints=(0.0,) * 5, step_at=None, step=None):
    with BagWriter(path) as bw:
        from g500_onshore.records import NavSample
        for k in range(int(seconds * 20)):
            t = k * 0.05
            bw.nav(t, NavSample(stamp=t, north=0.0, east=0.0, depth=5.0, yaw=0.0, latitude=41.0, longitude=3.0))
        for k in range(int(seconds * 10)):
            t = k * 0.1
            sp = step if (step_at is not None and t >= step_at) else setpoints
            bw.setpoints(t, Command(stamp=t, setpoints=tuple(sp), frame_id="open_loop", source="test"))


def test_constant_zero_setpoints_give_a_clear_error(tmp_path, capsys):
    bag = tmp_path / "idle.bag"
    _write_bag(bag)
    assert main(["identify", str(bag), "--json"]) == 2
    cap = capsys.readouterr()
    assert cap.out == ""
    assert "no usable excitation" in cap.err and "nothing identifiable" in cap.err
    assert "surge (X)" in cap.err and "yaw (N)" in cap.err


@pytest.fixture(scope="module")
def short_bags(tmp_path_factory):
    d = tmp_path_factory.mktemp("ident")
    runs = R.ident_runs(load_vehicle(), **SHORT)
    R.write_ident_data(d, None, "realistic", seed=2, runs=runs)
    return d


def test_identify_cli_from_bags(short_bags, tmp_path, capsys):
    bags = sorted(str(p) for p in short_bags.glob("*.bag"))
    out = tmp_path / "out"
    assert main(["identify", *bags, "--out", str(out), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert set(res["coefficients"]) == set(HydroCoefficients.keys())
    assert set(res["standard_errors"]) == set(HydroCoefficients.keys())
    assert all(v is not None for v in res["coefficients"].values())
    assert res["runs"]["ident_zigzag"] == ["X", "N"] and res["runs"]["ident_heave"] == ["Z"]
    assert res["missing"] == []
    assert res["table2"]["previous"]["Y_vv"] == -600.0 and res["table2"]["current"]["Y_vv"] == -485.538
    assert "truth" in res and all(abs(res["relative_error"][k]) < 0.10 for k in ADDED + QUAD)
    assert {"surge/ident_surge", "surge/ident_zigzag", "sway/ident_sway", "heave/ident_heave",
            "yaw/ident_zigzag"} == set(res["fit"])
    loaded = load_coefficients(out / "coefficients.yaml")       # loads with the product's loader
    assert loaded.as_dict() == pytest.approx(res["coefficients"])
    for f in ("fig4_zigzag.png", "fig5_sway.png", "fig6_heave.png", "table.txt", "identification.json"):
        assert (out / f).stat().st_size > 1000 or f.endswith((".txt", ".json"))
    assert "current" in (out / "table.txt").read_text() and "previous" in (out / "table.txt").read_text()


def test_bag_missing_dofs_gives_partial_result(short_bags, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["identify", str(short_bags / "ident_sway.bag"), "--out", str(out), "--json"]) == 0
    cap = capsys.readouterr()
    res = json.loads(cap.out)
    assert res["coefficients"]["Y_vv"] is not None
    assert res["coefficients"]["X_u"] is None and res["coefficients"]["N_rr"] is None
    assert set(res["missing"]) == {"X_u", "X_udot", "X_uu", "Z_w", "Z_wdot", "Z_ww", "N_r", "N_rdot", "N_rr"}
    assert "surge (X) not excited" in cap.err and "yaw (N) not excited" in cap.err
    assert "Z_wdot" in cap.err
    text = (out / "coefficients.yaml").read_text()
    assert "not_identified" in text
    assert load_coefficients(out / "coefficients.yaml").X_u == CURRENT.X_u     # prior filled in
    assert (out / "fig5_sway.png").exists() and not (out / "fig4_zigzag.png").exists()


def test_identify_bad_paths(tmp_path, capsys):
    assert main(["identify", str(tmp_path / "none.bag")]) == 2
    assert "no such bag" in capsys.readouterr().err
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag")
    assert main(["identify", str(junk)]) == 2
    assert "error" in capsys.readouterr().err
