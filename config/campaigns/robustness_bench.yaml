# The hard corner of the robustness grid (config/campaigns/robustness.yaml) that `make bench`
# runs in a few minutes: every plant, thruster lag 0.2 s, thrust scale 0.85, 30 % loss, the
# three non-zero delays, a cross current of 0.2 m/s and a 0.4 m/s current along the lanes.
name: robustness_bench
mission: config/mission_harbour.yaml
scenario: harsh
grid:
  plant.coefficients: [current, previous, plants/perturbed_1.yaml, plants/perturbed_2.yaml,
                       plants/perturbed_3.yaml, plants/perturbed_4.yaml]
  plant.thruster_time_constant: [0.2]
  plant.thrust_scale: [0.85]
  link.loss: [0.3]
  link.delay: [0.15, 0.3, 0.5]
  current: [{speed: 0.2, direction_deg: 90.0}, {speed: 0.4, direction_deg: 0.0}]
seeds: [1]
