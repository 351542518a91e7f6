"""params/control.py: the controller file, with the pathframe mode's settings typed."""
from __future__ import annotations

from dataclasses import fields

import pytest
import yaml

from g500_onshore.params import (CONFIG_DIR, ParameterError, PathframeSettings, PidGains, PredictionSettings,
                                 load_controller)


def test_pathframe_settings_are_the_files_all_of_them() -> None:
    raw = yaml.safe_load((CONFIG_DIR / "controller.yaml").read_text())["modes"]["pathframe"]
    assert set(raw) == {f.name for f in fields(PathframeSettings)}
    pred = dict(raw["prediction"])
    pred["transit"] = None if pred["transit"] == "auto" else pred["transit"]
    pred["disturbance_limit"] = tuple(pred["disturbance_limit"])
    for mode in ("paper", "pathframe"):
        c = load_controller(mode=mode)
        got = {f.name: getattr(c.pathframe, f.name) for f in fields(PathframeSettings)}
        assert {k: v for k, v in got.items() if k != "prediction"} == {k: v for k, v in raw.items() if k != "prediction"}
        assert {f.name: getattr(c.pathframe.prediction, f.name) for f in fields(PredictionSettings)} == pred


def test_los_gains_follow_the_mode() -> None:
    pf, paper = load_controller(mode="pathframe"), load_controller(mode="paper")
    assert pf.los_gains == PidGains(pf.pathframe.los_kp, pf.pathframe.los_ki, 0.0, pf.los.integral_limit)
    assert paper.los_gains == paper.los


@pytest.mark.parametrize("key,value,name", [
    ("modes.pathframe.cruise_speed", 0.0, "controller.modes.pathframe.cruise_speed"),
    ("modes.pathframe.bandwidth_yaw", -1.0, "controller.modes.pathframe.bandwidth_yaw"),
    ("modes.pathframe.prediction.step", 0.0, "controller.modes.pathframe.prediction.step"),
    ("modes.pathframe.prediction.disturbance_limit", [1.0, 2.0], "controller.modes.pathframe.prediction.disturbance_limit"),
    ("modes.pathframe.buoyancy_feedforward", "yes", "controller.modes.pathframe.buoyancy_feedforward"),
    ("modes.pathframe.turbo", 1.0, "controller.modes.pathframe.turbo"),
    ("modes.pathframe.along_share", 0.0, "controller.modes.pathframe.along_share"),
    ("modes.pathframe.along_share", 1.2, "controller.modes.pathframe.along_share"),
    ("modes.pathframe.along_floor", -0.1, "controller.modes.pathframe.along_floor"),
    ("modes.pathframe.along_floor", 1.5, "controller.modes.pathframe.along_floor"),
    ("modes.paper.cruise_speed", 1.0, "controller.modes.paper.cruise_speed"),
    ("modes.fast", {}, "controller.modes.fast"),
    ("pid.roll", {"kp": 1.0}, "controller.pid.roll"),
    ("pid.north.kq", 1.0, "controller.pid.north.kq"),
])
def test_bad_controller_value_is_named(key, value, name) -> None:
    with pytest.raises(ParameterError) as e:
        load_controller(overrides={key: value})
    assert e.value.name == name


def test_a_missing_pathframe_key_is_named() -> None:
    raw = yaml.safe_load((CONFIG_DIR / "controller.yaml").read_text())
    del raw["modes"]["pathframe"]["delay_phase"]
    with pytest.raises(ParameterError) as e:
        load_controller(overrides={"modes": raw["modes"]})
    assert e.value.name == "controller.modes.pathframe.delay_phase"


def test_dotted_override() -> None:
    c = load_controller(overrides={"modes.pathframe.cruise_speed": 0.5, "pid.yaw.kp": 1.0})
    assert c.pathframe.cruise_speed == 0.5 and c.yaw.kp == 1.0 and c.north == load_controller().north
