"""sim_vehicle_node's plant keys (issue 11): from the scenario file or ~plant/..., checked."""
from __future__ import annotations

import pytest

from g500_onshore import params as P
from g500_onshore.ros import params as RP
from g500_onshore.vehicle.plant import plant_vehicle


def getter(values: dict):
    def get(name, default=None):
        return values.get(name, default)
    return get


def test_private_plant_parameters_override_the_scenarios(tmp_path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text("plant: {coefficients: previous, thruster_time_constant: 0.2}\n")
    sc = RP.load_scenario_params(getter({"~scenario": str(f), "~plant": {"thrust_scale": 0.9}}))
    assert sc.plant == P.PlantParams("previous", 0.2, 0.9)
    prev = plant_vehicle(P.load_vehicle(), sc.plant)
    assert prev.coefficients.N_rdot == 0.0            # Table 2's previous column


@pytest.mark.parametrize("plant, key", [({"thrust_scale": -1.0}, "plant.thrust_scale"),
                                        ({"coefficients": "nope"}, "plant.coefficients"),
                                        ({"lag": 0.1}, "plant.lag")])
def test_bad_plant_parameters_name_the_ros_parameter(plant, key) -> None:
    with pytest.raises(P.ParameterError) as exc:
        RP.load_scenario_params(getter({"~scenario": "harsh", "~plant": plant}))
    assert exc.value.name == key
