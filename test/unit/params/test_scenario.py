"""params/scenario.py: scenarios, the plant section (SPEC section 10) and dotted-key overrides."""
from __future__ import annotations

import pytest
import yaml

from g500_onshore.params import (CONFIG_DIR, ParameterError, PlantParams, load_coefficients, load_scenario,
                                 parse_scenario, resolve_plant_coefficients, scenario_from_mapping)


def _name(fn) -> str:
    with pytest.raises(ParameterError) as e:
        fn()
    return e.value.name


def test_plant_defaults_are_the_model() -> None:
    assert load_scenario("paper").plant == PlantParams("current", 0.0, 1.0)
    assert parse_scenario({}).plant == PlantParams()


def test_plant_section_is_read() -> None:
    s = parse_scenario({"plant": {"coefficients": "previous", "thruster_time_constant": 0.2, "thrust_scale": 0.9}})
    assert s.plant == PlantParams("previous", 0.2, 0.9)


@pytest.mark.parametrize("plant,name", [
    ({"coefficients": "older"}, "scenario.plant.coefficients"),
    ({"coefficients": 3}, "scenario.plant.coefficients"),
    ({"coefficients": ""}, "scenario.plant.coefficients"),
    ({"thruster_time_constant": -0.1}, "scenario.plant.thruster_time_constant"),
    ({"thruster_time_constant": "slow"}, "scenario.plant.thruster_time_constant"),
    ({"thrust_scale": 0.0}, "scenario.plant.thrust_scale"),
    ({"thrust_scale": float("nan")}, "scenario.plant.thrust_scale"),
    ({"drag": 1.0}, "scenario.plant.drag"),
])
def test_bad_plant_is_named(plant, name) -> None:
    assert _name(lambda: parse_scenario({"plant": plant})) == name
    assert _name(lambda: parse_scenario({"plant": [1, 2]})) == "scenario.plant"


def test_resolve_plant_coefficients(tmp_path) -> None:
    assert resolve_plant_coefficients("current") == load_coefficients(CONFIG_DIR / "coefficients_current.yaml")
    assert resolve_plant_coefficients("previous") == load_coefficients(CONFIG_DIR / "coefficients_previous.yaml")
    assert resolve_plant_coefficients("previous") != resolve_plant_coefficients("current")
    data = yaml.safe_load((CONFIG_DIR / "coefficients_previous.yaml").read_text())
    data["coefficients"]["X_u"] = -55.0
    p = tmp_path / "mine.yaml"
    p.write_text(yaml.safe_dump(data))
    assert resolve_plant_coefficients(str(p)).X_u == -55.0
    assert parse_scenario({"plant": {"coefficients": str(p)}}).plant.coefficients == str(p)
    assert _name(lambda: resolve_plant_coefficients(str(tmp_path / "nope.yaml"))) == "scenario.plant.coefficients"


def test_overrides_are_dotted_scenario_keys() -> None:
    base = yaml.safe_load((CONFIG_DIR / "scenarios" / "harsh.yaml").read_text())
    s = scenario_from_mapping(base, {"link.delay": 0.3, "plant.coefficients": "previous", "seed": 3,
                                     "current.speed": 0.4})
    assert s.link.delay == 0.3 and s.link.loss == pytest.approx(0.05) and s.plant.coefficients == "previous"
    assert s.seed == 3 and s.current_speed == 0.4 and s.name == "harsh"
    assert load_scenario("harsh", {"link.delay": 0.3}) == scenario_from_mapping(base, {"link.delay": 0.3})
    assert load_scenario("harsh") == scenario_from_mapping(base)


@pytest.mark.parametrize("key,value,name", [
    ("link.delayy", 0.3, "scenario.link.delayy"),
    ("lnk.delay", 0.3, "scenario.lnk.delay"),
    ("plant.coefficient", "previous", "scenario.plant.coefficient"),
    ("weather", "bad", "scenario.weather"),
    ("link.delay", -1.0, "scenario.link.delay"),
    ("plant.thrust_scale", 0.0, "scenario.plant.thrust_scale"),
    ("seed.x", 1, "scenario.seed"),
])
def test_bad_override_is_named(key, value, name) -> None:
    assert _name(lambda: load_scenario("harsh", {key: value})) == name


def test_current_and_link_take_only_their_keys() -> None:
    assert _name(lambda: parse_scenario({"current": {"speed": 0.1, "heading": 3}})) == "scenario.current.heading"
    assert _name(lambda: parse_scenario({"link": {"latency": 0.1}})) == "scenario.link.latency"


def test_a_coefficients_file_is_read_again_only_when_it_changed(tmp_path) -> None:
    import os

    text = (CONFIG_DIR / "coefficients_current.yaml").read_text()
    f = tmp_path / "plant.yaml"
    f.write_text(text)
    first = load_coefficients(f)
    assert load_coefficients(f) is first            # unchanged: the set already read
    f.write_text(text.replace("-6.192", "-7.5"))    # the same file edited (Y_v)
    st = os.stat(f)
    os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))
    again = load_coefficients(f)
    assert again.Y_v == -7.5 and first.Y_v == -6.192
    f.write_text("coefficients: {X_u: nan}\n")       # and a broken edit is still an error
    with pytest.raises(ParameterError):
        load_coefficients(f)
