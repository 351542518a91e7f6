# The robustness grid of issue 11 (SPEC section 10): the default controller on plants and
# links it was not tuned on. 6 plants x 2 thruster lags x 2 thrust scales x 4 one-way delays
# x 2 losses x 9 currents (none, 0.2 and 0.4 m/s towards 4 directions) x 3 seeds = 5184 runs
# (`g500 campaign config/campaigns/robustness.yaml --workers 2`).
# The lanes of the default mission run at 26.6 deg / 206.6 deg from North.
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
seeds: 3
bars: {rmse: 0.30, depth_rmse: 0.2}
