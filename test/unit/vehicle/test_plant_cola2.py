"""Named plants and the third round's plant keys (SPEC 12): COLA2's own Girona500 model, a
plant wired with the other thrust matrix, buoyancy and thruster maximum."""
import numpy as np
import pytest

from g500_onshore.params import ParameterError, load_coefficients, load_scenario, load_vehicle, parse_scenario
from g500_onshore.params.core import CONFIG_DIR
from g500_onshore.vehicle.plant import SimulatedVehicle, plant_vehicle
from g500_onshore.vehicle.thrusters import ThrusterModel

L = 0.2432


def test_cola2_girona500_is_cola2s_simulation_model():
    sc = load_scenario("harsh", {"plant.model": "cola2_girona500"})
    p = sc.plant
    assert (p.model, p.coefficients, p.thruster_time_constant, p.buoyancy_mass, p.max_thrust) == \
        ("cola2_girona500", "previous", 0.1, 182.0, 100.0)
    v = plant_vehicle(load_vehicle(), p)
    assert v.mass == 180.0
    assert v.volume * v.water_density == pytest.approx(182.0)                 # 182 kg of buoyancy
    assert v.net_buoyancy == pytest.approx(2.0 * v.gravity)
    assert v.coefficients == load_coefficients(CONFIG_DIR / "coefficients_previous.yaml")
    tm = ThrusterModel(v.thrusters)
    assert tm.setpoint_to_force([1.0, -1.0]).tolist() == [100.0, -100.0]     # thrusters up to 100 N
    # the curve keeps its shape, stretched along the force axis: s(f') = s_vehicle(f' 95.122 / 100)
    own = ThrusterModel(load_vehicle().thrusters)
    assert tm.force_to_setpoint(50.0) == pytest.approx(own.force_to_setpoint(50.0 * 95.122 / 100.0))
    assert SimulatedVehicle.from_scenario(sc, load_vehicle()).time_constant == 0.1


def test_named_plant_keys_are_overridden_by_the_scenarios():
    sc = parse_scenario({"plant": {"model": "cola2_girona500", "thruster_time_constant": 0.3}})
    assert sc.plant.thruster_time_constant == 0.3 and sc.plant.coefficients == "previous"


@pytest.mark.parametrize("plant,key", [
    ({"model": "no_such_plant"}, "scenario.plant.model"),
    ({"model": "perturbed_1"}, "scenario.plant.model"),           # a coefficients file, not a plant
    ({"thrust_matrix": 3}, "scenario.plant.thrust_matrix"),
    ({"buoyancy_mass": -1.0}, "scenario.plant.buoyancy_mass"),
    ({"max_thrust": "big"}, "scenario.plant.max_thrust"),
])
def test_bad_plant_keys(plant, key):
    with pytest.raises(ParameterError) as exc:
        parse_scenario({"plant": plant})
    assert exc.value.name == key


def test_plant_with_the_article_matrix_turns_the_other_way():
    sc = load_scenario("paper", {"plant.thrust_matrix": "article"})
    v = plant_vehicle(load_vehicle(), sc.plant)
    assert np.array_equal(ThrusterModel(v.thrusters).T[3], [L, -L, 0, 0, 0])
    assert ThrusterModel(load_vehicle().thrusters).T[3].tolist() == [-L, L, 0, 0, 0]
    with pytest.raises(ParameterError, match="scenario.plant.thrust_matrix"):
        plant_vehicle(load_vehicle(), load_scenario("paper", {"plant.thrust_matrix": "sideways"}).plant)


def test_vehicle_side_keys():
    sc = parse_scenario({"safety_events": [{"t": 5, "level": 4, "text": "leak"}]})
    assert sc.vehicle_side == "cola2" and sc.thrusters_enabled_at_start
    assert sc.safety_events == ((5.0, 4, "leak"),)
    for bad, key in (({"safety_events": [{"t": 1, "level": 7}]}, "scenario.safety_events[0].level"),
                     ({"safety_events": "x"}, "scenario.safety_events"),
                     ({"thrusters_enabled_at_start": "yes"}, "scenario.thrusters_enabled_at_start")):
        with pytest.raises(ParameterError) as exc:
            parse_scenario(bad)
        assert exc.value.name == key
