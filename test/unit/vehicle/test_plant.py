"""The simulated vehicle side (issue 11): plant coefficients, thruster lag, thrust scale."""
from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace

import pytest

from g500_onshore.params import (CONFIG_DIR, ParameterError, PlantParams, load_coefficients, load_mission,
                                 load_scenario, load_vehicle, parse_scenario, resolve_plant_coefficients)
from g500_onshore.sim.loop import MissionLoop, simulate_mission
from g500_onshore.vehicle.plant import SimulatedVehicle, plant_vehicle

SP = (-0.4, -0.4, 0.3, 0.3, 0.5)       # forward, down, sway: a wrench with every DOF but yaw


def _vehicle(plant: PlantParams) -> SimulatedVehicle:
    v = SimulatedVehicle(plant_vehicle(load_vehicle(), plant), plant)
    assert v.accept(0.0, SP) is None
    return v


def test_no_lag_delivers_the_thruster_curves_wrench() -> None:
    v = _vehicle(PlantParams())
    x = v.step(0.0, (0.0,) * 8, 0.05)
    assert v.wrench == v.thrusters.wrench_tuple_from_setpoints(SP)
    assert x == v.model.step_tuple((0.0,) * 8, v.wrench, 0.05)


def test_thrust_scale_scales_every_component() -> None:
    full, scaled = _vehicle(PlantParams()), _vehicle(PlantParams(thrust_scale=0.85))
    full.step(0.0, (0.0,) * 8, 0.05)
    scaled.step(0.0, (0.0,) * 8, 0.05)
    for a, b in zip(full.wrench, scaled.wrench):
        assert b == pytest.approx(0.85 * a, rel=1e-12)


def test_lag_is_the_exact_first_order_response() -> None:
    tau = 0.2
    v = _vehicle(PlantParams(thruster_time_constant=tau))
    target = v.thrusters.wrench_tuple_from_setpoints(SP)
    x = (0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for k in range(4):                       # 0.2 s = one time constant, in steps of 0.05 s
        x = v.step(0.05 * k, x, 0.05)
    for w, c in zip(v.wrench, target):
        assert w == pytest.approx(c * (1.0 - math.exp(-1.0)), rel=1e-9)
    # the step size does not change the response (exact integration, not Euler)
    v2 = _vehicle(PlantParams(thruster_time_constant=tau))
    for k in range(20):
        v2.step(0.01 * k, x, 0.01)
    for a, b in zip(v.wrench, v2.wrench):
        assert a == pytest.approx(b, rel=1e-9)


def test_watchdog_zeroes_stale_setpoints_through_the_lag() -> None:
    v = _vehicle(PlantParams(thruster_time_constant=0.1))
    x = (0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for k in range(100):                     # 5 s: the 0.3 s watchdog has long fired
        x = v.step(0.05 * k, x, 0.05)
    assert max(abs(w) for w in v.wrench) < 1e-6


def test_plant_coefficients_by_name_and_path(tmp_path) -> None:
    assert resolve_plant_coefficients("previous") == load_coefficients(CONFIG_DIR / "coefficients_previous.yaml")
    prev = plant_vehicle(load_vehicle(), PlantParams(coefficients="previous"))
    assert prev.coefficients == load_coefficients(CONFIG_DIR / "coefficients_previous.yaml")
    f = tmp_path / "c.yaml"
    f.write_text((CONFIG_DIR / "coefficients_previous.yaml").read_text())
    assert plant_vehicle(load_vehicle(), PlantParams(coefficients=str(f))).coefficients == prev.coefficients


@pytest.mark.parametrize("plant, key", [
    ({"coefficients": "nope"}, "scenario.plant.coefficients"),
    ({"coefficients": 3}, "scenario.plant.coefficients"),
    ({"thruster_time_constant": -0.1}, "scenario.plant.thruster_time_constant"),
    ({"thruster_time_constant": "x"}, "scenario.plant.thruster_time_constant"),
    ({"thrust_scale": 0.0}, "scenario.plant.thrust_scale"),
    ({"thrust_scale": float("nan")}, "scenario.plant.thrust_scale"),
    ({"lag": 0.2}, "scenario.plant.lag"),
])
def test_bad_plant_keys_name_the_key(plant, key) -> None:
    with pytest.raises(ParameterError) as exc:
        parse_scenario({"plant": plant})
    assert exc.value.name == key


def test_g500_simulate_bad_plant_exits_2(tmp_path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text("plant: {thrust_scale: -1}\n")
    r = subprocess.run([sys.executable, "-m", "g500_onshore.cli", "simulate", "--scenario", str(f)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "scenario.plant.thrust_scale" in r.stderr and "Traceback" not in r.stderr


def test_scenario_plant_changes_the_run_and_coefficients_flag_overrides_it() -> None:
    m = load_mission()
    sc = replace(load_scenario("paper"), max_time=60.0)
    own = MissionLoop(m, sc).run()
    prev_sc = replace(sc, plant=PlantParams(coefficients="previous"))
    prev = MissionLoop(m, prev_sc).run()
    assert prev.vehicle.vehicle.coefficients != own.vehicle.vehicle.coefficients
    assert prev.x != own.x
    # the controller keeps config/'s model whatever the plant
    assert prev.cycle.vehicle.coefficients == own.cycle.vehicle.coefficients
    # --coefficients FILE overrides plant.coefficients
    over = MissionLoop(m, prev_sc, coefficients=str(CONFIG_DIR / "coefficients_current.yaml")).run()
    assert over.x == own.x
    s = simulate_mission(m, prev_sc).summary
    assert s["mission_time"] == pytest.approx(prev.summary()["mission_time"])
