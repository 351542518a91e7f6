"""`g500 coverage` in-process: JSON contract, negative coordinates, bad geometry."""
from __future__ import annotations

import json
import math

import pytest

from g500_onshore.cli import join_pair_values, main

DEFAULT = ["coverage", "--corner1", "0,0", "--corner2", "40,20", "--width", "-20", "--radius", "5",
           "--depth", "4"]


def run_json(capsys, argv):
    rc = main(argv + ["--json"])
    out = capsys.readouterr()
    assert rc == 0, out.err
    lines = out.out.strip().splitlines()
    assert len(lines) == 1                      # one JSON object and nothing else on stdout
    return json.loads(lines[0])


def test_default_mission_json(capsys):
    data = run_json(capsys, DEFAULT)
    assert {"waypoints", "length", "angle"} <= set(data)
    assert data["length"] == pytest.approx(math.hypot(40, 20))
    assert data["angle"] == pytest.approx(math.atan2(20, 40))
    assert data["lanes"] == 2 and data["spacing"] == pytest.approx(10.0)
    assert len(data["waypoints"]) == 4 and all(len(w) == 3 and w[2] == 4.0 for w in data["waypoints"])
    assert data["waypoints"][0] == pytest.approx([math.sqrt(5), -2 * math.sqrt(5), 4.0])
    assert data["path_length"] == pytest.approx(2 * math.hypot(40, 20) + 10)


def test_table_output(capsys):
    assert main(DEFAULT) == 0
    out = capsys.readouterr().out
    assert "L_area 44.721 m" in out and "2 lane(s)" in out
    assert "42.236" in out and "15.528" in out


@pytest.mark.parametrize("spelling", ["separate", "equals"])
def test_negative_corners_both_spellings(capsys, spelling):
    if spelling == "separate":
        argv = ["coverage", "--corner1", "-12.5,30", "--corner2", "-40,-3", "--width", "-8", "--radius", "2"]
    else:
        argv = ["coverage", "--corner1=-12.5,30", "--corner2=-40,-3", "--width=-8", "--radius=2"]
    data = run_json(capsys, argv)
    assert data["length"] == pytest.approx(math.hypot(-27.5, -33))
    assert data["angle"] == pytest.approx(math.atan2(-33, -27.5))
    assert data["lanes"] == 2
    assert data["waypoints"][0][2] == 0.0


def test_negative_corner_after_other_options(capsys):
    argv = ["coverage", "--width", "-8", "--radius", "2", "--corner2", "-1e1,-3", "--corner1", "-.5,-0.5"]
    data = run_json(capsys, argv)
    assert data["length"] == pytest.approx(math.hypot(-9.5, -2.5))


def test_join_pair_values_is_narrow():
    assert join_pair_values(["coverage", "--corner1", "-1,2", "--width", "-3"]) == \
        ["coverage", "--corner1=-1,2", "--width", "-3"]
    # an option following --corner1 is left alone, as is everything after "--"
    assert join_pair_values(["--corner1", "--json"]) == ["--corner1", "--json"]
    assert join_pair_values(["--", "--corner1", "-1,2"]) == ["--", "--corner1", "-1,2"]


@pytest.mark.parametrize("argv, name", [
    (["--corner1", "0,0", "--corner2", "0,0", "--width", "5", "--radius", "1"], "--corner2"),
    (["--corner1", "0,0", "--corner2", "10,0", "--width", "0", "--radius", "1"], "--width"),
    (["--corner1", "0,0", "--corner2", "10,0", "--width", "5", "--radius", "0"], "--radius"),
    (["--corner1", "0,0", "--corner2", "10,0", "--width", "5", "--radius", "-2"], "--radius"),
    (["--corner1", "0,0", "--corner2", "10,0", "--width", "5", "--radius", "1", "--depth", "-3"], "--depth"),
])
def test_bad_geometry_exit_2_naming_parameter(capsys, argv, name):
    rc = main(["coverage", *argv, "--json"])
    out = capsys.readouterr()
    assert rc == 2
    assert out.out == ""
    assert out.err.startswith("g500 coverage: error:")
    assert f"'{name}'" in out.err
    assert "Traceback" not in out.err


@pytest.mark.parametrize("argv, name", [
    (["--corner1", "0,0,1", "--corner2", "10,0", "--width", "5", "--radius", "1"], "--corner1"),
    (["--corner1", "0,nan", "--corner2", "10,0", "--width", "5", "--radius", "1"], "--corner1"),
    (["--corner1", "0,0", "--corner2", "10,0", "--width", "inf", "--radius", "1"], "--width"),
])
def test_malformed_values_exit_2(capsys, argv, name):
    with pytest.raises(SystemExit) as exc:
        main(["coverage", *argv])
    assert exc.value.code == 2
    assert name in capsys.readouterr().err
