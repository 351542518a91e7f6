"""Headless closed loop: the simulated Girona500 and the onshore control cycle, no ROS.

The loop runs exactly the pipeline the bridge runs (``gnc/cycle.py``): navigation message ->
filter -> guidance -> control -> allocation -> setpoints, with the WiFi buoy link model in
both directions and the vehicle's side. Time is simulated:

* the plant (``vehicle/plant.py``: the model of Eq. 3-11 with the scenario's ``plant``
  coefficients, thruster lag and thrust scale) steps at ``dt`` = 0.05 s;
* the navigator publishes at 20 Hz (``vehicle/sensors.py``), up the link to shore;
* the bridge runs its cycle at the controller rate (10 Hz), setpoints go down the link;
* the vehicle side (scenario ``vehicle_side``):

  - ``cola2`` (default; SPEC 12, ``vehicle/cola2/``): the bridge's setpoints (with their
    frame_id) go through COLA2's setpoints selector; the vehicle's own controller co-publishes
    into it at 10 Hz framed ``girona500/base_link`` (its zero-velocity hold below 1 m when no
    request, on the vehicle's own navigation: the true state); the teleoperation heartbeat
    "N ok" goes up each second, and the supervisor's status (``SafetySample``) every
    ``safety_status_period`` (1 s, ``config/cola2_girona500.yaml``) to the bridge's cycle
    (``on_safety``), on a link of the scenario's parameters; the loop's bridge side answers
    "N+1 ack" while healthy (a cycle within the last 0.5 s and navigation
    received within the last 1 s); the captain and the safety supervisor (the scenario's
    ``safety_events``) act as on the vehicle;
  - ``passive``: the vehicle applies the newest setpoints younger than 0.3 s
    (``vehicle/cola2/watchdog.py``), whatever their frame.

* the output mode (``output_mode``, COLA2 vehicle side only): ``setpoints`` (default) sends the
  cycle's command as it is, every cycle; ``body_force`` runs the bridge node's output stage
  (``gnc/output.py``: the transit measured from the navigation's age on arrival, silence
  while idle or while the vehicle's safety acts, zeros then silence on our own failsafes)
  and sends the controller's wrench as a ``BodyForceReq`` at ``output.body_force.priority``
  under ``output.body_force.requester``, stamped at send time (one clock in the loop), sent
  again at the plant steps between two cycles (``output.body_force.resend``, at most one
  here: the loop steps at 0.05 s); COLA2's controller merges it (0.3 s expiry on the stamp)
  and allocates it with the vehicle's own matrix. ``bridge_share`` is then the share of the
  vehicle's control cycles whose merged request was the bridge's (``controller_wins``).

  Summary figures of the vehicle side: ``bridge_share`` (share of the mission's time, hence
  of its control cycles, in which the setpoints in force were the bridge's: the last message
  the selector passed was the bridge's), ``selector`` (messages passed / dropped by frame_id), ``controller_wins``
  (cycles won by each requester), ``recovery_actions`` ([t, level, text] raised),
  ``heartbeat`` (sent, answered), ``disable_calls`` (the captain's ``<caller>/disable``).

Indicators (Table 4) are computed on the TRUE position at every navigation instant while
the autonomy tracks a leg (what the sensor actually covered), with the navigation-based
figures beside them (``nav_rmse``, ...).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Sequence

import numpy as np

from ..geodesy import ned_to_latlon
from ..gnc.coverage import mission_waypoints
from ..gnc.cycle import ControlCycle
from ..params import (BridgeSettings, ControllerParams, LinkParams, MissionSpec, ParameterError, ScenarioParams,
                      VehicleParams, load_bridge, load_controller, load_vehicle)
from ..records import SafetySample
from ..vehicle.cola2 import BodyForceRequest, Cola2VehicleSide, heartbeat_answer
from ..vehicle.link import LinkModel
from ..vehicle.model import DEFAULT_DT
from ..vehicle.plant import SimulatedVehicle
from ..records import waypoint_number
from ..trials.indicators import depth_indicators, table4

__all__ = ["SimulationResult", "MissionLoop", "initial_state", "simulate_mission"]

NAV_RATE_HZ = 20.0
#: the frame slot of a body force request on the loop's downlink (setpoints carry their frame_id)
BODY_FORCE_ITEM = object()
_ROLL_PITCH_OFF = (False, False, False, True, True, False)


@dataclass
class SimulationResult:
    """Summary and time series of one headless run."""

    summary: dict[str, Any]
    series: dict[str, np.ndarray] = field(default_factory=dict)


def initial_state(scenario: ScenarioParams, waypoints: list[tuple[float, float, float]]) -> list[float]:
    """The vehicle's state at t = 0: the scenario's ``start``, else at rest on the first
    waypoint facing the first leg (shared by the headless loop and the ROS sim vehicle)."""
    if scenario.start is not None:
        n, e, d, yaw_deg = scenario.start
        return [n, e, d, math.radians(yaw_deg), 0.0, 0.0, 0.0, 0.0]
    (n0, e0, d0), (n1, e1, _) = waypoints[0], waypoints[1]
    return [n0, e0, d0, math.atan2(e1 - e0, n1 - n0), 0.0, 0.0, 0.0, 0.0]


class MissionLoop:
    """The headless closed loop, once (see the module docstring): the bridge's
    :class:`~g500_onshore.gnc.cycle.ControlCycle` on one side of two :class:`LinkModel`
    directions, the :class:`~g500_onshore.vehicle.plant.SimulatedVehicle` on the other.

    ``vehicle`` is the model the controller and the filter believe (``config/``); the plant is
    built from ``scenario.plant`` (coefficients, thruster lag, thrust scale), its coefficients
    replaced by ``plant`` (a VehicleParams) or ``coefficients`` (a file, as ``g500 simulate
    --coefficients``) when given. ``uplink``/``downlink`` override the scenario's link per
    direction. :meth:`run` advances the loop (it may be called again to continue); the
    optional hooks let a test watch or tamper with it, at no cost when absent. ``kernels``:
    fly the plant step, the predictor's rollout and the EKF update on the compiled kernels
    of :mod:`.kernels` (the same figures; ``docs/performance.md``).
    """

    def __init__(self, mission: MissionSpec, scenario: ScenarioParams, *, vehicle: VehicleParams | None = None,
                 plant: VehicleParams | None = None, coefficients: str | None = None,
                 controller: ControllerParams | None = None, bridge: BridgeSettings | None = None,
                 uplink: LinkParams | None = None, downlink: LinkParams | None = None,
                 autostart: bool = True, recorder: Any | None = None, keep_series: bool = False,
                 kernels: bool = False, origin: Sequence[float] | None = None,
                 output_mode: str = "setpoints") -> None:
        vehicle = vehicle or load_vehicle()
        mode = scenario.mode
        controller = controller or load_controller(mode=mode)
        if mode is not None and controller.mode != mode:
            controller = replace(controller, mode=mode)
        bridge = bridge or load_bridge()
        waypoints = mission_waypoints(mission)
        if len(waypoints) < 2:
            raise ParameterError("mission.waypoints", "a simulated mission needs at least 2 waypoints")
        self.mission, self.scenario, self.controller = mission, scenario, controller
        self.waypoints = waypoints
        self.side: Cola2VehicleSide | None = None
        if scenario.vehicle_side == "cola2":
            self.side = Cola2VehicleSide(vehicle, thrusters_enabled=scenario.thrusters_enabled_at_start,
                                         safety_events=scenario.safety_events)
        source = self.side.selector if self.side is not None else None
        # the navigator's NED origin (NavSts.origin, lat/lon of the bag): given, else the simulator's
        where = {} if origin is None else {"origin": (float(origin[0]), float(origin[1]))}
        if plant is not None:
            self.vehicle = SimulatedVehicle(plant, scenario.plant, scenario.current_ned,
                                            noise=scenario.navigation_noise, seed=scenario.seed,
                                            setpoint_source=source, **where)
        else:
            self.vehicle = SimulatedVehicle.from_scenario(scenario, vehicle, coefficients_override=coefficients,
                                                          setpoint_source=source, **where)
        self.uplink = LinkModel(uplink or scenario.link, seed=scenario.seed * 7919 + 1)
        self.downlink = LinkModel(downlink or scenario.link, seed=scenario.seed * 7919 + 2)
        # the heartbeat's own messages ride links of the same parameters (seeded apart)
        self.hb_up = LinkModel(uplink or scenario.link, seed=scenario.seed * 7919 + 3)
        self.hb_down = LinkModel(downlink or scenario.link, seed=scenario.seed * 7919 + 4)
        #: who drives the thrusters (the source of the setpoints in force): "bridge" | "vehicle"
        self._in_charge = ""
        self._charge_t = 0.0
        self.bridge_time = 0.0
        self.vehicle_cycles = 0
        self.hb_answered = 0
        self._last_cycle_t = -math.inf
        self._last_nav_t = -math.inf
        self._next_status = 0.0
        self.cycle = ControlCycle(vehicle=vehicle, controller=controller, mission=mission, settings=bridge,
                                  autostart=autostart)
        self.dt = DEFAULT_DT
        self.nav_every = max(1, round(1.0 / (NAV_RATE_HZ * self.dt)))
        self.ctrl_every = max(1, round(1.0 / (controller.rate_hz * self.dt)))
        if output_mode not in ("setpoints", "body_force"):
            raise ParameterError("output_mode", f"must be setpoints or body_force, got {output_mode!r}")
        if output_mode == "body_force" and self.side is None:
            raise ParameterError("output_mode", "body_force needs the COLA2 vehicle side (vehicle_side: cola2)")
        self.output_mode = output_mode
        self.output: Any = None
        if output_mode == "body_force":
            from ..gnc.output import OutputStage

            self.output = OutputStage(bridge.output, bridge.arbiter.frame_ids, output_mode)
            bf = bridge.output.body_force
            self._bf = (bf.requester, bf.priority, min(bf.resend, self.ctrl_every - 1))
        self._resend: tuple[int, tuple[float, ...]] = (0, ())
        self.x: tuple[float, ...] = tuple(initial_state(scenario, waypoints))
        if not all(math.isfinite(v) for v in self.x):
            raise ParameterError("scenario.start", f"the initial state must be finite, got {list(self.x)}")
        self.k = 0
        self.recorder = recorder
        self.keep_series = keep_series
        # Indicator samples at navigation instants while the autonomy tracks a leg.
        self.e_true: list[float] = []
        self.e_nav: list[float] = []
        self.depth_t: list[float] = []
        self.depth_err: list[float] = []
        self.sat_cycles = 0
        self.cycles = 0
        self.series: dict[str, list] = {k: [] for k in ("t", "north", "east", "depth", "yaw", "e", "psi_d",
                                                        "segment")}
        self.done_at: float | None = None
        self.last: Any = None
        self.wall = 0.0
        self._leg: Any = None
        self._leg_frame: tuple[float, float, float, float, float] | None = None  # (n0, e0, d1, sin, cos)
        self._tracking = False
        if recorder is not None:
            recorder.path(0.0, waypoints)
            recorder.mission(0.0, mission)
        if kernels:
            from .kernels import install     # numba: imported only where the fast path runs

            install(self)

    def run(self, until: float | None = None, *,
            hook: Callable[["MissionLoop", float], None] | None = None,
            tamper: Callable[[Any, float], Any] | None = None,
            on_cycle: Callable[["MissionLoop", float, Any], None] | None = None,
            on_arrival: Callable[[float, float, tuple[float, ...]], None] | None = None,
            on_step: Callable[["MissionLoop", float], None] | None = None,
            stop_when_done: bool = True) -> "MissionLoop":
        """Advance to ``until`` [s] (default: the scenario's ``max_time``) or the mission's end.

        Hooks: ``hook(loop, t)`` before each bridge cycle; ``tamper(sample, t)`` may replace or
        drop (None) each navigation sample as it arrives on shore; ``on_cycle(loop, t, result)``
        after each cycle (its command is then sent down); ``on_arrival(t, sent, setpoints)`` for
        each setpoint message the vehicle takes; ``on_step(loop, t)`` before each plant step.
        """
        dt = self.dt
        until = self.scenario.max_time if until is None else until
        k_end = int(math.floor(until / dt + 1e-9))
        nav_every, ctrl_every = self.nav_every, self.ctrl_every
        veh, rec = self.vehicle, self.recorder
        measure, accept, plant_step = veh.measure, veh.accept, veh.step
        up_send, up_receive = self.uplink.send_unchecked, self.uplink.receive_unchecked
        down_send, down_receive = self.downlink.send_unchecked, self.downlink.receive_unchecked
        down_timed = self.downlink.receive_timed
        on_navigation, cycle_step = self.cycle.on_navigation, self.cycle.step
        e_true, e_nav, depth_t, depth_err = self.e_true, self.e_nav, self.depth_t, self.depth_err
        series, keep = self.series, self.keep_series
        atan2, sin, cos = math.atan2, math.sin, math.cos
        side = self.side
        x, tracking, leg, leg_frame = self.x, self._tracking, self._leg, self._leg_frame
        wall0 = time.perf_counter()
        k = self.k
        while k <= k_end:
            t = k * dt
            k += 1
            # --- vehicle side: navigator publishes, setpoints arrive ------------------------
            if (k - 1) % nav_every == 0:
                meas = measure(t, x)
                up_send(t, meas)
                if rec is not None:
                    rec.ground_truth(t, veh.truth(t, x))
                if tracking:
                    n0, e0, d1, s, c = leg_frame  # type: ignore[misc]
                    e_true.append(-(x[0] - n0) * s + (x[1] - e0) * c)            # Eq. 16, true position
                    e_nav.append(-(meas.north - n0) * s + (meas.east - e0) * c)  # Eq. 16, navigation
                    depth_t.append(t)
                    depth_err.append(x[2] - d1)
                if side is not None:
                    side.navigation_in(t, x)
            if side is None:
                if on_arrival is None:
                    for item in down_receive(t):
                        accept(t, item)
                else:
                    for _arrival, sent, item in down_timed(t):
                        on_arrival(t, sent, item)
                        accept(t, item)
            else:
                for _arrival, sent, (frame, item) in down_timed(t):
                    if frame is BODY_FORCE_ITEM:
                        side.body_force_in(t, self._request(sent, item))
                        continue
                    if on_arrival is not None:
                        on_arrival(t, sent, item)
                    if side.setpoints_in(t, frame, item) is None:
                        self._charge(t, "bridge")
                if (k - 1) % ctrl_every == 0:
                    self._vehicle_tick(t)
            # --- shore side: the bridge's control cycle -------------------------------------
            for sample in up_receive(t):
                if tamper is not None:
                    sample = tamper(sample, t)
                    if sample is None:
                        continue
                verdict = on_navigation(sample, t)
                if self.output is not None and verdict.accepted:
                    self.output.transit.observe(t - sample.stamp)
                self._last_nav_t = t
                if rec is not None:
                    rec.nav(t, sample)
            if (k - 1) % ctrl_every == 0:
                if hook is not None:
                    self.x, self.k = x, k
                    hook(self, t)
                last = self.last = cycle_step(t)
                self.cycles += 1
                self._last_cycle_t = t
                cmd = last.command
                self.sat_cycles += bool(cmd.saturated)
                if on_cycle is not None:
                    self.x, self.k = x, k
                    on_cycle(self, t, last)
                if self.output is None:
                    down_send(t, cmd.setpoints if side is None else (cmd.frame_id, cmd.setpoints))
                else:
                    self._send_output(t, last)
                if rec is not None:
                    rec.setpoints(t, cmd)
                    rec.progress(t, last.progress)
                    rec.float64("cross_track_error", t, last.cross_track)
                    rec.float64("desired_yaw", t, last.psi_d)
                g = last.guidance
                tracking = g is not None and last.progress.source == "autonomy" and g.phase != "done"
                new_leg = (g.start, g.target) if g is not None else None
                if new_leg != leg:
                    leg = new_leg
                    if leg is not None:
                        (n0, e0, _), (n1, e1, d1) = leg
                        chi = atan2(e1 - e0, n1 - n0)
                        leg_frame = (n0, e0, d1, sin(chi), cos(chi))
                if keep:
                    series["t"].append(t)
                    series["north"].append(x[0]); series["east"].append(x[1]); series["depth"].append(x[2])
                    series["yaw"].append(x[3]); series["e"].append(last.cross_track)
                    series["psi_d"].append(last.psi_d); series["segment"].append(g.segment if g else -1)
                if g is not None and g.phase == "done" and self.done_at is None:
                    self.done_at = t
                    if stop_when_done:
                        break
            elif self._resend[0] > 0:       # body_force: the cycle's request again, stamped now
                self._resend = (self._resend[0] - 1, self._resend[1])
                down_send(t, (BODY_FORCE_ITEM, self._resend[1]))
            # --- plant ------------------------------------------------------------------------
            if on_step is not None:
                self.x, self.k = x, k
                on_step(self, t)
            x = plant_step(t, x, dt)
        self.x, self.k = x, k
        self._tracking, self._leg, self._leg_frame = tracking, leg, leg_frame
        self.wall += time.perf_counter() - wall0
        return self

    def _send_output(self, t: float, result: Any) -> None:
        """body_force mode: the output stage's message for this cycle down the link (or none)."""
        out = self.output.select(t, result.command, result.wrench, self.cycle.arbiter.vehicle_safety)
        if out.kind == "body_force":
            self.downlink.send_unchecked(t, (BODY_FORCE_ITEM, out.wrench))
            self._resend = (self._bf[2], out.wrench)
        else:
            self._resend = (0, ())
            if out.kind == "setpoints":           # the operator's joystick, a fallback
                self.downlink.send_unchecked(t, (out.frame_id, out.setpoints))

    def _request(self, sent: float, wrench: tuple[float, ...]) -> BodyForceRequest:
        """The ``BodyForceReq`` of a wrench [X, Y, Z, N] sent at ``sent`` (its stamp)."""
        requester, priority, _ = self._bf
        return BodyForceRequest(sent, requester, priority, (wrench[0], wrench[1], wrench[2], 0.0, 0.0, wrench[3]),
                                _ROLL_PITCH_OFF)

    def _charge(self, t: float, who: str) -> None:
        """The selector passed ``who``'s message at ``t``: time in charge accrues per source."""
        if who != self._in_charge:
            if self._in_charge == "bridge":
                self.bridge_time += t - self._charge_t
            self._in_charge, self._charge_t = who, t

    def bridge_share(self, t: float) -> float:
        """Share of the time up to ``t`` in which the thrusters followed the bridge's setpoints
        (the selector passed the bridge's message last; zeros by the 1 s timeout aside)."""
        b = self.bridge_time + (t - self._charge_t if self._in_charge == "bridge" else 0.0)
        return b / t if t > 0.0 else 0.0

    def _vehicle_tick(self, t: float) -> None:
        """The COLA2 vehicle side's 10 Hz cycle, its heartbeat both ways, and who is in charge."""
        side = self.side
        self.vehicle_cycles += 1
        tick = side.tick(t)
        if tick.emergency_passed or tick.controller_passed:
            self._charge(t, "vehicle")
        if tick.heartbeat is not None:
            self.hb_up.send_unchecked(t, tick.heartbeat)
        if t + 1e-9 >= self._next_status:
            self._next_status = t + side.params.safety_status_period
            self.hb_up.send_unchecked(t, SafetySample(t, 0, side.supervisor.level, side.supervisor.text))
        # the bridge side: the supervisor's status to its cycle; the heartbeat answered while
        # healthy (its cycle ticking, navigation fresh)
        for item in self.hb_up.receive_unchecked(t):
            if isinstance(item, SafetySample):
                self.cycle.on_safety(item, t)
            elif t - self._last_cycle_t <= 0.5 and t - self._last_nav_t <= 1.0:
                answer = heartbeat_answer(item)
                if answer is not None:
                    self.hb_down.send_unchecked(t, answer)
        for text in self.hb_down.receive_unchecked(t):
            self.hb_answered += side.heartbeat_in(t, text)

    def summary(self) -> dict[str, Any]:
        """The run's figures (Table 4 on the true and the navigation cross-track error, depth,
        saturation share, link and filter counters, speed)."""
        last = self.last
        sim_time = self.done_at if self.done_at is not None else (self.k - 1) * self.dt
        s: dict[str, Any] = {
            "scenario": self.scenario.name,
            "mode": self.controller.mode,
            "completed": self.done_at is not None,
            # why the run ended: the mission done, or the time limit (max_time) reached first
            "stop_reason": "completed" if self.done_at is not None else "time_limit",
            "max_time": self.scenario.max_time,
            "mission_time": sim_time,
            "waypoints": len(self.waypoints),
            # numbered 1..n as the operator counts (README "Waypoint numbering"): the target
            "final_waypoint": waypoint_number(last.guidance.active_waypoint if last and last.guidance else 0,
                                              len(self.waypoints)),
        }
        # where it ended, also in latitude/longitude about the navigator's origin (geodesy.py)
        lat, lon = ned_to_latlon(self.x[0], self.x[1], self.vehicle.sensor.origin)
        s["origin"] = list(self.vehicle.sensor.origin)
        s["final_position"] = {"north": self.x[0], "east": self.x[1], "depth": self.x[2],
                               "latitude": float(lat), "longitude": float(lon)}
        s.update(table4(np.asarray(self.e_true)))
        s.update({f"nav_{k}": v for k, v in table4(np.asarray(self.e_nav)).items()})
        s.update(depth_indicators(np.asarray(self.depth_t), np.asarray(self.depth_err)))
        s["saturation_share"] = self.sat_cycles / self.cycles if self.cycles else 0.0
        s["link"] = {"uplink": self.uplink.stats(), "downlink": self.downlink.stats()}
        s["filter"] = self.cycle.filter_health()
        s["vehicle_side"] = self.scenario.vehicle_side
        if self.side is not None:
            side = self.side
            s["output_mode"] = self.output_mode if self.output is None else self.output.describe()
            if self.output is None:
                s["bridge_share"] = self.bridge_share(sim_time)
            else:       # the merged request was the bridge's, per vehicle control cycle
                s["bridge_share"] = side.controller.wins.get(self._bf[0], 0) / max(1, self.vehicle_cycles)
                s["body_force"] = {"received": side.controller.merger.received,
                                   "expired_on_arrival": side.controller.merger.expired_on_arrival,
                                   "transit_p90": self.output.transit.p90}
            s["selector"] = {"passed": dict(side.selector.passed), "dropped": dict(side.selector.dropped),
                             "refused": side.selector.refused}
            s["controller_wins"] = dict(side.controller.wins)
            s["recovery_actions"] = [list(a) for a in side.supervisor.raised]
            s["heartbeat"] = {"sent": side.heartbeat.sent, "answered": self.hb_answered,
                              "age": side.heartbeat.age((self.k - 1) * self.dt)}
            s["disable_calls"] = list(side.disable_calls)
            s["captain"] = side.captain.state.name
        s["wall_time"] = self.wall
        s["real_time_factor"] = sim_time / self.wall if self.wall > 0 else math.inf
        return s


def simulate_mission(
    mission: MissionSpec,
    scenario: ScenarioParams,
    *,
    vehicle: VehicleParams | None = None,
    plant: VehicleParams | None = None,
    coefficients: str | None = None,
    controller: ControllerParams | None = None,
    bridge: BridgeSettings | None = None,
    recorder: Any | None = None,
    keep_series: bool = False,
    kernels: bool = False,
    origin: Sequence[float] | None = None,
    output_mode: str = "setpoints",
) -> SimulationResult:
    """Fly ``mission`` in ``scenario``; return the summary (and series if asked).

    ``vehicle`` is the model the controller believes (its feed-forward), the plant is
    ``scenario.plant`` (its coefficients replaced by ``plant``'s or by the ``coefficients``
    file when given). ``recorder`` (a :class:`trials.bagio.BagWriter`) receives what a
    ``rosbag record`` on shore would: navigation as received, setpoints as sent, mission
    progress, and the true state on the ground-truth topic. ``kernels``, ``output_mode``: see
    :class:`MissionLoop`. ``origin`` (lat, lon) [deg]: the simulated navigator's NED origin
    (default the simulator's, ``vehicle.sensors.DEFAULT_ORIGIN``).
    """
    loop = MissionLoop(mission, scenario, vehicle=vehicle, plant=plant, coefficients=coefficients,
                       controller=controller, bridge=bridge, recorder=recorder, keep_series=keep_series,
                       kernels=kernels, origin=origin, output_mode=output_mode)
    loop.run()
    series = {k: np.asarray(v) for k, v in loop.series.items()} if keep_series else {}
    return SimulationResult(loop.summary(), series)
