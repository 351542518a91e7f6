# The sub-grid of the robustness grid (config/campaigns/robustness.yaml) that was flown for
# docs/robustness.md: every plant, delay, loss and current, seed 1, with the thrusters either
# ideal (lag 0, scale 1.0) or both impaired (lag 0.2 s, scale 0.85): 864 runs.
#   g500 campaign config/campaigns/robustness_subgrid.yaml --workers 2
# ("plant" comes first: it sets the thrusters, then plant.coefficients picks the hull.)
name: robustness_subgrid
mission: config/mission_harbour.yaml
scenario: harsh
grid:
  plant:
    - {thruster_time_constant: 0.0, thrust_scale: 1.0}
    - {thruster_time_constant: 0.2, thrust_scale: 0.85}
  plant.coefficients: [current, previous, plants/perturbed_1.yaml, plants/perturbed_2.yaml,
                       plants/perturbed_3.yaml, plants/perturbed_4.yaml]
  link.delay: [0.0, 0.15, 0.3, 0.5]
  link.loss: [0.05, 0.3]
  current:
    - {speed: 0.0, direction_deg: 0.0}
    - {speed: 0.2, direction_deg: 0.0}
    - {speed: 0.2, direction_deg: 90.0}
    - {speed: 0.2, direction_deg: 180.0}
    - {speed: 0.2, direction_deg: 270.0}
    - {speed: 0.4, direction_deg: 0.0}
    - {speed: 0.4, direction_deg: 90.0}
    - {speed: 0.4, direction_deg: 180.0}
    - {speed: 0.4, direction_deg: 270.0}
seeds: [1]
bars: {rmse: 0.30, depth_rmse: 0.2}
