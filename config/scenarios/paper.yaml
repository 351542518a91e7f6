# The article's control scenario I (Section 4.2): no environmental disturbance, perfect
# navigation, no link impairment; the article's own control scheme.
name: paper
mode: paper
current: {speed: 0.0, direction_deg: 0.0}
navigation_noise: {position: 0.0, depth: 0.0, yaw_deg: 0.0, velocity: 0.0, yaw_rate_deg: 0.0}
link: {delay: 0.0, jitter: 0.0, loss: 0.0, outages: []}
max_time: 600.0
seed: 1
