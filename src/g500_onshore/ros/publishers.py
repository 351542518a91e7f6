"""Strangers on the bridge's output topics (issue 21): who else publishes there, from the master.

Every ``period`` wall seconds a daemon thread asks the ROS master (``getSystemState``) for the
publishers of the bridge's output topics (setpoints and body force requests) and sorts them
with :func:`~g500_onshore.gnc.access.output_publishers`: COLA2's own controller, teleoperation
and safety nodes are expected there and said to be so; anyone else is named on
``/diagnostics`` (status ``g500_onshore: output topics``, which ``g500 monitor`` shows) and in a
warning the first time it is seen. The bridge itself and, in simulation, the link emulator
relaying its outputs are not strangers. The master is asked off the control thread: a slow
master never delays a cycle.
"""
from __future__ import annotations

import threading
import time
from typing import Any, Sequence

from ..gnc.access import EXPECTED_COLA2, OutputPublishers, output_publishers, output_status

__all__ = ["OutputWatch", "BODY_FORCE_REQ"]

BODY_FORCE_REQ = "/girona500/controller/body_force_req"


class OutputWatch:
    """The publishers of ``topics`` other than ``own`` (node names), refreshed in the background."""

    def __init__(self, rospy: Any, topics: Sequence[str], own: Sequence[str], period: float = 5.0,
                 expected: Sequence[str] = ()) -> None:
        self.rospy = rospy
        self.topics = tuple(rospy.resolve_name(t) for t in topics if t)
        self.own = tuple(own)
        self.expected = tuple(EXPECTED_COLA2) + tuple(expected)
        self.period = float(period)
        self._lock = threading.Lock()
        self._found: list[OutputPublishers] = []
        self._warned: set[str] = set()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="output_watch", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        import rosgraph

        master = rosgraph.Master(self.rospy.get_name())
        while not self._stop.is_set() and not self.rospy.is_shutdown():
            try:
                pubs = dict(master.getSystemState()[0])
                found = [output_publishers(t, pubs.get(t, []), self.own, self.expected) for t in self.topics]
                with self._lock:
                    self._found = found
                for f in found:
                    for s in f.strangers:
                        if (f.topic, s) not in self._warned:
                            self._warned.add((f.topic, s))
                            self.rospy.logwarn(f"onshore: {s} also publishes on {f.topic} (not one of COLA2's "
                                               f"own nodes): check who drives the vehicle")
            except Exception:  # noqa: BLE001 - a busy or restarting master: ask again later
                pass
            self._stop.wait(self.period)

    def stop(self) -> None:
        self._stop.set()

    def status(self) -> tuple[str, int, str, dict[str, str]]:
        with self._lock:
            return output_status(self._found)
