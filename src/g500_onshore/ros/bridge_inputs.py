"""The onshore bridge's inputs: navigation, joystick and safety messages into the control cycle.

Each callback converts its message (:mod:`.convert`), admits it (:mod:`.admission`: who may
drive, the navigation clock offset), hands it to :class:`~g500_onshore.gnc.cycle.ControlCycle`
under the node's lock, and counts and logs (throttled) what was ignored and why. A callback
never raises into rospy's callback thread.
"""
from __future__ import annotations

import math
import threading
from typing import Any, Callable

from .admission import InputAdmission
from .convert import joy_to_sample, navsts_to_sample, rejection, safely, safety_to_sample

__all__ = ["BridgeInputs", "FOREIGN"]

#: The rejection reason of navigation from a publisher not in ``~navigation_publishers``.
FOREIGN = "foreign publisher"


class BridgeInputs:
    """The subscriptions of the bridge and their rejection counters.

    ``rospy`` is the rospy module (its subscriber, time and log calls); ``lock`` is the node's
    lock around the cycle and the admission state.
    """

    def __init__(self, rospy: Any, cycle: Any, lock: threading.RLock, admission: InputAdmission) -> None:
        self.rospy = rospy
        self.cycle = cycle
        self.lock = lock
        self.admission = admission
        self.nav_rejects: dict[str, int] = {}
        self.joy_rejects = 0
        self.joy_core_seen = 0
        self._last_joy_rx = -math.inf
        self.subs: list[Any] = []
        #: called with a navigation message's age on arrival (now - corrected stamp) when the
        #: cycle accepted it: the link's one-way delay for the body_force guard (gnc/output.py)
        self.on_nav_age: Callable[[float], None] | None = None
        #: each admitted, readable navigation message's NavSts.origin (lat, lon), before fusion
        self.on_nav_origin: Callable[[float, float], None] | None = None
        #: header.stamp [s] of the newest navigation message received and processed from an
        #: allowed publisher, whatever the filter's verdict; published on ``~navigation_received``
        #: (std_msgs/Float64) as each is processed: the simulated vehicle's lockstep waits on it
        #: (ros/lockstep.py, issue 21)
        self.nav_received = -math.inf
        self.pub_received: Any = None

    def subscribe(self, topics: dict) -> None:
        """COLA2 navigation and the joystick (tcp_nodelay), the safety status when its topic is set."""
        from sensor_msgs.msg import Joy

        from ..interfaces import rospy_class

        from std_msgs.msg import Float64

        rospy, t = self.rospy, topics
        self._float64 = Float64
        self.pub_received = rospy.Publisher("~navigation_received", Float64, queue_size=20)
        self.subs = [
            rospy.Subscriber(t["navigation"], rospy_class("NavSts"), self.on_nav, queue_size=20,
                             tcp_nodelay=True),
            rospy.Subscriber(t["joy"], Joy, self.on_joy, queue_size=10, tcp_nodelay=True),
        ]
        if t.get("safety_status"):
            self.subs.append(rospy.Subscriber(t["safety_status"], rospy_class("SafetySupervisorStatus"),
                                              self.on_safety, queue_size=10, tcp_nodelay=True))

    @property
    def joystick_rejected(self) -> int:
        """Joystick messages ignored, here or by the core (for ``/diagnostics``)."""
        return self.joy_rejects + self.joy_core_seen

    def navigation_rejected(self) -> dict[str, int]:
        """``navigation_rejected_<reason>``: navigation messages ignored, per reason (for ``/diagnostics``)."""
        return {f"navigation_rejected_{k}": v for k, v in sorted(self.nav_rejects.items())}

    def admitted(self, admit: Callable[[Any], Any], msg: Any) -> bool:
        """Is the publisher (or caller) of ``msg`` obeyed (``admit``: one of the admission's
        checks)? The first ignored message of a caller is logged."""
        with self.lock:
            verdict = admit(msg)
        if verdict.warning:
            self.rospy.logwarn(f"onshore: {verdict.warning}")
        return verdict.admitted

    def _now(self) -> float:
        return self.rospy.get_time()

    def on_nav(self, msg: Any) -> None:
        try:
            if not self.admitted(self.admission.admit_navigation, msg):
                # a stranger's navigation (issue 21): never fused, counted, named once in a warning
                self.nav_rejects[FOREIGN] = self.nav_rejects.get(FOREIGN, 0) + 1
                return
            now = self._now()
            sample, reason = safely(navsts_to_sample, msg)
            if reason is None:
                with self.lock:
                    if self.on_nav_origin is not None:
                        self.on_nav_origin(sample.origin_latitude, sample.origin_longitude)
                    sample = self.admission.correct(sample, now)
                    verdict = self.cycle.on_navigation(sample, now)
                    if self.on_nav_age is not None and getattr(verdict, "accepted", False):
                        self.on_nav_age(now - sample.stamp)
                if verdict is not None and not getattr(verdict, "accepted", True):
                    reason = self.admission.explain(str(getattr(verdict, "reason", verdict)))
            if reason is not None:
                n = self.nav_rejects[reason] = self.nav_rejects.get(reason, 0) + 1
                self.rospy.logwarn_throttle(5.0, f"onshore: navigation message ignored: {reason} "
                                                 f"({n} so far for this reason)")
            stamp = msg.header.stamp.to_sec()
            if math.isfinite(stamp) and stamp > self.nav_received:
                self.nav_received = stamp
                if self.pub_received is not None:
                    self.pub_received.publish(self._float64(data=stamp))
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"onshore: navigation callback failed: {exc!r}")

    def on_joy(self, msg: Any) -> None:
        try:
            if not self.admitted(self.admission.admit_joystick, msg):
                return
            now = self._now()
            # Two messages received within one tick of the clock (10 ms of simulated time, or a
            # coarse wall clock) would get the same receive time, and the core takes a repeated
            # stamp for a repeated message: keep receive times strictly increasing.
            with self.lock:
                if now > self._last_joy_rx - 1.0:      # (a clock that jumped back: start over)
                    now = max(now, self._last_joy_rx + 1e-6)
                self._last_joy_rx = now
            joy, reason = safely(joy_to_sample, msg, now)
            if reason is None:
                with self.lock:
                    res = self.cycle.on_joystick(joy, now)
                reason = rejection(res)
                if reason is None:
                    self._warn_from_core()
                    return
            if reason is not None:
                self.joy_rejects += 1
                self.rospy.logwarn_throttle(5.0, f"onshore: joystick message ignored: {reason} "
                                                 f"({self.joy_rejects} so far)")
        except Exception as exc:  # noqa: BLE001
            self.rospy.logwarn_throttle(5.0, f"onshore: joystick callback failed: {exc!r}")

    def on_safety(self, msg: Any) -> None:
        try:
            now = self._now()
            s, reason = safely(safety_to_sample, msg, now)
            if reason is None:
                with self.lock:
                    res = self.cycle.on_safety(s, now)
                reason = rejection(res)
            if reason is not None:
                self.rospy.logwarn_throttle(5.0, f"onshore: safety status ignored: {reason}")
        except Exception as exc:  # noqa: BLE001
            self.rospy.logwarn_throttle(5.0, f"onshore: safety callback failed: {exc!r}")

    def _warn_from_core(self) -> None:
        """Log what the core ignored since the last cycle (its arbiter checks joystick messages
        when the cycle runs, so a malformed one is known only then)."""
        arb = getattr(self.cycle, "arbiter", None)
        n = getattr(arb, "malformed_joystick", None)
        if isinstance(n, int) and n > self.joy_core_seen:
            self.joy_core_seen = n
            self.rospy.logwarn_throttle(5.0, f"onshore: {getattr(arb, 'last_warning', 'joystick message ignored')} "
                                             f"({n} ignored so far)")
