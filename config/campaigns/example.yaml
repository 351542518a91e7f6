# A small example campaign (g500 campaign config/campaigns/example.yaml): the harbour
# mission in the harsh scenario, one-way link delay against current speed, two seeds each.
name: example
mission: config/mission_harbour.yaml
scenario: harsh
mode: pathframe
grid:
  link.delay: [0.0, 0.15, 0.3]
  current.speed: [0.0, 0.2, 0.4]
seeds: 2
bars: {rmse: 0.15, depth_rmse: 0.2}
