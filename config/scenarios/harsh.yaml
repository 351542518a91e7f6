# A harder harbour day: 0.2 m/s current setting towards 60 deg, navigation noise
# sigma 0.1 m / 0.5 deg, WiFi buoy link delay 150 +/- 50 ms with 5 % loss.
name: harsh
current: {speed: 0.2, direction_deg: 60.0}
navigation_noise: {position: 0.1, depth: 0.02, yaw_deg: 0.5, velocity: 0.01, yaw_rate_deg: 0.1}
link: {delay: 0.150, jitter: 0.050, loss: 0.05, outages: []}
max_time: 600.0
seed: 1
