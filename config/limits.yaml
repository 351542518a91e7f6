# Bounds on every size a user types (issue 22). Beyond them a command stops with one line
# naming the value and its bound, exit status 2, before it allocates anything for it.
# Loaded by src/g500_onshore/params/limits.py; the README ("Limits") states them.
mission:
  max_waypoints: 10000        # waypoints of a mission (a coverage path: 2 per lane)
  max_lanes: 5000             # lanes of a coverage path: ceil(minor side / (2 R_AUV))
  max_length: 200000.0        # [m] horizontal length of the path through the waypoints
  max_extent: 100000.0        # [m] |N|, |E| of any corner or waypoint (local NED about the origin)
  max_depth: 500.0            # [m] waypoint depth (the Girona500 is rated to 500 m)
  max_surge_velocity: 3.0     # [m/s] a COLA2 mission's surge_velocity (coverage --surge-velocity)
simulation:
  max_time: 86400.0           # [s] mission time of one headless run (scenario max_time, --max-time)
  max_current_speed: 3.0      # [m/s] a scenario's or ident-data's current
  max_thruster_time_constant: 10.0   # [s] plant thruster lag (scenario, ident-data)
campaign:
  max_runs: 20000             # runs of one campaign: product of the grid's value counts x seeds
  max_seeds: 10000            # seeds of one campaign (a count n or a list)
  max_workers: 1024           # --workers (more than the CPUs are clamped to the CPUs, with a note)
commands:
  max_time_factor: 1000.0     # simulated seconds per wall second (demo, soak --time-factor)
  max_wait: 86400.0           # [s] a wall-clock wait: monitor --period, campaign --connect-timeout, soak --wall-timeout
  max_refreshes: 1000000      # monitor --count
