# The robustness grid of issue 11 (SPEC section 10): the default controller on plants and
# links it was not tuned on. 6 plants x 2 lags x 2 thrust scales x 4 delays x 2 losses x
# (1 + 2 x 4) currents x 3 seeds = 5184 runs. `g500 campaign config/campaigns/robustness.yaml`
# (or tools/robustness_grid.py until it exists).
name: robustness
mission: config/mission_harbour.yaml
scenario: harsh
grid:
  plant.coefficients: [current, previous, plants/perturbed_1.yaml, plants/perturbed_2.yaml,
                       plants/perturbed_3.yaml, plants/perturbed_4.yaml]
  plant.thruster_time_constant: [0.0, 0.2]
  plant.thrust_scale: [1.0, 0.85]
  link.delay: [0.0, 0.15, 0.3, 0.5]
  link.loss: [0.05, 0.3]
  current.speed: [0.0, 0.2, 0.4]
  current.direction_deg: [0.0, 90.0, 180.0, 270.0]
seeds: 3
bars: {rmse: 0.30, depth_rmse: 0.2}
