# Onshore bridge parameters (SPEC section 6): navigation filter, priority arbiter, joystick
# mapping and timeouts. Loaded by g500_onshore.params.load_bridge(); every key may be
# overridden with a dotted name (e.g. "timeouts.joystick") from a launch file.
# Topic names live in topics.yaml. These values are the only defaults: code has none.

timeouts:
  navigation: 1.0        # [s] newest accepted fix older than this -> no autonomous thrust (COLA2: 1 s)
  joystick: 0.5          # [s] joystick holding control sends nothing valid for this long -> zero thrust
  safety_status: null    # [s] supervisor status older than this -> safety (null: the topic is optional)
  navigation_latch: 5.0  # [s] navigation unusable this long -> autonomy latched off until resume (null: never)

navigation_filter:
  max_age: 1.0               # [s] a fix with now - header.stamp above this is "stale"
  future_tolerance: 0.25     # [s] a fix stamped further than this ahead of now is a "future stamp"
  duplicate_tolerance: 1.0e-6  # [s] |stamp - last accepted stamp| at most this is a "duplicate"
  reject_zero_latlon: true   # COLA2 marks invalid navigation with latitude = longitude = 0
  gate_probability: 0.99999  # chi-square (3 dof) gate on the N, E, D innovation (d2 > 25.9 rejected)
  reinit_after: 5            # this many consecutive, mutually consistent outliers -> re-initialise
  reinit_consistency: 2.0    # [m] outliers agree if each lies this close to the previous one, dead-reckoned
  reinit_gap: 5.0            # [s] no accepted fix for this long -> the next valid fix re-initialises
  frozen_after: 2.0          # [s] identical content with new stamps for longer -> "frozen stream" (null: off)
  max_position_sigma: 5.0    # [m] estimate reported unhealthy above this horizontal 1-sigma
  sigma_floor:               # measurement sigmas used when NavSts reports no (or a smaller) variance
    north: 0.1               # [m]
    east: 0.1                # [m]
    depth: 0.05              # [m]
    yaw_deg: 0.5             # [deg]
    velocity: 0.02           # [m/s] DVL u, v, w (NavSts carries no velocity variance)
    yaw_rate_deg: 0.5        # [deg/s]
  process_noise:             # constant-velocity model driven by white acceleration noise
    acceleration: 0.1        # [m/s^2/sqrt(Hz)] surge/sway
    vertical_acceleration: 0.05  # [m/s^2/sqrt(Hz)] heave
    yaw_acceleration_deg: 5.0    # [deg/s^2/sqrt(Hz)]
    position: 0.01           # [m/sqrt(s)] random walk on N, E, D (model error)
    yaw_deg: 0.1             # [deg/sqrt(s)] random walk on yaw

clock:                       # navigation stamps against this computer's clock (gnc/clock.py; node: ~clock_offset)
  offset: 0                  # 0: strict, stamps as they are (a stale/future rejection names the measured offset);
                             # auto: stamps corrected by the measured offset; or a fixed correction [s]
  window: 30.0               # [s] measured over the newest this-many seconds of arrivals ...
  bin: 1.0                   # [s] ... as the median of the per-bin minima of arrival - stamp
  tolerance: 0.5             # [s] a measured |offset + minimum link delay| beyond this is reported (auto: corrected)

access:                      # who may drive (gnc/access.py): ROS node names (node: ~joystick_publishers, ~service_callers)
  joystick_publishers: []    # joystick messages only from these (empty: the first publisher seen; others reported)
  service_callers: []        # start/pause/resume/abort only from these (empty: anyone)
  # navigation fused only from these (empty: the first publisher seen); anyone else's is
  # ignored, named in a warning, on /diagnostics and in the monitor (issue 21)
  navigation_publishers: [/girona500/navigator]   # COLA2's navigator node

arbiter:
  abort_level: 2             # supervisor recovery_action >= this (RecoveryAction.ABORT) latches autonomy off
  frame_ids:                 # COLA2 setpoint selector key per source (radio_open_loop > open_loop > safety > other)
    joystick: open_loop      # operator teleoperation, incl. its zero when the joystick is lost
    stop: open_loop          # operator's stop button: zero thrust on the operator's channel
    safety: girona500/base_link   # our own "no autonomous thrust": never outranks the vehicle's own safety
    autonomy: girona500/base_link # ordinary controller output
    idle: girona500/base_link

joystick:                    # sensor_msgs/Joy mapping (defaults for a common gamepad)
  axes: {surge: 1, sway: 0, heave: 4, yaw: 3}
  # Joy axes are +1 for stick up / stick left. Body frame: X forward, Y starboard, Z down,
  # yaw positive clockwise. So: left stick up = forward, left stick right = starboard,
  # right stick up = ascend (-Z), right stick right = turn to starboard.
  signs: {surge: 1.0, sway: -1.0, heave: -1.0, yaw: -1.0}
  deadband: 0.05             # |axis| below this reads 0; above, rescaled so that full deflection = 1
  max_wrench: {surge: 150.0, sway: 80.0, heave: 150.0, yaw: 40.0}  # [N, N, N, N m] at full deflection
  buttons: {take_control: 0, stop: 1}

viz:                         # the operator's view in RViz (config/onshore.rviz; SPEC section 11)
  world_frame: world_ned     # x = North, y = East, z = depth; origin the NavSts origin
  base_frame: girona500/onshore/base_link   # the bridge's estimate: never the vehicle's girona500/base_link
  track_spacing: 0.5         # [m] a track point when the estimate moved this far ...
  track_interval: 10.0       # [s] ... or this long passed
  track_max_points: 2000     # older half thinned out beyond this (the whole track stays visible)
  track_period: 1.0          # [s] the track topic is re-published at most this often
