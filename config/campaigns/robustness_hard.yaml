# The worst cells of every class of the robustness grid (config/campaigns/robustness.yaml):
# every plant, the thrusters ideal or both impaired (run with
# --filter "plant.thruster_time_constant=0.0,plant.thrust_scale=1.0|plant.thruster_time_constant=0.2,plant.thrust_scale=0.85"),
# one-way delay 0.3 and 0.5 s, both losses, 0.2 and 0.4 m/s in the 4 directions, seed 1.
name: robustness_hard
mission: config/mission_harbour.yaml
scenario: harsh
grid:
  plant.coefficients: [current, previous, plants/perturbed_1.yaml, plants/perturbed_2.yaml,
                       plants/perturbed_3.yaml, plants/perturbed_4.yaml]
  plant.thruster_time_constant: [0.0, 0.2]
  plant.thrust_scale: [1.0, 0.85]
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
