"""params/core.py: the validators, the unknown-key check and the one override mechanism."""
from __future__ import annotations

import math

import pytest

from g500_onshore.params.core import (CONFIG_DIR, ParameterError, UnknownKeyError, apply_overrides, boolean, check_keys,
                                      flatten, index, integer, load_yaml, mapping, number, optional_number,
                                      parse_with_overrides, required, vector)


def _name(fn) -> str:
    with pytest.raises(ParameterError) as e:
        fn()
    assert f"'{e.value.name}'" in str(e.value)
    return e.value.name


def test_number_checks_type_finiteness_and_range() -> None:
    assert number("x", 2) == 2.0 and number("x", "1.5") == 1.5
    for bad in (True, None, "abc", [1], math.nan, math.inf):
        assert _name(lambda: number("a.b", bad)) == "a.b"
    assert _name(lambda: number("a", 0.0, positive=True)) == "a"
    assert _name(lambda: number("a", -1e-9, nonneg=True)) == "a"
    assert _name(lambda: number("a", 2.0, hi=1.0)) == "a"
    assert _name(lambda: number("a", -2.0, lo=-1.0)) == "a"
    assert optional_number("a", None) is None and optional_number("a", 3, positive=True) == 3.0


def test_integers_indices_booleans_mappings_vectors() -> None:
    assert integer("i", 3, lo=1) == 3 and index("i", 0) == 0
    for bad in (True, 1.0, -1, "1"):
        assert _name(lambda: index("j.axes.surge", bad)) == "j.axes.surge"
    assert _name(lambda: integer("i", 6, hi=5)) == "i"
    assert boolean("b", False) is False and _name(lambda: boolean("b", "yes")) == "b"
    assert mapping("m", None) == {} and _name(lambda: mapping("m", [1])) == "m"
    assert vector("v", [1, 2], 2) == (1.0, 2.0)
    assert _name(lambda: vector("v", [1, "x"], 2)) == "v[1]"
    assert _name(lambda: vector("v", [1], 2)) == "v"
    assert _name(lambda: vector("v", "1,2")) == "v"
    assert _name(lambda: required("s", {}, "k")) == "s.k"


def test_check_keys_names_the_first_unknown_key() -> None:
    check_keys("s", {"a": 1}, ("a", "b"))
    with pytest.raises(UnknownKeyError) as e:
        check_keys("s", {"zz": 1, "c": 2, "a": 3}, ("a", "b"))
    assert e.value.name == "s.c" and "expected one of a, b" in str(e.value)
    with pytest.raises(UnknownKeyError, match="takes no keys"):
        check_keys("modes.paper", {"x": 1}, ())


def test_apply_overrides_dotted_keys_copy_and_create() -> None:
    data = {"link": {"delay": 0.1, "loss": 0.0}, "seed": 1}
    out = apply_overrides(data, {"link.delay": 0.3, "plant.coefficients": "previous", "seed": 4}, "scenario")
    assert out == {"link": {"delay": 0.3, "loss": 0.0}, "seed": 4, "plant": {"coefficients": "previous"}}
    assert data == {"link": {"delay": 0.1, "loss": 0.0}, "seed": 1}           # not changed
    assert apply_overrides(data, None) == data
    assert _name(lambda: apply_overrides(data, {"seed.x": 1}, "scenario")) == "scenario.seed"
    assert _name(lambda: apply_overrides(data, {"link..delay": 1}, "scenario")) == "scenario.link..delay"


def test_flatten_then_apply_is_a_deep_merge() -> None:
    base = {"a": {"b": 1, "c": {"d": 2, "e": 3}}, "l": [1, 2]}
    over = {"a": {"c": {"e": 30}}, "l": [9], "n": None, "empty": {}}
    assert flatten(over) == {"a.c.e": 30, "l": [9], "n": None}
    assert apply_overrides(base, flatten(over)) == {"a": {"b": 1, "c": {"d": 2, "e": 30}}, "l": [9], "n": None}


def test_unknown_override_named_in_full() -> None:
    def parse(d):
        check_keys("s", d, ("link",))
        check_keys("s.link", d["link"], ("delay",))
        return d

    assert parse_with_overrides(parse, {"link": {"delay": 1}}, {"link.delay": 2}, "s") == {"link": {"delay": 2}}
    assert _name(lambda: parse_with_overrides(parse, {"link": {}}, {"lnk.delay": 2}, "s")) == "s.lnk.delay"
    assert _name(lambda: parse_with_overrides(parse, {"link": {}}, {"link.dely": 2}, "s")) == "s.link.dely"
    assert _name(lambda: parse_with_overrides(parse, {"link": {}, "x": 1}, {}, "s")) == "s.x"


def test_load_yaml_errors_name_the_file_kind(tmp_path) -> None:
    assert _name(lambda: load_yaml(tmp_path / "nope.yaml", "mission")) == "mission"
    p = tmp_path / "a.yaml"
    p.write_text("[1, 2]\n")
    assert _name(lambda: load_yaml(p, "scenario")) == "scenario"
    p.write_text("name: x\na: [1\n")
    with pytest.raises(ParameterError) as e:             # a syntax error: one line FILE:LINE:COL: ...
        load_yaml(p, "scenario")
    assert e.value.name == "scenario" and "\n" not in str(e.value)
    # libyaml says "did not find expected ...", PyYAML's own scanner "expected ..."
    assert str(e.value).startswith(f"{p}:3:1: scenario is not valid YAML: ")
    assert "expected ',' or ']'" in str(e.value)
    p.write_text("")
    assert load_yaml(p) == {}


def test_the_fast_loader_reads_every_config_file_as_pyyamls_own_safe_loader() -> None:
    import yaml

    from g500_onshore.params.core import SAFE_LOADER

    assert SAFE_LOADER is getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    files = sorted(CONFIG_DIR.rglob("*.yaml"))
    assert len(files) >= 5
    for f in files:
        text = f.read_text(encoding="utf-8")
        assert yaml.load(text, Loader=SAFE_LOADER) == yaml.load(text, Loader=yaml.SafeLoader), f
