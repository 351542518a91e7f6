# A short mission for the network-namespace test (test/test_netns.py): one 15 m leg at 1 m
# depth, flown in real time across a veth link between two network namespaces.
waypoints:
  - [0.0, 0.0, 1.0]
  - [15.0, 0.0, 1.0]
acceptance_radius: 1.0
yaw_tolerance_deg: 5.0
