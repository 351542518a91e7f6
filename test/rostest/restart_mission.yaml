# A short square for the restart rostest (depth 2 m, 8 m legs).
waypoints:
  - [0.0, 0.0, 2.0]
  - [8.0, 0.0, 2.0]
  - [8.0, 8.0, 2.0]
  - [0.0, 8.0, 2.0]
  - [0.0, 0.0, 2.0]
acceptance_radius: 1.0
yaw_tolerance_deg: 5.0
