"""The COLA2 vehicle side, wired once: what the headless loop and ``sim_vehicle_node`` share.

:class:`Cola2VehicleSide` holds the rules of SPEC 12 (``selector``, ``controller``,
``switch``, ``heartbeat``, ``captain``, ``supervisor``) and runs them in COLA2's order at
each 10 Hz :meth:`~Cola2VehicleSide.tick`:

    safety schedule + heartbeat rule -> recovery actions -> captain (abort, disable calls,
    keep position on the surface) -> emergency surface setpoints framed "safety" -> the
    controller (requests merged, or the zero-velocity hold; zeros when disabled or its
    navigation is stale) -> its setpoints framed girona500/base_link -> the selector

The controller's output enters the selector here (as COLA2's own message does on the topic);
a ROS shell that publishes it must not feed its own message back a second time
(:meth:`Cola2VehicleSide.is_own`). Everything else that arrives (the bridge's setpoints, body
force requests, heartbeat answers) is passed in with its arrival time. No ROS, no clock.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

from ...params import ParameterError, VehicleParams, load_cola2_side
from ...params.vehicle import Cola2SideParams
from ..thrusters import shared_thruster_model
from .captain import Captain
from .constants import (CONTROLLER_FRAME, CONTROLLER_RATE_HZ, MISSING_TELEOPERATION, N_THRUSTERS, CaptainState,
                        RecoveryLevel)
from .controller import BodyForceRequest, Cola2Controller, ControllerOutput, ThrusterSwitch
from .heartbeat import TeleoperationHeartbeat
from .safety import SafetySupervisor
from .selector import SetpointsSelector

__all__ = ["Cola2VehicleSide", "Tick", "vehicle_thrusters"]


def vehicle_thrusters(vehicle: VehicleParams, side: Cola2SideParams):
    """The :class:`ThrusterModel` of the VEHICLE's own allocation: ``vehicle``'s tables with
    the configuration ``side.thrust_matrix`` (COLA2's, whatever the bridge uses)."""
    th = vehicle.thrusters.with_configuration(side.thrust_matrix, "cola2.thrust_matrix")
    return shared_thruster_model(th)


@dataclass
class Tick:
    """What one :meth:`Cola2VehicleSide.tick` produced for the shell to publish or call:
    ``controller`` (its setpoints, framed girona500/base_link), ``emergency`` ((frame,
    setpoints) of the emergency surface, or None), ``heartbeat`` ("N ok" due, or None),
    ``actions`` newly raised [(t, level, text)], ``disable_calls`` (``<caller>/disable``)."""

    controller: ControllerOutput
    emergency: tuple[str, tuple[float, ...]] | None = None
    heartbeat: str | None = None
    actions: list[tuple[float, int, str]] = field(default_factory=list)
    disable_calls: list[str] = field(default_factory=list)
    #: whether the selector passed the controller's / the emergency surface's message
    controller_passed: bool = False
    emergency_passed: bool = False


class Cola2VehicleSide:
    """The vehicle's software (module docstring). ``vehicle``: ``config/``'s vehicle facts
    (tables and named matrices); ``params``: ``config/cola2_girona500.yaml``;
    ``thrusters_enabled``: at start (None: the file's value); ``safety_events``: a schedule
    ``[(t, level, text)]`` for tests; ``t0``: the time of switching on."""

    def __init__(self, vehicle: VehicleParams, params: Cola2SideParams | None = None, *,
                 thrusters_enabled: bool | None = None, safety_events: Sequence = (), t0: float = 0.0,
                 n: int = N_THRUSTERS) -> None:
        self.params = params or load_cola2_side()
        self.thrusters = vehicle_thrusters(vehicle, self.params)
        self.selector = SetpointsSelector(n)
        self.controller = Cola2Controller(self.thrusters)
        enabled = self.params.thrusters_enabled_at_start if thrusters_enabled is None else thrusters_enabled
        self.switch = ThrusterSwitch(enabled)
        self.heartbeat = TeleoperationHeartbeat(t0)
        self.captain = Captain()
        try:
            self.supervisor = SafetySupervisor(safety_events, n)
        except ValueError as exc:
            raise ParameterError("safety_events", str(exc)) from None
        self.period = 1.0 / CONTROLLER_RATE_HZ
        self._nav: tuple[float, ...] | None = None
        self.disable_calls: list[str] = []

    # ------------------------------------------------------------------ inputs
    def setpoints_in(self, t: float, frame_id: str, values: Sequence[float]) -> str | None:
        """A ``Setpoints`` message arriving at ``t`` (selector; None: passed to the thrusters)."""
        return self.selector.accept(t, frame_id, values)

    def body_force_in(self, t: float, request: BodyForceRequest) -> None:
        self.controller.request(request, t)

    def heartbeat_in(self, t: float, text: str) -> bool:
        """An answer on ``input_to_teleoperation/ack`` (True: valid, the rule refreshed). A valid
        answer clears a "Missing teleoperation link" in force (its cause is gone); the captain
        keeps position on the surface until a mission is enabled again."""
        ok = self.heartbeat.answer(t, text)
        if ok and self.supervisor.text == MISSING_TELEOPERATION:
            self.supervisor.raise_action(t, RecoveryLevel.NONE, "")
        return ok

    def navigation_in(self, t: float, x: Sequence[float]) -> None:
        """The vehicle's own navigation (north, east, depth, yaw, u, v, w, r) at ``t``."""
        self._nav = tuple(x)
        self.controller.navigation(t, x[2], (x[4], x[5], x[6], x[7]))

    # ------------------------------------------------------------------ services (Trigger)
    def enable_thrusters(self) -> tuple[bool, str]:
        return self.switch.enable()

    def disable_thrusters(self) -> tuple[bool, str]:
        return self.switch.disable()

    def enable_external_mission(self, caller: str) -> tuple[bool, str]:
        if self.supervisor.level >= RecoveryLevel.ABORT:
            return False, f"recovery action in force: {self.supervisor.text}"
        return self.captain.enable_external_mission(caller)

    def disable_external_mission(self, caller: str) -> tuple[bool, str]:
        return self.captain.disable_external_mission(caller)

    # ------------------------------------------------------------------ the 10 Hz cycle
    def tick(self, t: float) -> Tick:
        """One cycle at ``t`` (module docstring); its controller output is already in the selector."""
        sup = self.supervisor
        actions = sup.step(t)
        beat = self.heartbeat.beat(t)
        if self.heartbeat.fired(t, self.captain.idle) and sup.raise_action(
                t, RecoveryLevel.ABORT_AND_SURFACE, MISSING_TELEOPERATION):
            actions.append((t, int(RecoveryLevel.ABORT_AND_SURFACE), MISSING_TELEOPERATION))
        calls: list[str] = []
        for _t, level, text in actions:
            if level >= RecoveryLevel.ABORT:
                calls += self.captain.abort(text, surface=level == RecoveryLevel.ABORT_AND_SURFACE,
                                            navigation=self._nav)
        self.disable_calls += calls
        emergency = sup.emergency_setpoints()
        e_passed = emergency is not None and self.selector.accept(t, *emergency) is None
        out = self.controller.step(t, self.switch.enabled, self.captain.requests(t, self._nav))
        c_passed = self.selector.accept(t, out.frame_id, out.setpoints) is None
        return Tick(out, emergency, beat, actions, calls, c_passed, e_passed)

    # ------------------------------------------------------------------ outputs
    def setpoints(self, t: float) -> tuple[float, ...]:
        """What the thrusters get at ``t`` (the selector's output)."""
        return self.selector.current(t)

    @staticmethod
    def is_own(frame_id: str) -> bool:
        """Whether a message on the setpoints topic is this vehicle's controller's own output."""
        return frame_id == CONTROLLER_FRAME

    def status(self, t: float) -> dict:
        """The vehicle's state in plain data (recovery action, captain, heartbeat, thrusters)."""
        return {
            "recovery_level": self.supervisor.level, "recovery_text": self.supervisor.text,
            "captain_state": CaptainState(self.captain.state).name, "captain_message": self.captain.message,
            "external_caller": self.captain.external_caller or "",
            "heartbeat_age": self.heartbeat.age(t) if math.isfinite(self.heartbeat.age(t)) else None,
            "thrusters_enabled": self.switch.enabled,
        }
