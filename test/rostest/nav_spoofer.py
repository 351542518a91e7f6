#!/usr/bin/env python3
"""A stranger publishing navigation (issue 21: a replayed bag, a misconfigured laptop on the buoy
network): plausible ``NavSts`` on the navigation topic, the simulated vehicle's true position
moved ``~offset`` (5 m) north, with fresh stamps (this node's ROS time), at 20 Hz (wall time
while the clock stands, then simulated time),
from ``~start`` seconds of simulated time on (0: at once, before the vehicle's clock starts and
before the bridge sees any other publisher). The bridge must never fuse it and must name it."""
from __future__ import annotations

import time

import rospy

from g500_onshore.interfaces import rospy_class


def main() -> None:
    rospy.init_node("nav_spoofer")
    start = float(rospy.get_param("~start", 0.0))
    offset = float(rospy.get_param("~offset", 5.0))
    NavSts = rospy_class("NavSts")
    last = {"msg": None}
    rospy.Subscriber("/girona500/sim/ground_truth", NavSts, lambda m: last.update(msg=m), queue_size=5)
    pub = rospy.Publisher(rospy.get_param("~topic", "/girona500/navigator/navigation"), NavSts, queue_size=20,
                          tcp_nodelay=True)
    sent = 0
    while not rospy.is_shutdown():
        if rospy.get_time() > 0.0:
            rospy.sleep(0.05)                  # 20 Hz of simulated time, as the navigator
        else:
            time.sleep(0.05)                   # wall time: it publishes even while the clock stands
        if rospy.get_time() < start:
            continue
        m = last["msg"]
        if m is None:                          # nothing seen yet: a plausible fix near the start
            m = NavSts()
            m.global_position.latitude, m.global_position.longitude = 41.98, 3.21
            m.origin.latitude, m.origin.longitude = 41.98, 3.21
            m.position.depth = 0.5
        m.position.north += offset
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = "girona500/base_link"
        pub.publish(m)
        sent += 1
        m.position.north -= offset
        if sent % 200 == 0:
            rospy.loginfo(f"nav_spoofer: {sent} fixes sent")


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass
