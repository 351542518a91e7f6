#!/usr/bin/env python3
"""A second joystick node on the operator's topic (another laptop on the buoy network): from
``~start`` seconds of simulated time on it holds take-control down with the stick forward,
at 10 Hz. The bridge must ignore it and report it."""
from __future__ import annotations

import rospy
from sensor_msgs.msg import Joy


def main() -> None:
    rospy.init_node("joy_intruder")
    start = float(rospy.get_param("~start", 30.0))
    pub = rospy.Publisher("/girona500/joy", Joy, queue_size=10, tcp_nodelay=True)
    while not rospy.is_shutdown() and rospy.get_time() < start:
        rospy.sleep(0.1)
    while not rospy.is_shutdown():
        msg = Joy(axes=[0.0, 1.0] + [0.0] * 6, buttons=[1] + [0] * 11)
        msg.header.stamp = rospy.Time.now()
        pub.publish(msg)
        rospy.sleep(0.1)


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass
