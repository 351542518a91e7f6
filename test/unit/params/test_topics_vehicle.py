"""params/topics.py and params/vehicle.py."""
from __future__ import annotations

import pytest
import yaml

from g500_onshore.params import CONFIG_DIR, ParameterError, load_topics, load_vehicle


def test_topics_are_the_files() -> None:
    raw = yaml.safe_load((CONFIG_DIR / "topics.yaml").read_text())
    assert load_topics().as_dict() == raw


def test_topic_file_and_overrides_replace_what_they_name(tmp_path) -> None:
    p = tmp_path / "t.yaml"
    p.write_text("joy: /my/joy\n")
    t = load_topics(p, {"navigation": " /nav "})
    assert t.joy == "/my/joy" and t.navigation == "/nav" and t.path == load_topics().path


@pytest.mark.parametrize("over,name", [
    ({"navigaton": "/x"}, "topics.navigaton"),
    ({"joy": ""}, "topics.joy"),
    ({"joy": 3}, "topics.joy"),
])
def test_bad_topics_are_named(over, name) -> None:
    with pytest.raises(ParameterError) as e:
        load_topics(overrides=over)
    assert e.value.name == name


def test_an_optional_topic_may_be_switched_off() -> None:
    assert load_topics(overrides={"safety_status": ""}).safety_status == ""


def test_vehicle_dotted_overrides_and_unknown_keys() -> None:
    v = load_vehicle(overrides={"thrusters.positive.max_force": 90.0, "water_density": 1000.0})
    assert v.thrusters.positive.max_force == 90.0 and v.water_density == 1000.0
    assert v.thrusters.negative == load_vehicle().thrusters.negative
    for key, name in (("lenght", "vehicle.lenght"), ("thrusters.colour", "vehicle.thrusters.colour")):
        with pytest.raises(ParameterError) as e:
            load_vehicle(overrides={key: 1.0})
        assert e.value.name == name
