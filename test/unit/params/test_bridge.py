"""params/bridge.py: config/bridge.yaml -> the filter, arbiter and joystick settings."""
from __future__ import annotations

import math
from dataclasses import fields

import pytest
import yaml

from g500_onshore.params import CONFIG_DIR, ParameterError, load_bridge, parse_bridge
from g500_onshore.params.chi2 import chi2_cdf, chi2_quantile, chi2_sf


def test_default_settings_load_and_gate_threshold():
    b = load_bridge()
    assert b.navigation.max_age == 1.0
    assert b.navigation.gate_threshold == pytest.approx(25.90, abs=0.01)   # chi2(3) at 0.99999
    assert b.arbiter.joystick.timeout == 0.5 and b.arbiter.nav_timeout == 1.0


@pytest.mark.parametrize("key,value,name", [
    ("navigation_filter.max_age", -1.0, "bridge.navigation_filter.max_age"),
    ("navigation_filter.sigma_floor.north", 0.0, "bridge.navigation_filter.sigma_floor.north"),
    ("navigation_filter.reinit_after", 0, "bridge.navigation_filter.reinit_after"),
    ("navigation_filter.backend", "dense", "bridge.navigation_filter.backend"),   # removed: one filter
    ("navigation_filter.bogus", 1, "bridge.navigation_filter.bogus"),
    ("timeouts.joystick", "soon", "bridge.timeouts.joystick"),
    ("joystick.axes.surge", 0, "bridge.joystick.axes"),
    ("joystick.buttons.stop", 0, "bridge.joystick.buttons.stop"),
    ("arbiter.abort_level", 9, "bridge.arbiter.abort_level"),
])
def test_bad_parameter_is_named(key, value, name):
    data = {}
    with pytest.raises(ParameterError) as exc:
        parse_bridge(data, {key: value})
    assert exc.value.name == name


def test_overrides_apply():
    b = load_bridge(overrides={"timeouts.joystick": 1.5, "navigation_filter.frozen_after": None})
    assert b.arbiter.joystick.timeout == 1.5
    assert b.navigation.frozen_after is None




def test_settings_hold_what_config_says() -> None:
    """Defaults live in config/bridge.yaml only: every field comes from the file."""
    raw = yaml.safe_load((CONFIG_DIR / "bridge.yaml").read_text())
    b = load_bridge()
    nf, a, j = raw["navigation_filter"], raw["arbiter"], raw["joystick"]
    n = b.navigation
    assert (n.max_age, n.future_tolerance, n.reinit_after, n.frozen_after) == \
        (nf["max_age"], nf["future_tolerance"], nf["reinit_after"], nf["frozen_after"])
    assert n.sigma_floor.yaw == pytest.approx(math.radians(nf["sigma_floor"]["yaw_deg"]))
    assert n.process_noise.yaw_acceleration == pytest.approx(math.radians(nf["process_noise"]["yaw_acceleration_deg"]))
    assert b.arbiter.frame_ids == a["frame_ids"] and b.arbiter.abort_level == a["abort_level"]
    assert b.arbiter.nav_timeout == raw["timeouts"]["navigation"]
    assert b.arbiter.safety_timeout == raw["timeouts"]["safety_status"]
    assert b.arbiter.joystick.axes == tuple(j["axes"][k] for k in ("surge", "sway", "heave", "yaw"))
    assert b.arbiter.joystick.timeout == raw["timeouts"]["joystick"]
    assert {k: getattr(b.viz, k) for k in raw["viz"]} == raw["viz"]


def test_settings_dataclasses_have_no_defaults() -> None:
    from g500_onshore.params import bridge as B

    for cls in (B.SigmaFloors, B.ProcessNoise, B.NavFilterSettings, B.JoystickSettings, B.ArbiterSettings,
                B.VizSettings):
        with_default = [f.name for f in fields(cls) if f.init and not _no_default(f)]
        assert not with_default, (cls.__name__, with_default)


def _no_default(f) -> bool:
    from dataclasses import MISSING

    return f.default is MISSING and f.default_factory is MISSING


def test_a_partial_mapping_is_merged_over_the_file() -> None:
    b = parse_bridge({"timeouts": {"joystick": 2.0}, "joystick": {"axes": {"surge": 7}}})
    d = load_bridge()
    assert b.arbiter.joystick.timeout == 2.0 and b.arbiter.nav_timeout == d.arbiter.nav_timeout
    assert b.arbiter.joystick.axes == (7,) + d.arbiter.joystick.axes[1:]
    assert b.navigation == d.navigation


def test_an_unknown_override_is_named_in_full() -> None:
    with pytest.raises(ParameterError) as e:
        load_bridge(overrides={"navigaton_filter.max_age": 1.0})
    assert e.value.name == "bridge.navigaton_filter.max_age"


@pytest.mark.parametrize("dof", [1, 2, 3])
def test_chi2_quantile_matches_scipy(dof: int) -> None:
    from scipy.stats import chi2

    ps = [i / 1000.0 for i in range(1, 1000)] + [1e-9, 1e-6, 0.99, 0.999, 0.9999, 0.99999, 0.999999, 1 - 1e-9]
    for p in ps:
        x = chi2_quantile(p, dof)
        assert x == pytest.approx(float(chi2.ppf(p, dof)), rel=1e-12, abs=1e-12), p
        assert chi2_cdf(x, dof) == pytest.approx(p, rel=1e-9)
        assert chi2_sf(x, dof) == pytest.approx(1.0 - p, rel=1e-6, abs=1e-15)


def test_chi2_refuses_what_it_cannot_compute() -> None:
    for bad in (0.0, 1.0, -0.1, math.nan):
        with pytest.raises(ValueError):
            chi2_quantile(bad, 3)
    with pytest.raises(ValueError):
        chi2_quantile(0.5, 4)


def test_clock_and_access_sections_are_part_of_the_settings() -> None:
    raw = yaml.safe_load((CONFIG_DIR / "bridge.yaml").read_text())
    b = load_bridge()
    assert b.clock.window == raw["clock"]["window"] and b.clock.tolerance == raw["clock"]["tolerance"]
    assert b.access.joystick_publishers == tuple(raw["access"]["joystick_publishers"] or ())
    with pytest.raises(ParameterError) as e:
        load_bridge(overrides={"clock.windw": 3.0})
    assert e.value.name == "bridge.clock.windw"
