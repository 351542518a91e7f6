# Onshore bridge parameters (SPEC section 6): navigation filter, priority arbiter, joystick
# mapping and timeouts. Loaded by g500_onshore.params.load_bridge(); every key may be
# overridden with a dotted name (e.g. "timeouts.joystick") from a launch file.
# Topic names live in topics.yaml. These values are the only defaults: code has none.

timeouts:
  navigation: 1.0        # [s] newest accepted fix older than this -> no autonomous thrust (COLA2: 1 s)
  joystick: 0.5          # [s] joystick holding control sends nothing valid for this long -> zero thrust
  safety_status: 9.5     # [s] a supervisor status seen, then none for this long while navigation arrives ->
                         # the vehicle's safety is not fresh: autonomy stops publishing and latches (null:
                         # never; a whole link outage is navigation's: stale, then navigation_latch). COLA2 sends it at 1 Hz,
                         # so this is nine statuses lost in a row. 4.5 s (four in a row) held on the harsh link
                         # (5 % loss) but ended 2 of 3 seeds' missions of the robustness grid at 30 % loss (1728 of
                         # 5184 runs latched, every one by this rule); at 9.5 s, 0.3^9 = 2e-5 per second. The price:
                         # a vehicle whose safety acts while its status is lost is followed up to 9.5 s later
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
    # stop / safety / idle: the frames of the core's command (the headless loop sends them);
    # the bridge node's output stage (gnc/output.py) sends its stop and safety zeros at the
    # autonomy frame for output.zero_hold s, then nothing, and nothing when idle
    stop: open_loop          # operator's stop button: zero thrust on the operator's channel
    safety: girona500/base_link   # our own "no autonomous thrust": never outranks the vehicle's own safety
    # autonomy contains "safety": it outranks COLA2's controller (girona500/base_link), so the
    # two never alternate, and has the rank of the vehicle's own "safety" emergency surface,
    # which it therefore never outranks (and yields to: README "Output modes")
    autonomy: girona500/onshore/safety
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

output:                      # what the bridge sends the vehicle (gnc/output.py; node: ~output_mode)
  mode: body_force           # body_force: the controller's body wrench as a BodyForceReq (COLA2 allocates:
                             # the default for a COLA2 24 vehicle, README "Output modes");
                             # setpoints: our allocation, cola2_msgs/Setpoints (the article's mode)
  fallback: setpoints        # body_force refused (the link too slow): setpoints, or none (refuse autonomy)
  zero_hold: 2.0             # [s] our own safety zeros / operator stop: sent this long, then silence
  body_force:
    requester: /onshore_bridge   # goal.requester (COLA2 keeps the newest request per requester)
    priority: 10             # goal.priority: PRIORITY_NORMAL (below the vehicle's SAFETY = 30)
    max_transit: 0.27        # [s] COLA2 drops a request 0.3 s after its stamp: a measured one-way
                             # delay (90th percentile of navigation ages) above this refuses body_force
                             # (the harsh link, 150 +/- 50 ms, measures 0.22-0.26 s through ROS)
    transit_window: 100      # navigation ages the percentile is taken over
    min_samples: 20          # the first this-many are not counted (the graph connecting), then this many needed
    resend: 3                # the cycle's request sent again this many times between two cycles (evenly,
                             # each stamped at its own send time): at 10 Hz alone, the harsh link's jitter and
                             # loss let 11 % of COLA2's cycles find our request expired; the merged request
                             # was ours in 95.2-95.5 % of them with 2 resends, 96.2-97.1 % with 3 (rostest
                             # cola2_body_force_mission, the vehicle's merged_body_force_req, 19 Dec)

cola2:                       # the vehicle's own software (SPEC section 12)
  station: true              # answer the teleoperation heartbeat "N ok" with "N+1 ack" (while healthy)
  external_mission: false    # run as the captain's external mission (silences the 60 s heartbeat rule)
  enable_thrusters: false    # call controller/enable_thrusters when autonomy starts (sim launches: true)
  loop_timeout: 0.5          # [s] no control cycle for this long -> not healthy: no heartbeat answer
  captain_busy: [GOTO, MISSION, KEEPPOSITION, SECTION]   # captain states that refuse our start
  # a mission in latitude/longitude (a COLA2 mission file) is flown in NED about the navigator's
  # NavSts.origin (gnc/origin.py): one converted about another origin farther than this [m] from
  # the navigator's is refused (start and resume; a running one pauses), and a file that states
  # no origin is read about the navigator's own, waited for at most origin_wait [s] at start
  origin_tolerance: 1.0
  origin_wait: 30.0

thruster_check:              # pre-dive check (gnc/thruster_check.py; node: ~thruster_check service)
  required: true             # autonomy refused until the check passes (or this is false: operator override)
  pulse: 2.0                 # [s] each axis' pulse
  rest: 3.0                  # [s] zero wrench before each pulse and after the last
  magnitude: {surge: 40.0, sway: 40.0, heave: 150.0, yaw: 8.0}      # [N, N, N, N m]; heave down, above the buoyancy
  threshold: {surge: 0.05, sway: 0.05, heave: 0.05, yaw_deg: 2.0}  # [m/s, deg/s] least response
