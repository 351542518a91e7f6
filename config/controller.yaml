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
  pathframe:                  # the product's default, robust by design (docs/control_design.md)
    cruise_speed: 0.6         # along-track speed on a leg [m/s]
    approach_deceleration: 0.04  # along-track speed limit sqrt(2 a d) near the target [m/s^2]
    los_kp: 0.0333            # LOS gains in this mode (Eq. 15); heading only orients the sensor
    los_ki: 0.0
    # bandwidths [rad/s] of the loops with no delay; gains by pole placement on the model's
    # inertia (K_P = M w^2, K_D = 2 zeta M w, K_I = M w^3 / integral_ratio)
    bandwidth_position: 1.0   # cross-track and station keeping (Table 3 gives sqrt(151/761) = 0.45)
    bandwidth_depth: 0.7
    bandwidth_yaw: 0.8
    bandwidth_speed: 0.8      # along-track speed loop (P + I)
    damping_ratio: 1.4        # position, speed and depth loops: overdamped, for plants heavier than the model
    yaw_damping_ratio: 1.4    # yaw (its own key: the light plants, previous I_z - N_rdot = 41 vs 85, saturate in yaw)
    integral_ratio: 6.0       # integral pole w / 6 below the PD's
    speed_integral_ratio: 4.0
    delay_phase: 1.0          # w = w0 / (1 + w0 T / delay_phase), T the loop delay [rad]
    integral_limit: 120.0     # |K_I * integral| bound of the position/depth/speed integrals [N]
    yaw_integral_limit: 10.0  # [N m]
    along_share: 0.9          # the along-track force takes at most this share of the thrust left after heave, yaw and the cross-track force
    along_floor: 0.3          # ... but never less than this share of the two surge thrusters' force (when heave, yaw and cross alone saturate)
    buoyancy_feedforward: true   # cancel B - W (Eq. 7-8) in heave
    damping_feedforward: true    # the model's D(U_d) U_d along the track (Eq. 9-11)
    disturbance_feedforward: true  # cancel the predictor's online disturbance estimate
    crab_into_disturbance: true    # yaw the surge thrusters into a steady cross force
    max_crab_deg: 50.0
    prediction:               # gnc/prediction.py: the loop delay predicted through the model
      enabled: true           # false: control on the filter's estimate (ablation)
      transit: auto           # downlink transit [s]; auto = the fixes' measured age (symmetric link)
      lag: 0.1                # expected thruster time constant [s]
      step: 0.1               # rollout step [s]
      observer_time_constant: 4.0   # online disturbance estimate [s] (0: none)
      disturbance_limit: [150.0, 150.0, 150.0, 30.0]  # N, E, D [N], yaw [N m]
      max_horizon: 2.0        # longest rollout [s]
