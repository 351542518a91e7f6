"""COLA2's numbers that the vehicle side's rules share (SPEC sections 3 and 12).

Priorities are ``cola2_msgs/GoalDescriptor``'s, recovery levels ``cola2_msgs/RecoveryAction``'s,
captain states ``cola2_msgs/CaptainStatus``'s (SPEC 3), written out once here so the ROS-free
core needs no message classes.
"""
from __future__ import annotations

from enum import IntEnum

__all__ = ["Priority", "RecoveryLevel", "CaptainState", "N_THRUSTERS", "CONTROLLER_FRAME",
           "SAFETY_FRAME", "SELECTOR_WINDOW", "SELECTOR_TIMEOUT", "REQUEST_TIMEOUT", "CONTROLLER_RATE_HZ",
           "NAVIGATION_TIMEOUT", "HOLD_DEPTH", "HEARTBEAT_PERIOD", "HEARTBEAT_TIMEOUT",
           "MISSING_TELEOPERATION"]


class Priority(IntEnum):
    """``GoalDescriptor`` priorities (SPEC 3)."""

    TELEOPERATION_LOW = 0
    SAFETY_LOW = 5
    NORMAL = 10
    SAFETY = 30
    TELEOPERATION = 40
    SAFETY_HIGH = 50
    TELEOPERATION_HIGH = 60


class RecoveryLevel(IntEnum):
    """``RecoveryAction`` levels (SPEC 3)."""

    NONE = 0
    INFORMATIVE = 1
    ABORT = 2
    ABORT_AND_SURFACE = 3
    EMERGENCY_SURFACE = 4
    DROP_WEIGHT = 5


class CaptainState(IntEnum):
    """``CaptainStatus`` states (SPEC 3)."""

    IDLE = 0
    GOTO = 1
    MISSION = 2
    KEEPPOSITION = 3
    SAFETYKEEPPOSITION = 4
    EXTERNALMISSION = 5
    SECTION = 6


N_THRUSTERS = 5
#: frame_id of COLA2's own controller output (SPEC 12): below "safety" in the selector's ranks
CONTROLLER_FRAME = "girona500/base_link"
#: frame_id of the vehicle's emergency surface setpoints (SPEC 12)
SAFETY_FRAME = "safety"
#: [s] a message is dropped when one of a higher rank arrived within this (SPEC 12)
SELECTOR_WINDOW = 1.0
#: [s] with nothing accepted for this long the thrusters get zeros (SPEC 12)
SELECTOR_TIMEOUT = 1.0
#: [s] the controller drops a request this long after its header.stamp (SPEC 3, 12)
REQUEST_TIMEOUT = 0.3
CONTROLLER_RATE_HZ = 10.0
#: [s] the controller outputs zeros when its navigation is older than this (SPEC 12)
NAVIGATION_TIMEOUT = 1.0
#: [m] with no request at all, below this depth the controller holds zero velocity (SPEC 12)
HOLD_DEPTH = 1.0
#: [s] the teleoperation heartbeat period and its no-answer rule (SPEC 12)
HEARTBEAT_PERIOD = 1.0
HEARTBEAT_TIMEOUT = 60.0
MISSING_TELEOPERATION = "Missing teleoperation link"
