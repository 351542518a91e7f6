# Issue 11's ROS bar: a plant that is not the model behind a delaying link. Table 2's
# "previous work" coefficients, thrusters lagging 0.2 s (thrust scale 0.9 is set as the sim
# node's private parameter ~plant/thrust_scale in robust_plant.test), 120 ms each way, and a
# 0.2 m/s current across the lanes (the lanes run at 26.57 deg from North).
name: robust_plant
plant: {coefficients: previous, thruster_time_constant: 0.2}
current: {speed: 0.2, direction_deg: 116.57}
navigation_noise: {position: 0.1, depth: 0.02, yaw_deg: 0.5, velocity: 0.01, yaw_rate_deg: 0.1}
link: {delay: 0.120, jitter: 0.02, loss: 0.05, outages: []}
max_time: 600.0
seed: 1
