# Girona500 AUV: the rigid-body and actuator facts of the 4-DOF model.
# Source: Villa et al. 2021 (Appl. Sci. 11, 11891), Table 1 and Eq. 5-8; thruster polynomials
# from COLA2's Girona500 configuration. Hydrodynamic coefficients live in coefficients_*.yaml.
mass: 180.00            # m [kg]                     (Table 1)
volume: 0.1837          # displaced volume nabla [m^3] (Table 1)
inertia_z: 40.70        # I_z [kg m^2]               (Table 1)
l_y1: 0.2432            # lateral lever arm, surge port thruster [m]      (Table 1)
l_y2: 0.2432            # lateral lever arm, surge starboard thruster [m] (Table 1)
water_density: 1025.0   # rho [kg/m^3] (sea water)
gravity: 9.81           # g [m/s^2]
coefficients: coefficients_current.yaml   # Table 2 set (relative to this file)

thrusters:
  # Columns in COLA2's thruster order on Girona500 (SPEC 3, 12): 1 surge on the port side,
  # 2 surge starboard, 3 heave bow, 4 heave stern, 5 sway. The setpoints the bridge writes
  # follow this order.
  names: [surge_port, surge_starboard, heave_bow, heave_stern, sway]
  # The thrust configuration matrix T in use (rows X, Y, Z, N; tau = T f, Eq. 5): one of
  # `configurations` below (a scenario's plant may fly another: plant.thrust_matrix).
  configuration: cola2
  # Entries are numbers or the Table 1 lever-arm names (l_y1, -l_y1, l_y2, -l_y2).
  configurations:
    # COLA2's Girona500 configuration (SPEC 12), the default. Physics agrees with the column
    # names: the port thruster (y = -l_y1 < 0) pushing astern (positive setpoint, X < 0)
    # turns the bow to port: N = -y X ... = -l_y1 per newton of thruster force.
    cola2:
      - [ -1.0, -1.0,  0.0,  0.0, 0.0]
      - [  0.0,  0.0,  0.0,  0.0, 1.0]
      - [  0.0,  0.0, -1.0, -1.0, 0.0]
      - [-l_y1, l_y2,  0.0,  0.0, 0.0]
    # The article's Eq. 6 (Villa et al. 2021): the yaw row with the opposite signs. It matches
    # the physics only if columns 1 and 2 are starboard and port; on a vehicle taking setpoints
    # in COLA2's order it turns the wrong way (kept to fly or check a wrong-signed vehicle).
    article:
      - [ -1.0, -1.0,  0.0,  0.0, 0.0]
      - [  0.0,  0.0,  0.0,  0.0, 1.0]
      - [  0.0,  0.0, -1.0, -1.0, 0.0]
      - [ l_y1, -l_y2, 0.0,  0.0, 0.0]
  # |f| [N] -> |setpoint| polynomial s = c0 + c1|f| + ... + c5|f|^5 (COLA2 Girona500).
  positive:
    coefficients: [0.0473235, 0.063145, -0.00256629, 5.2432528e-5, -5.0454768e-7, 1.842152e-9]
    max_force: 95.122
  negative:
    coefficients: [0.04997604, 0.05975017, -0.0022952, 4.39588388e-5, -3.9543457e-7, 1.34487e-9]
    max_force: 104.659
