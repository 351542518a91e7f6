# Guidance and control parameters (Villa et al. 2021, Section 3.1-3.2, Table 3).
rate_hz: 10.0                 # control cycle rate [Hz] (COLA2's controller runs at 10 Hz)
mode: pathframe               # default mode of this product; "paper" = the article's scheme

pid:                          # Table 3: separate PIDs on North, East, Down and yaw
  north: {kp: 151.366, ki: 0.0106, kd: 1081.310}
  east:  {kp: 151.366, ki: 0.0106, kd: 1081.310}
  down:  {kp: 151.366, ki: 0.0106, kd: 1081.310}
  yaw:   {kp: 63.425,  ki: 0.0037, kd: 271.85}
los:   {kp: 0.0333, ki: 0.0}      # Table 3, LOS row: chi_r = arctan(-Kp e - Ki int e) (Eq. 15)

# Mode-specific settings (ControllerParams.pathframe: every key required). The Table 3 PIDs above are used by both.
modes:
  paper: {}                   # the article's scheme exactly as printed: no feed-forward
  pathframe:
    cruise_speed: 0.6         # along-track speed on a leg [m/s]
    approach_deceleration: 0.04  # along-track speed limit sqrt(2 a d) near the target [m/s^2]
    speed_kp: 400.0           # along-track speed loop [N per m/s]
    speed_ki: 40.0            # [N per m]
    cross_track_ki: 8.0       # integral on the cross-track error, rejects current [N/(m s)]
    integral_limit: 60.0      # |Ki * integral| bound of the current-rejecting integrals [N]
    buoyancy_feedforward: true   # cancel B - W (Eq. 7-8) in heave
    depth_ki: 4.0             # depth integral [N/(m s)] for what the feed-forward misses
    los_kp: 0.0333            # LOS gains in this mode (Eq. 15); heading only orients the sensor
    los_ki: 0.0
