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


# ---------------------------------------------------------------- formats: COLA2, GeoJSON, KML, lat/lon corners

ORIGIN = "41.7775,3.0345"
C1, C2 = (41.77760, 3.03440), (41.77800, 3.03480)


def _ground_distance(a_latlon, b_latlon):
    from g500_onshore.geodesy import latlon_to_ned

    n, e = latlon_to_ned(b_latlon[0], b_latlon[1], a_latlon)
    return math.hypot(n, e)


def test_geojson_and_kml_put_the_corners_within_0_1_m(tmp_path, capsys):
    import xml.etree.ElementTree as ET

    gj, kml = tmp_path / "a.geojson", tmp_path / "a.kml"
    argv = ["coverage", f"--corner1-latlon={C1[0]},{C1[1]}", "--corner2-latlon", f"{C2[0]},{C2[1]}",
            "--origin", ORIGIN, "--width", "-20", "--radius", "5", "--depth", "4",
            "--geojson", str(gj), "--kml", str(kml)]
    data = run_json(capsys, argv)                 # --json stays SPEC 7's object
    assert {"waypoints", "length", "angle"} <= set(data) and len(data["waypoints"]) == 4
    fc = json.loads(gj.read_text())
    feats = {f["properties"]["name"]: f for f in fc["features"]}
    ring = feats["coverage area"]["geometry"]["coordinates"][0]
    assert len(ring) == 5 and ring[0] == ring[-1]
    for lonlat, given in ((ring[0], C1), (ring[1], C2), (feats["corner1"]["geometry"]["coordinates"], C1),
                          (feats["corner2"]["geometry"]["coordinates"], C2)):
        assert _ground_distance(given, (lonlat[1], lonlat[0])) < 0.1
    assert len(feats["coverage path"]["geometry"]["coordinates"]) == 4
    assert feats["waypoint 1"]["properties"] == {"name": "waypoint 1", "index": 1, "depth": 4.0}
    # the width: the far corners lie 20 m from the near ones
    assert _ground_distance((ring[1][1], ring[1][0]), (ring[2][1], ring[2][0])) == pytest.approx(20.0, abs=1e-3)

    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(kml).getroot()
    marks = {pm.find("k:name", ns).text: pm for pm in root.iter("{http://www.opengis.net/kml/2.2}Placemark")}
    coords = marks["coverage area"].find(".//k:coordinates", ns).text.split()
    for text, given in ((coords[0], C1), (coords[1], C2), (marks["corner1"].find(".//k:coordinates", ns).text, C1)):
        lon, lat, _ = (float(v) for v in text.split(","))
        assert _ground_distance(given, (lat, lon)) < 0.1
    assert len(marks["coverage path"].find(".//k:coordinates", ns).text.split()) == 4


def test_cola2_mission_written_reads_back_the_same_path(tmp_path, capsys):
    from g500_onshore.gnc.coverage import mission_waypoints
    from g500_onshore.params import load_mission

    out = tmp_path / "m.xml"
    data = run_json(capsys, DEFAULT + ["--origin", ORIGIN, "--cola2-mission", str(out), "--mission-kind", "goto"])
    back = mission_waypoints(load_mission(out))
    assert max(math.dist(a, b) for a, b in zip(back, data["waypoints"])) < 1e-3
    assert "COLA2 mission:" in capsys.readouterr().err or out.is_file()


@pytest.mark.parametrize("extra,msg", [
    (["--geojson", "x.json"], "give --origin"),
    (["--corner1-latlon", "41,3"], "one form, both corners"),
    (["--origin", "0,0", "--kml", "x.kml"], "invalid-navigation"),
])
def test_format_errors_are_one_line(capsys, tmp_path, extra, msg):
    assert main(DEFAULT + extra) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("g500 coverage: error:") and msg in err and "\n" not in err
    assert not (tmp_path / "x.json").exists()


def test_negative_latlon_pairs_are_joined():
    assert join_pair_values(["--origin", "-33.9,18.4", "--corner1-latlon", "-33.9,-18.4"]) == [
        "--origin=-33.9,18.4", "--corner1-latlon=-33.9,-18.4"]


def test_latlon_corners_far_from_the_origin_are_refused(capsys):
    assert main(["coverage", "--corner1-latlon", "41.7775,3.0345", "--corner2-latlon", "43.0,3.0345", "--width", "-20",
                 "--radius", "5"]) == 2
    assert "beyond the bridge's navigation gates" in capsys.readouterr().err
