"""``g500 monitor``: the live one-screen summary of a running bridge, from the ROS graph.

A thin rospy shell around :class:`g500_onshore.trials.monitor.LiveMonitor`: it subscribes the
bridge's ``mission_progress``, odometry and ``/diagnostics`` (strangers on its topics), the navigation the bridge receives and the
setpoints it sends (topic names from ``config/topics.yaml``, overridable), and once per
``period`` of wall time prints the summary — as one screen (redrawn in place on a terminal)
or, with ``json_lines``, one JSON object per line. Times are the graph's ROS time (simulated
under ``/use_sim_time``).
"""
from __future__ import annotations

import json
import sys
import time
from typing import IO, Any

from ..records import json_safe
from ..trials.monitor import LiveMonitor, render

__all__ = ["run_monitor", "MasterUnreachable"]


class MasterUnreachable(RuntimeError):
    """No ROS master at ``$ROS_MASTER_URI``."""


def run_monitor(*, json_lines: bool = False, period: float = 1.0, count: int | None = None,
                navigation_topic: str | None = None, setpoints_topic: str | None = None,
                window: float = 10.0, out: IO[str] = sys.stdout) -> int:
    """Run until Ctrl-C (or ``count`` refreshes); returns the number of refreshes printed."""
    import os

    import rosgraph
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry
    from std_msgs.msg import String

    from ..interfaces import rospy_class
    from ..vehicle.cola2.constants import CONTROLLER_FRAME
    from ..params import load_topics
    from .convert import to_sec

    if not rosgraph.is_master_online():
        raise MasterUnreachable(f"no ROS master at {os.environ.get('ROS_MASTER_URI', '(ROS_MASTER_URI unset)')}")
    topics = load_topics()
    mon = LiveMonitor(window=window)
    rospy.init_node("g500_monitor", anonymous=True, disable_signals=True)

    def safe(fn: Any) -> Any:
        def cb(msg: Any) -> None:
            try:
                fn(msg)
            except Exception:  # noqa: BLE001 - a malformed message must not end the monitor
                pass
        return cb

    subs = [
        rospy.Subscriber(topics.mission_progress, String,
                         safe(lambda m: mon.on_progress(rospy.get_time(), json.loads(m.data))), queue_size=50),
        rospy.Subscriber(navigation_topic or topics.navigation, rospy_class("NavSts"),
                         safe(lambda m: mon.on_navigation(rospy.get_time(), to_sec(m.header.stamp))), queue_size=50),
        # the bridge's setpoints: not the vehicle's own COLA2 controller, which co-publishes on
        # that topic framed girona500/base_link (SPEC 12)
        rospy.Subscriber(setpoints_topic or topics.thruster_setpoints, rospy_class("Setpoints"),
                         safe(lambda m: m.header.frame_id == CONTROLLER_FRAME or mon.on_setpoints(rospy.get_time())),
                         queue_size=50),
        rospy.Subscriber("/diagnostics", DiagnosticArray,
                         safe(lambda m: mon.on_diagnostics([(st.name, {kv.key: kv.value for kv in st.values})
                                                            for st in m.status])), queue_size=10),
        rospy.Subscriber(topics.odometry, Odometry,
                         safe(lambda m: mon.on_estimate(rospy.get_time(), m.pose.pose.position.z)), queue_size=10),
    ]
    tty = hasattr(out, "isatty") and out.isatty() and not json_lines
    printed = 0
    try:
        while not rospy.is_shutdown() and (count is None or printed < count):
            time.sleep(period)
            s = mon.summary(rospy.get_time())
            if json_lines:
                out.write(json.dumps(json_safe(s.as_dict()), allow_nan=False) + "\n")
            else:
                out.write(("\033[H\033[J" if tty else "") + render(s) + "\n" + ("" if tty else "\n"))
            out.flush()
            printed += 1
    finally:
        for s_ in subs:
            s_.unregister()
        rospy.signal_shutdown("monitor done")
    return printed
