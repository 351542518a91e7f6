"""config/plotjuggler_layout.xml: XML that parses, naming only topics and fields the product's bags carry."""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import asdict

from g500_onshore import cli, interfaces
from g500_onshore.params import CONFIG_DIR, load_topics
from g500_onshore.trials.bagio import read_trial

LAYOUT = CONFIG_DIR / "plotjuggler_layout.xml"


def _curves(root: ET.Element) -> list[str]:
    names = []
    for c in root.iter("curve"):
        if c.get("curve_x"):
            names += [c.get("curve_x"), c.get("curve_y")]
        else:
            names.append(c.get("name"))
    return names


def _field_ok(store, msgtype: str, path: list[str]) -> bool:
    """Walk ``path`` (``position/north``, ``setpoints[4]``) through the message definition."""
    fields = dict(store.fielddefs[msgtype][1])
    head, rest = path[0], path[1:]
    m = re.fullmatch(r"(\w+)(\[\d+\])?", head)
    if not m or m.group(1) not in fields:
        return False
    kind, sub = fields[m.group(1)]
    if m.group(2):                                   # an array element: a sequence of base values
        return kind.name in ("SEQUENCE", "ARRAY") and not rest
    if kind.name == "NAME":
        return bool(rest) and _field_ok(store, sub, rest)
    return kind.name == "BASE" and not rest


def test_layout_parses_and_names_what_the_bags_carry(tmp_path):
    root = ET.parse(LAYOUT).getroot()
    assert root.tag == "root" and root.find("tabbed_widget") is not None
    curves = _curves(root)
    assert len(curves) >= 10
    selected = root.find(".//plugin[@ID='DataLoad ROS bags']/selected_topics").get("value").split(";")
    configured = set(asdict(load_topics()).values())
    assert set(selected) <= configured

    # a short simulated mission: the bag the simulator writes (as the bridge's and the demo's)
    mission = tmp_path / "m.yaml"
    mission.write_text("waypoints: [[0, 0, 0.5], [4, 0, 0.5]]\n")
    bag = tmp_path / "s.bag"
    assert cli.main(["simulate", "--mission", str(mission), "--bag", str(bag), "--json"]) == 0
    carried = read_trial(bag).topics
    store = interfaces.typestore()
    for name in curves:
        topic = max((t for t in selected if name.startswith(t + "/")), key=len, default=None)
        assert topic is not None, f"{name}: not a selected topic"
        assert topic in carried, f"{topic}: not in the simulator's bag"
        assert _field_ok(store, carried[topic].msgtype, name[len(topic) + 1:].split("/")), name
    for t in selected:
        assert t in carried and any(c.startswith(t + "/") for c in curves)
