# The worst cells of every class of the robustness grid (config/campaigns/robustness.yaml),
# the check of docs/robustness.md ("The two runs that missed the 0.30 m bar"): every plant,
# the thrusters ideal or both impaired, one-way delay 0.3 and 0.5 s, both losses, 0.2 and
# 0.4 m/s in the 4 directions, seed 1: 384 runs.
#   g500 campaign config/campaigns/robustness_hard.yaml --workers 2
# ("plant" comes first: it sets the thrusters, then plant.coefficients picks the hull.)
name: robustness_hard
mission: config/mission_harbour.yaml
scenario: harsh
grid:
  plant:
    - {thruster_time_constant: 0.0, thrust_scale: 1.0}
    - {thruster_time_constant: 0.2, thrust_scale: 0.85}
  plant.coefficients: [current, previous, plants/perturbed_1.yaml, plants/perturbed_2.yaml,
                       plants/perturbed_3.yaml, plants/perturbed_4.yaml]
  link.delay: [0.3, 0.5]
  link.loss: [0.05, 0.3]
  current:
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
