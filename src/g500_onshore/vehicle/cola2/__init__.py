"""What a COLA2 vehicle does with what arrives (SPEC 12): pure classes, time passed in.

===================  ===============================================================
:mod:`.constants`    priorities, recovery levels, captain states, COLA2's timings
:mod:`.selector`     :class:`SetpointsSelector` (ranks by frame_id, 1 s window, zeros)
:mod:`.controller`   :class:`RequestMerger`, :class:`ThrusterSwitch`,
                     :class:`ZeroVelocityHold`, :class:`Cola2Controller`
:mod:`.heartbeat`    :class:`TeleoperationHeartbeat` ("N ok" / "N+1 ack", 60 s rule)
:mod:`.captain`      :class:`Captain` (external mission, disable call, surface hold)
:mod:`.safety`       :class:`SafetySupervisor` (recovery actions, emergency surface)
:mod:`.side`         :class:`Cola2VehicleSide`, all of them wired in COLA2's order
:mod:`.watchdog`     :class:`SetpointWatchdog`, the passive vehicle's 0.3 s rule
===================  ===============================================================

The headless loop (``sim/loop.py``) and ``sim_vehicle_node`` share them.
"""
from __future__ import annotations

from .captain import KEEP_POSITION_REQUESTER, Captain
from .constants import (CONTROLLER_FRAME, HEARTBEAT_PERIOD, HEARTBEAT_TIMEOUT, MISSING_TELEOPERATION, N_THRUSTERS,
                        REQUEST_TIMEOUT, SAFETY_FRAME, SELECTOR_TIMEOUT, SELECTOR_WINDOW, CaptainState, Priority,
                        RecoveryLevel)
from .controller import (HOLD_REQUESTER, BodyForceRequest, Cola2Controller, ControllerOutput, Merge, RequestMerger,
                         ThrusterSwitch, ZeroVelocityHold)
from .heartbeat import TeleoperationHeartbeat, heartbeat_answer
from .safety import SafetySupervisor, parse_safety_events
from .selector import SetpointsSelector, frame_rank
from .side import Cola2VehicleSide, Tick, vehicle_thrusters
from .watchdog import SETPOINT_TIMEOUT, SetpointWatchdog

__all__ = [
    "BodyForceRequest", "Captain", "CaptainState", "Cola2Controller", "Cola2VehicleSide", "ControllerOutput",
    "CONTROLLER_FRAME", "HEARTBEAT_PERIOD", "HEARTBEAT_TIMEOUT", "HOLD_REQUESTER", "KEEP_POSITION_REQUESTER",
    "Merge", "MISSING_TELEOPERATION", "N_THRUSTERS", "Priority", "RecoveryLevel", "REQUEST_TIMEOUT",
    "RequestMerger", "SAFETY_FRAME", "SafetySupervisor", "SELECTOR_TIMEOUT", "SELECTOR_WINDOW",
    "SETPOINT_TIMEOUT", "SetpointWatchdog", "SetpointsSelector", "TeleoperationHeartbeat", "ThrusterSwitch",
    "Tick", "ZeroVelocityHold", "frame_rank", "heartbeat_answer", "parse_safety_events", "vehicle_thrusters",
]
