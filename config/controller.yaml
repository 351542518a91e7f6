# Guidance and control parameters (Villa et al. 2021, Section 3.1-3.2, Table 3).
rate_hz: 10.0                 # control cycle rate [Hz] (COLA2's controller runs at 10 Hz)
mode: pathframe               # default mode of this product; "paper" = the article's scheme

pid:                          # Table 3: separate PIDs on North, East, Down and yaw
  north: {kp: 151.366, ki: 0.0106, kd: 1081.310}
  east:  {kp: 151.366, ki: 0.0106, kd: 1081.310}
  down:  {kp: 151.366, ki: 0.0106, kd: 1081.310}
  yaw:   {kp: 63.425,  ki: 0.0037, kd: 271.85}
los:   {kp: 0.0333, ki: 0.0}      # Table 3, LOS row: chi_r = arctan(-Kp e - Ki int e) (Eq. 15)
