"""COLA2 missions (format 2.0): write -> read round trip, what is mapped, noted or refused, and
malformed files named by line."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import pytest

from g500_onshore.gnc.coverage import coverage_path, mission_tolerances, mission_waypoints
from g500_onshore.params import CoverageSpec, ParameterError, load_mission
from g500_onshore.params.cola2_mission import read_cola2_mission, write_cola2_mission

ORIGIN = (41.7775, 3.0345)
WPS = list(coverage_path(CoverageSpec((0.0, 0.0), (400.0, 200.0), -200.0, 5.0, 4.0)).waypoints)


@pytest.mark.parametrize("kind", ["goto", "section"])
def test_round_trip_within_a_millimetre(tmp_path, kind):
    tols = [1.0 + 0.1 * i for i in range(len(WPS))]
    f = tmp_path / "m.xml"
    f.write_text(write_cola2_mission(WPS, ORIGIN, kind=kind, tolerance_xy=tols, surge_velocity=0.5))
    root = ET.parse(f).getroot()                      # a standard parser reads it
    assert root.tag == "mission" and root[0].tag == "version" and root[0].text == "2.0"
    kinds = [m.get("type") for m in root.iter("maneuver")]
    assert kinds == (["goto"] * len(WPS) if kind == "goto" else ["goto"] + ["section"] * (len(WPS) - 1))
    spec = load_mission(f)                            # the file's <ned_origin>
    back = mission_waypoints(spec)
    assert len(back) == len(WPS)
    assert max(math.dist(a, b) for a, b in zip(back, WPS)) < 1e-3
    assert mission_tolerances(spec)[0] == pytest.approx(tols)     # tolerance_xy -> acceptance radius
    assert spec.latlon_origin == ORIGIN
    assert any("surge_velocity (0.5 m/s) is not flown" in n for n in spec.notes)


def test_origin_given_wins_and_an_origin_is_needed(tmp_path, monkeypatch):
    f = tmp_path / "m.xml"
    text = write_cola2_mission(WPS[:2], ORIGIN)
    f.write_text(text)
    other = (41.7785, 3.0345)                         # 111 m north of ORIGIN
    back = mission_waypoints(read_cola2_mission(f, other))
    assert back[0][0] == pytest.approx(WPS[0][0] - 111.07, abs=0.1)
    root = ET.fromstring(text.split("\n", 1)[1])
    root.remove(root.find("ned_origin"))
    f.write_text(ET.tostring(root, encoding="unicode"))
    monkeypatch.delenv("G500_ORIGIN", raising=False)
    with pytest.raises(ParameterError, match="needs the NED origin"):
        load_mission(f)
    monkeypatch.setenv("G500_ORIGIN", "41.7775,3.0345")
    assert max(math.dist(a, b) for a, b in zip(mission_waypoints(load_mission(f)), WPS[:2])) < 1e-3


def _one_step(maneuver: str, body: str, actions: str = "") -> str:
    return ("<?xml version='1.0'?>\n<mission>\n<version>2.0</version>\n"
            "<mission_step><maneuver type='goto'><final_latitude>41.7775</final_latitude>"
            "<final_longitude>3.0345</final_longitude><final_depth>2</final_depth><final_altitude>5</final_altitude>"
            "<heave_mode>0</heave_mode><surge_velocity>0.5</surge_velocity><tolerance_xy>2</tolerance_xy>"
            "<no_altitude_goes_up>true</no_altitude_goes_up></maneuver></mission_step>\n"
            f"<mission_step>\n<maneuver type='{maneuver}'>\n{body}\n</maneuver>{actions}</mission_step>\n</mission>\n")


GOTO = ("<final_latitude>41.7780</final_latitude><final_longitude>3.0345</final_longitude><final_depth>3</final_depth>"
        "<final_altitude>5</final_altitude><heave_mode>{hm}</heave_mode><surge_velocity>0.5</surge_velocity>"
        "<tolerance_xy>2</tolerance_xy><no_altitude_goes_up>false</no_altitude_goes_up>")
PARK = GOTO.replace("<tolerance_xy>2</tolerance_xy>", "<final_yaw>0</final_yaw><use_yaw>false</use_yaw><time>60</time>")


@pytest.mark.parametrize("hm", ["1", "2"])
def test_altitude_modes_refused_with_the_line(tmp_path, hm):
    f = tmp_path / "alt.xml"
    f.write_text(_one_step("goto", GOTO.format(hm=hm)))
    with pytest.raises(ParameterError, match=rf"alt.xml:7: mission_step 2 .*heave_mode {hm} .*refused"):
        read_cola2_mission(f, ORIGIN)


def test_park_refused_or_mapped_to_a_waypoint(tmp_path):
    f = tmp_path / "park.xml"
    f.write_text(_one_step("park", PARK.format(hm="0")))
    with pytest.raises(ParameterError, match=r"park.xml:6: mission_step 2 .*refused, the bridge has no timed hold"):
        read_cola2_mission(f, ORIGIN)
    spec = read_cola2_mission(f, ORIGIN, park="waypoint")
    wps = mission_waypoints(spec)
    assert len(wps) == 2 and wps[1][0] == pytest.approx(55.5, abs=0.1) and wps[1][2] == 3.0
    assert any("park" in n and "60 s hold" in n for n in spec.notes)


def test_section_from_elsewhere_adds_its_start_and_actions_are_noted(tmp_path):
    body = ("<initial_latitude>41.7775</initial_latitude><initial_longitude>3.0350</initial_longitude>"
            "<initial_depth>3</initial_depth>" + GOTO.format(hm="0"))
    acts = "<actions_list><action><action_id>start_camera</action_id></action></actions_list>"
    f = tmp_path / "sec.xml"
    f.write_text(_one_step("section", body, acts))
    spec = read_cola2_mission(f, ORIGIN)
    wps = mission_waypoints(spec)
    assert len(wps) == 3 and wps[1][1] == pytest.approx(41.6, abs=0.1)     # the section's start, 41.6 m east
    assert mission_tolerances(spec)[0] == pytest.approx([2.0, 2.0, 2.0])
    assert any("start_camera" in n for n in spec.notes) and any("initial point" in n for n in spec.notes)


@pytest.mark.parametrize("text,where", [
    ("<mission><version>2.0</version>\n<mission_step>\n<maneuver type='goto'>\n</mission_step></mission>",
     r"bad.xml:4: not well-formed XML \(mismatched tag"),
    ("<mission><version>1.0</version></mission>", r"bad.xml:1: the first element .*version>2.0"),
    ("<plan/>", r"bad.xml:1: the root element must be <mission>"),
    ("<mission><version>2.0</version></mission>", r"bad.xml:1: no <mission_step>"),
    (_one_step("goto", GOTO.format(hm="0").replace("<final_depth>3</final_depth>", "")),
     r"bad.xml:6: mission_step 2 <maneuver type='goto'>: missing <final_depth>"),
    (_one_step("goto", GOTO.format(hm="0").replace("41.7780", "north")),
     r"bad.xml:7: mission_step 2 .*final_latitude: must be a number, got 'north'"),
    (_one_step("goto", GOTO.format(hm="0").replace("<surge_velocity>0.5", "<surge_velocity>-1")),
     r"surge_velocity: must be > 0"),
    (_one_step("orbit", GOTO.format(hm="0")), r"bad.xml:6: mission_step 2: maneuver type must be goto, section or park"),
    ("<!DOCTYPE m [<!ENTITY a 'b'>]><mission/>", r"bad.xml:1: a DOCTYPE"),
])
def test_malformed_files_are_one_line_saying_where(tmp_path, text, where):
    f = tmp_path / "bad.xml"
    f.write_text(text)
    with pytest.raises(ParameterError, match=where) as exc:
        read_cola2_mission(f, ORIGIN)
    assert "\n" not in str(exc.value)


def test_yaml_missions_unchanged():
    spec = load_mission()
    assert spec.coverage is not None and spec.latlon_origin is None and spec.notes == ()


def test_a_mission_far_from_its_origin_is_refused(tmp_path):
    f = tmp_path / "far.xml"
    f.write_text(write_cola2_mission(WPS[:2], ORIGIN))
    with pytest.raises(ParameterError, match=r"far.xml:\d+: a waypoint 1\d\d km from the NED origin"):
        read_cola2_mission(f, (42.8, 3.0345))


def test_out_of_range_values_say_the_range(tmp_path):
    f = tmp_path / "r.xml"
    f.write_text(_one_step("goto", GOTO.format(hm="0").replace("<final_depth>3", "<final_depth>-1")))
    with pytest.raises(ParameterError, match=r"r.xml:7: .*final_depth: must be >= 0, got -1"):
        read_cola2_mission(f, ORIGIN)
    f.write_text(_one_step("goto", GOTO.format(hm="0").replace("41.7780", "91")))
    with pytest.raises(ParameterError, match=r"final_latitude: must be within \[-90, 90\], got 91"):
        read_cola2_mission(f, ORIGIN)
