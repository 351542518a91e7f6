# The vehicle's own software on the simulated Girona500: what COLA2 (24.x) runs on board
# (SPEC 12; vehicle/cola2/). COLA2's timing facts (selector 1 s, request expiry 0.3 s,
# controller 10 Hz, heartbeat 1 s / 60 s) are fixed by COLA2 and live in
# vehicle/cola2/constants.py; this file holds the vehicle's configuration choices.
#
# The vehicle's controller allocates with ITS OWN thrust matrix: a named configuration of
# config/vehicle.yaml (thrusters.configurations), independent of the one the bridge uses, and
# the thruster polynomial tables of vehicle.yaml (COLA2's Girona500 tables).
thrust_matrix: cola2
# COLA2's Girona500 configuration starts with its thrusters disabled; the simulators
# (headless loop, sim_vehicle_node ~thrusters_enabled_at_start) start them enabled unless
# told otherwise.
thrusters_enabled_at_start: false
# [s] period of safety_supervisor/status and captain/captain_status (COLA2 ~1 Hz and ~2 Hz)
safety_status_period: 1.0
captain_status_period: 0.5
