"""Publishers that write in the publishing thread (rospy's synchronous mode), for the simulation.

A ``rospy.Publisher`` made with a ``queue_size`` hands every message to one writer thread per
subscriber (``QueuedConnection``): a lock, a notify and a ``time.sleep(0)`` per message and
subscriber, to wake that thread. For the simulated vehicle's ``/clock``, which every node of a
graph receives at each clock step, and its navigation, that handover was most of its system
time (cProfile of ``sim_vehicle_node`` in the harsh mission rostest: 43 000 handovers, 7.4 of
its 15.8 s of wall time in that ``sleep(0)``). Made with ``queue_size=None``, rospy writes to
each subscriber's socket in the caller's thread instead (TCP on loopback: the kernel's socket
buffer holds minutes of these small messages).

Only the simulation's own high-rate, local topics use it (the simulated vehicle's outputs,
the link emulator's bookkeeping for the lockstep); the bridge keeps queued publishers: across
the WiFi buoy a slow or stalled link must never block its control thread.
"""
from __future__ import annotations

import warnings
from typing import Any

__all__ = ["synchronous_publisher"]


def synchronous_publisher(rospy: Any, topic: str, data_class: type, **kwargs: Any) -> Any:
    """``rospy.Publisher(topic, data_class, queue_size=None, **kwargs)`` without rospy's
    warning about the missing queue size (synchronous publishing is meant here)."""
    if "queue_size" in kwargs:
        raise TypeError("synchronous_publisher has no queue (queue_size=None)")
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*explicit keyword argument 'queue_size'", category=SyntaxWarning)
        return rospy.Publisher(topic, data_class, queue_size=None, **kwargs)
