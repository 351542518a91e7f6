# Default mission: a coverage rectangle like the article's harbour trial (Section 3.3, 4.3):
# R_AUV = 5 m, W = -20 m (area on the left of corner1 -> corner2), constant depth 4 m.
coverage:
  corner1: [0.0, 0.0]     # (N1, E1) [m]
  corner2: [40.0, 20.0]   # (N2, E2) [m]
  width: -20.0            # signed W [m]
  radius: 5.0             # R_AUV [m]
  depth: 4.0              # mission depth [m]
acceptance_radius: 1.0    # R_{k+1} of Eq. 17 [m]
yaw_tolerance_deg: 1.0    # minimum yaw error before the next waypoint becomes active [deg]
