# A short 2-waypoint mission for the campaign tests (one 12 m leg at 1 m depth).
waypoints:
  - [0.0, 0.0, 1.0]
  - [12.0, 0.0, 1.0]
acceptance_radius: 1.0
yaw_tolerance_deg: 5.0
