"""``analyse --export csv|mat``: the time series with units, lat/lon about the bag's origin."""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.io import loadmat

from g500_onshore import cli
from g500_onshore.geodesy import ned_to_latlon
from g500_onshore.records import Command, NavSample
from g500_onshore.trials.analysis import analyse_trial
from g500_onshore.trials.bagio import BagWriter, read_trial
from g500_onshore.trials.export import export_trial

import trial_fixtures as tf

ORIGIN = (41.7775, 3.0345)
NAMES = ("surge_port", "surge_starboard", "heave_bow", "heave_stern", "sway")


def _bag(path: Path, origin=ORIGIN) -> None:
    """20 s north along E = 0 at 0.5 m/s, e = 0.3 sin(2 pi t / 10); truth 0.1 m west of navigation."""
    with BagWriter(path) as w:
        for i in range(400):
            t = 100.0 + i / 20.0
            e = float(tf.sine_east(np.array([i / 20.0]))[0])
            kw = dict(stamp=t, north=0.5 * i / 20.0, depth=4.0, yaw=0.0, u=0.5, latitude=ORIGIN[0] + 1e-6,
                      longitude=ORIGIN[1], origin_latitude=origin[0], origin_longitude=origin[1])
            w.nav(t, NavSample(east=e, **kw))
            w.ground_truth(t, NavSample(east=e - 0.1, **kw))
            if i % 2 == 0:
                w.setpoints(t, Command(t, (-0.3, -0.3, 0.1, 0.1, 0.0), "girona500/base_link", "autonomy"))
                w.progress(t, {**tf.progress_record(t), "start": [0.0, 0.0, 4.0], "target": [100.0, 0.0, 4.0]})


def _read_csv(p: Path) -> tuple[list[str], list[list[str]]]:
    with p.open() as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


@pytest.fixture()
def trial(tmp_path):
    p = tmp_path / "t.bag"
    _bag(p)
    data = read_trial(p)
    return data, analyse_trial(data)


def test_csv_has_units_errors_and_latlon(trial, tmp_path):
    data, result = trial
    paths = export_trial(result, data, "csv", tmp_path / "x", NAMES)
    assert [p.name for p in paths] == ["navigation.csv", "ground_truth.csv", "setpoints.csv"]
    head, rows = _read_csv(paths[0])
    for col in ("t [s]", "north [m]", "east [m]", "depth [m]", "yaw [rad]", "latitude [deg]", "longitude [deg]",
                "cross_track_error [m]", "yaw_error [rad]", "depth_error [m]", "desired_yaw [rad]",
                "target_north [m]", "source"):
        assert col in head
    assert len(rows) == 400
    c = {h: i for i, h in enumerate(head)}
    t = np.array([float(r[c["t [s]"]]) for r in rows])
    e = np.array([float(r[c["cross_track_error [m]"]]) for r in rows])
    assert np.max(np.abs(e - tf.sine_east(t))) < 1e-4              # Eq. 16 on a leg due north: e = E
    lat = np.array([float(r[c["latitude [deg]"]]) for r in rows])
    lon = np.array([float(r[c["longitude [deg]"]]) for r in rows])
    want = ned_to_latlon(data.navigation.north, data.navigation.east, ORIGIN)
    assert np.max(np.abs(lat - want[0])) < 1e-8 and np.max(np.abs(lon - want[1])) < 1e-8
    assert all(r[c["source"]] == "autonomy" for r in rows)
    assert all(len(r[c["north [m]"]].split(".")[1]) == 4 for r in rows)    # no 230.20000000000002
    gh, grows = _read_csv(paths[1])
    ge = np.array([float(r[gh.index("cross_track_error [m]")]) for r in grows])
    assert np.max(np.abs(ge - (tf.sine_east(t) - 0.1))) < 1e-4
    sh, srows = _read_csv(paths[2])
    assert sh[2:7] == [f"{n} [-1..1]" for n in NAMES] and len(srows) == 200 and float(srows[0][2]) == -0.3


#: The variables README and trials/export.py document for trial.mat.
MAT_VARIABLES = ("nav_t", "nav_bag_time", "nav_stamp", "nav_north", "nav_east", "nav_depth", "nav_yaw", "nav_u",
                 "nav_v", "nav_w", "nav_r", "nav_altitude", "nav_latitude", "nav_longitude", "nav_target_north",
                 "nav_target_east", "nav_target_depth", "nav_desired_yaw", "nav_cross_track_error",
                 "nav_yaw_error", "nav_depth_error", "nav_counted", "nav_source", "truth_t", "truth_north",
                 "truth_east", "truth_depth", "truth_yaw", "truth_latitude", "truth_longitude",
                 "truth_cross_track_error", "setpoints_t", "setpoints_surge_port", "setpoints_sway",
                 "setpoints_frame_id", "origin", "bag", "thruster_names", "units")


def test_mat_loads_with_the_documented_variables(trial, tmp_path):
    data, result = trial
    (p,) = export_trial(result, data, "mat", tmp_path, NAMES)
    m = loadmat(p)
    missing = [k for k in MAT_VARIABLES if k not in m]
    assert not missing
    assert m["nav_north"].shape == (400, 1) and m["setpoints_sway"].shape == (200, 1)
    assert m["origin"].tolist() == [list(ORIGIN)]
    assert np.allclose(m["nav_cross_track_error"][:, 0], tf.sine_east(m["nav_t"][:, 0]), atol=1e-9)
    assert str(m["units"]["nav_north"][0, 0][0]) == "m" and str(m["units"]["nav_latitude"][0, 0][0]) == "deg"
    import g500_onshore.trials.export as ex
    for k in MAT_VARIABLES:                          # every variable is named in the module's documentation
        name = k.split("_", 1)[1] if k.startswith(("nav_", "truth_", "setpoints_")) else k
        assert f"``{name}``" in ex.__doc__, k


def test_unknown_origin_leaves_latlon_empty(tmp_path):
    p = tmp_path / "u.bag"
    _bag(p, origin=(0.0, 0.0))                      # COLA2's invalid mark
    data = read_trial(p)
    (nav_csv, *_) = export_trial(analyse_trial(data), data, "csv", tmp_path / "o", NAMES)
    head, rows = _read_csv(nav_csv)
    assert all(r[head.index("latitude [deg]")] == "" for r in rows)


def test_cli_export_and_one_bag_only(tmp_path, capsys, monkeypatch):
    p = tmp_path / "t.bag"
    _bag(p)
    monkeypatch.chdir(tmp_path)                      # no --out: the current folder (and no report)
    assert cli.main(["analyse", str(p), "--export", "mat", "--json"]) == 0
    cap = capsys.readouterr()
    assert (tmp_path / "trial.mat").is_file() and not (tmp_path / "report.html").exists()
    assert "export: trial.mat" in cap.err and cap.out.count("\n") == 1
    assert cli.main(["analyse", str(p), str(p), "--export", "csv", "--out", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("g500 analyse: error: --export takes one bag") and "\n" not in err


def test_simulator_bag_latlon_matches_its_navigator_global_position(tmp_path, capsys):
    """One conversion: the exported lat/lon (exact, from N/E and NavSts.origin) and the simulated
    navigator's global_position (its second-order expansion) agree to 1e-9 deg (0.1 mm)."""
    mission = tmp_path / "m.yaml"
    mission.write_text("waypoints: [[0, 0, 0.5], [8, 6, 0.5]]\n")
    bag = tmp_path / "s.bag"
    assert cli.main(["simulate", "--mission", str(mission), "--bag", str(bag), "--json"]) == 0
    capsys.readouterr()
    data = read_trial(bag)
    (p,) = export_trial(analyse_trial(data), data, "mat", tmp_path, NAMES)
    m = loadmat(p)
    assert np.all(np.isfinite(m["nav_latitude"])) and m["origin"].shape == (1, 2)
    assert np.max(np.abs(m["nav_latitude"][:, 0] - data.navigation.latitude)) < 1e-9
    assert np.max(np.abs(m["nav_longitude"][:, 0] - data.navigation.longitude)) < 1e-9
    assert np.max(np.abs(m["truth_latitude"][:, 0] - data.ground_truth.latitude)) < 1e-9


def test_origin_fills_in_where_the_bag_does_not_know_its_own(tmp_path, capsys):
    """``analyse --origin``: lat/lon about it where NavSts.origin is COLA2's (0, 0); a bag's own
    origin wins, with a warning when they differ."""
    p = tmp_path / "u.bag"
    _bag(p, origin=(0.0, 0.0))
    assert cli.main(["analyse", str(p), "--export", "csv", "--out", str(tmp_path / "o"), "--origin", "41.7775,3.0345"]) == 0
    head, rows = _read_csv(tmp_path / "o" / "navigation.csv")
    n, e = float(rows[40][head.index("north [m]")]), float(rows[40][head.index("east [m]")])
    lat, lon = ned_to_latlon(n, e, ORIGIN)
    assert float(rows[40][head.index("latitude [deg]")]) == pytest.approx(float(lat), abs=2e-9)
    assert float(rows[40][head.index("longitude [deg]")]) == pytest.approx(float(lon), abs=2e-9)
    capsys.readouterr()
    k = tmp_path / "k.bag"
    _bag(k)
    assert cli.main(["analyse", str(k), "--origin", "41.7,3.0", "--json"]) == 0
    err = capsys.readouterr().err
    assert "differs from the bag's NavSts.origin" in err and err.count("\n") == 1


def test_simulate_origin_is_the_navigators_and_the_summary_says_where_it_ended(tmp_path, capsys):
    mission = tmp_path / "m.yaml"
    mission.write_text("waypoints: [[0, 0, 0.5], [8, 6, 0.5]]\n")
    bag = tmp_path / "s.bag"
    assert cli.main(["simulate", "--mission", str(mission), "--bag", str(bag), "--origin", "42.0,3.2", "--json"]) == 0
    import json

    s = json.loads(capsys.readouterr().out)
    fp = s["final_position"]
    assert s["origin"] == [42.0, 3.2]
    assert (fp["latitude"], fp["longitude"]) == pytest.approx(tuple(map(float, ned_to_latlon(fp["north"], fp["east"],
                                                                                              (42.0, 3.2)))))
    data = read_trial(bag)
    assert set(data.navigation.origin_latitude) == {42.0} and set(data.navigation.origin_longitude) == {3.2}
    assert cli.main(["simulate", "--mission", str(mission), "--origin", "0,0"]) == 2
    assert "COLA2's invalid-navigation mark" in capsys.readouterr().err
