# ROS topic names (Girona500 defaults, SPEC section 3). Every node takes these as private
# parameters, so each can be overridden in a launch file or remapped.
navigation: /girona500/navigator/navigation             # cola2_msgs/NavSts (in, up to 20 Hz)
thruster_setpoints: /girona500/controller/thruster_setpoints  # cola2_msgs/Setpoints (out, 5 values)
joy: /girona500/joy                                     # sensor_msgs/Joy (in)
safety_status: /girona500/safety_supervisor/status      # cola2_msgs/SafetySupervisorStatus (in)
ground_truth: /girona500/sim/ground_truth               # cola2_msgs/NavSts (simulator's true state)
mission_progress: /girona500/onshore/mission_progress   # std_msgs/String, one JSON object a cycle
cross_track_error: /girona500/onshore/cross_track_error # std_msgs/Float64 [m], Eq. 16
desired_yaw: /girona500/onshore/desired_yaw             # std_msgs/Float64 [rad], Eq. 13
path: /girona500/onshore/path                           # nav_msgs/Path (latched waypoints)
mission: /girona500/onshore/mission                     # std_msgs/String (latched): the mission, as JSON
odometry: /girona500/onshore/odometry                   # nav_msgs/Odometry: the bridge's filter estimate (world_ned)
markers: /girona500/onshore/markers                     # visualization_msgs/MarkerArray (latched): the mission scene
track: /girona500/onshore/track                         # nav_msgs/Path: the estimated track flown, decimated
tf: /tf                                                 # tf2_msgs/TFMessage: world_ned -> girona500/onshore/base_link
navigator_odometry: /girona500/navigator/odometry      # nav_msgs/Odometry of COLA2's own navigator (vehicle side; shown in RViz)
# COLA2 vehicle side (SPEC 12): what the vehicle's own software publishes and takes
body_force_req: /girona500/controller/body_force_req    # cola2_msgs/BodyForceReq (in to the vehicle's controller)
merged_body_force_req: /girona500/controller/merged_body_force_req  # cola2_msgs/BodyForceReq: the controller's merged request each cycle (requester: who won)
teleoperation_ack: /girona500/teleoperation/ack         # std_msgs/String "N ok" each second (vehicle -> shore)
teleoperation_answer: /girona500/input_to_teleoperation/ack  # std_msgs/String "N+1 ack" (shore -> vehicle)
captain_status: /girona500/captain/captain_status       # cola2_msgs/CaptainStatus (~2 Hz)
# COLA2 services (std_srvs/Trigger) on the vehicle
enable_thrusters: /girona500/controller/enable_thrusters
disable_thrusters: /girona500/controller/disable_thrusters
enable_external_mission: /girona500/captain/enable_external_mission
disable_external_mission: /girona500/captain/disable_external_mission
