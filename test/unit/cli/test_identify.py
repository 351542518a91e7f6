"""`g500 identify` in-process: the JSON contract and outputs, partial results, bad bags; current,
thruster lag and held-out validation; the identified model flown in the closed loop."""
from __future__ import annotations

import json

import numpy as np
import pytest

from g500_onshore.cli import main
from g500_onshore.params import HydroCoefficients, load_coefficients, load_vehicle
from g500_onshore.records import Command
from g500_onshore.trials import ident as R
from g500_onshore.trials.bagio import BagWriter

CURRENT = load_coefficients("config/coefficients_current.yaml")
ADDED = ("X_udot", "Y_vdot", "Z_wdot", "N_rdot")
QUAD = ("X_uu", "Y_vv", "Z_ww", "N_rr")
SHORT = dict(hold=12.0, coast=8.0, zigzag_hold=10.0, zigzag_cycles=1)    # as test/unit/trials/ident/test_fit.py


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


@pytest.fixture(scope="module")
def current_bags(tmp_path_factory):
    d = tmp_path_factory.mktemp("ident_current")
    assert main(["ident-data", "--out", str(d), "--current", "0.08,30", "--thruster-time-constant", "0.15",
                 "--seed", "5", "--json"]) == 0
    return d


def test_identify_cli_current_lag_and_validation(current_bags, tmp_path, capsys):
    capsys.readouterr()
    bags = sorted(str(p) for p in current_bags.glob("ident_*.bag"))
    held = sorted(str(p) for p in current_bags.glob("val_*.bag"))
    out = tmp_path / "out"
    assert main(["identify", *bags, "--validate", *held, "--out", str(out), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    man = json.loads((current_bags / "manifest.json").read_text())
    truth = {r["bag"][:-4]: r["current_ned"] for r in man["runs"]}
    assert set(res["currents"]) == {"ident_surge", "ident_sway", "ident_heave", "ident_zigzag"}
    for run, c in res["currents"].items():
        assert np.hypot(c["north"] - truth[run][0], c["east"] - truth[run][1]) <= 0.02
        assert 0 < c["north_se"] < 0.01 and 0 < c["east_se"] < 0.01
        assert res["current_error"][run] <= 0.02
    tc = res["thruster_time_constant"]
    assert tc["estimated"] and abs(tc["value"] - 0.15) <= 0.05 and tc["se"] > 0 and tc["truth"] == 0.15
    assert set(res["validation"]) == {"surge/val_surge", "surge/val_zigzag", "sway/val_sway", "heave/val_heave",
                                      "yaw/val_zigzag"}
    assert all(v > 80.0 for v in res["validation"].values())
    assert all(abs(res["relative_error"][k]) < 0.05 for k in ADDED + QUAD)
    table = (out / "table.txt").read_text()
    assert "held-out (NRMSE)" in table and "thruster time constant" in table and "current ident_sway" in table
    for f in ("fig4_zigzag.png", "fig5_sway.png", "fig6_heave.png"):
        assert (out / f).stat().st_size > 1000
    # a known time constant, fixed on the command line
    assert main(["identify", *bags, "--thruster-time-constant", "0.15", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["thruster_time_constant"] == {"value": 0.15, "se": None, "estimated": False, "truth": 0.15,
                                             "error": 0.0}


def test_identified_model_flies_the_mission_like_the_true_one(current_bags, tmp_path, capsys):
    """identify -> coefficients YAML -> the controller's model; the truth is the plant."""
    from g500_onshore.params import load_mission, load_scenario
    from g500_onshore.sim.loop import simulate_mission

    bags = sorted(str(p) for p in current_bags.glob("ident_*.bag"))
    out = tmp_path / "out"
    assert main(["identify", *bags, "--out", str(out), "--json"]) == 0
    capsys.readouterr()
    truth = load_vehicle()
    identified = truth.with_coefficients(load_coefficients(out / "coefficients.yaml"))
    assert identified.coefficients != truth.coefficients
    mission = load_mission()
    for name in ("paper", "harsh"):
        scenario = load_scenario(name)
        ref = simulate_mission(mission, scenario, vehicle=truth, plant=truth).summary
        got = simulate_mission(mission, scenario, vehicle=identified, plant=truth).summary
        assert ref["completed"] and got["completed"]
        assert abs(got["rmse"] - ref["rmse"]) <= 0.10 * ref["rmse"], (name, got["rmse"], ref["rmse"])
    # and it loads as the plant of `g500 simulate`
    assert main(["simulate", "--coefficients", str(out / "coefficients.yaml"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["completed"]


def test_bad_runs_say_which_and_why(tmp_path, capsys):
    short = tmp_path / "short.bag"
    _write_bag(short, seconds=0.6, step_at=0.2, step=(-0.5, -0.5, 0.0, 0.0, 0.0))
    assert main(["identify", str(short)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "short: too few u samples" in err[0] and "surge" in err[0]
    nav_only = tmp_path / "navonly.bag"
    with BagWriter(nav_only) as bw:
        from g500_onshore.records import NavSample
        for k in range(100):
            bw.nav(k * 0.05, NavSample(stamp=k * 0.05, north=0.0, east=0.0, depth=5.0, yaw=0.0,
                                       latitude=41.0, longitude=3.0))
    assert main(["identify", str(nav_only)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "navonly" in err[0] and "thruster setpoints" in err[0]


# --------------------------------------------------------------------------- unfit data (issue 22)

def test_identify_on_a_mission_bag_says_unfit(tmp_path, capsys):
    """A harsh closed-loop mission is no identification run: exit 3, one line naming the DOFs,
    no coefficients file (nothing fitted); the earlier run's file in --out is removed."""
    bag = tmp_path / "harsh.bag"
    assert main(["simulate", "--scenario", "harsh", "--bag", str(bag), "--json"]) == 0
    capsys.readouterr()
    out = tmp_path / "out"
    out.mkdir()
    (out / "coefficients.yaml").write_text("stale")
    assert main(["identify", str(bag), "--out", str(out), "--json"]) == 3
    cap = capsys.readouterr()
    res = json.loads(cap.out)
    assert res["verdict"] == "unfit" and set(res["unfit"]) == {"surge", "sway", "heave", "yaw"}
    assert all(v is None for v in res["coefficients"].values())
    line = [x for x in cap.err.splitlines() if "unfit" in x]
    assert len(line) == 1 and line[0].startswith("g500 identify: unfit: surge (X), sway (Y), heave (Z), yaw (N)")
    assert "closed-loop" in line[0]
    assert not (out / "coefficients.yaml").exists() and (out / "identification.json").is_file()


def test_a_flagged_coefficients_file_loads_only_when_accepted(short_bags, tmp_path, capsys):
    """One fit run beside a step-less one: the fit DOF is kept, the other is unfit and flagged;
    the YAML then loads as a plant only with --accept-flagged."""
    from g500_onshore.params import ParameterError

    loop = tmp_path / "loop.bag"
    rng = np.random.default_rng(2)
    with BagWriter(loop) as bw:
        from g500_onshore.records import NavSample
        for k in range(1200):
            t = k * 0.05
            bw.nav(t, NavSample(stamp=t, north=0.0, east=0.0, depth=5.0, yaw=0.0, r=0.01 * np.sin(t)))
        for k in range(600):
            t = k * 0.1
            d = 0.2 * rng.standard_normal()
            bw.setpoints(t, Command(stamp=t, setpoints=(-0.5 + d, -0.5 - d, 0.0, 0.0, 0.0), frame_id="x", source="t"))
    out = tmp_path / "out"
    assert main(["identify", str(short_bags / "ident_sway.bag"), str(loop), "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "unfit: surge (X), yaw (N) not identifiable" in err
    f = out / "coefficients.yaml"
    with pytest.raises(ParameterError, match="flagged X_u"):
        load_coefficients(f)
    assert load_coefficients(f, accept_flagged=True).Y_vv < 0
    assert main(["simulate", "--coefficients", str(f), "--json"]) == 2
    assert "--accept-flagged" in capsys.readouterr().err
    assert main(["simulate", "--coefficients", str(f), "--accept-flagged", "--json"]) == 0


def test_identify_recover_reads_a_truncated_bag(short_bags, tmp_path, capsys):
    """The truncation error names --recover, which identify has: the part before the cut is used."""
    cut = tmp_path / "ident_sway.bag"
    raw = (short_bags / "ident_sway.bag").read_bytes()
    cut.write_bytes(raw[: int(len(raw) * 0.7)])
    assert main(["identify", str(cut), "--json"]) == 2
    err = capsys.readouterr().err
    assert "--recover" in err and "g500 identify" in err
    rc = main(["identify", str(cut), "--recover", "--json"])
    res = json.loads(capsys.readouterr().out)
    assert rc in (0, 3) and res["coefficients"]["Y_vv"] is not None
    assert any("before the damage" in n for n in res["notes"])


def test_plant_accept_flagged_is_a_checked_scenario_key():
    from g500_onshore.params import ParameterError, load_scenario

    assert load_scenario("paper").plant.accept_flagged is False
    assert load_scenario("paper", {"plant.accept_flagged": True}).plant.accept_flagged is True
    with pytest.raises(ParameterError, match="scenario.plant.accept_flagged"):
        load_scenario("paper", {"plant.accept_flagged": "yes"})
