"""The heartbeat, the captain and a second station (issue 20; SPEC 12)."""
from __future__ import annotations

from dataclasses import replace

from g500_onshore.gnc.cola2_link import Cola2Link, heartbeat_reply, other_stations
from g500_onshore.params import load_bridge

S = load_bridge().cola2


def test_reply_is_n_plus_one_ack() -> None:
    assert heartbeat_reply("7 ok") == "8 ack"
    assert heartbeat_reply("7 ack") is None and heartbeat_reply("") is None


def test_answers_only_while_healthy_and_the_station() -> None:
    link = Cola2Link(S)
    assert link.on_heartbeat(1.0, "1 ok", loop_age=0.1, nav_fresh=True) == "2 ack"
    assert link.on_heartbeat(2.0, "2 ok", loop_age=5.0, nav_fresh=True) is None
    assert "control loop" in link.unanswered_reason
    assert link.on_heartbeat(3.0, "3 ok", loop_age=0.1, nav_fresh=False) is None
    assert "navigation" in link.unanswered_reason
    assert link.on_heartbeat(4.0, "4 ok", loop_age=0.1, nav_fresh=True) == "5 ack"
    off = Cola2Link(replace(S, station=False))
    assert off.on_heartbeat(1.0, "1 ok", loop_age=0.1, nav_fresh=True) is None
    assert link.heartbeat_age(5.5) == 1.5


def test_captain_mission_blocks_the_start_idle_does_not() -> None:
    link = Cola2Link(S)
    assert link.captain_blocks(0.0) == ""             # unknown: not blocking
    link.on_captain(1.0, 2, "mission survey.xml")
    assert "MISSION" in link.captain_blocks(1.5) and "survey.xml" in link.captain_blocks(1.5)
    assert link.captain_blocks(10.0) == ""            # not fresh
    link.on_captain(11.0, 0)
    assert link.captain_blocks(11.0) == "" and link.captain(11.0) == "IDLE"
    link.on_captain(12.0, 5)                           # our external mission
    assert link.captain_blocks(12.0) == ""


def test_second_station_is_named() -> None:
    link = Cola2Link(S)
    assert link.on_stations(["/onshore"], "/onshore") == ""
    w = link.on_stations(["/onshore", "/teleoperation_station"], "/onshore")
    assert "/teleoperation_station" in w and "second station" in w
    assert other_stations(["/b", "/a", "/me", ""], "/me") == ["/a", "/b"]
