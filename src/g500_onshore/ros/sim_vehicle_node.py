"""Simulated Girona500 behind the COLA2 topics (a thin rospy shell around ``vehicle/``).

Subscribes ``cola2_msgs/Setpoints`` (5 values, thruster order of SPEC section 3), steps
:class:`~g500_onshore.vehicle.plant.SimulatedVehicle` (the headless loop's plant: thruster
curves, thrust scale and lag, the model with the plant's coefficients) in fixed steps, and publishes
``cola2_msgs/NavSts`` through :class:`~g500_onshore.vehicle.sensors.NavigationSensor` at
``~nav_rate`` (20 Hz) and the true state on ``~topics/ground_truth``.

The vehicle side (``~vehicle_side``, default: the scenario's ``vehicle_side``, ``cola2``):

* ``cola2``: COLA2's vehicle software, :class:`~g500_onshore.vehicle.cola2.Cola2VehicleSide`
  (SPEC 12), the headless loop's classes. Topics and services (``config/topics.yaml``,
  relative to ``/girona500``):

  - subscribes ``controller/thruster_setpoints`` (``cola2_msgs/Setpoints``) -> the setpoints
    selector (ranks by frame_id, 1 s window, zeros 1 s after the last accepted; 5 values,
    clipped); this node's own messages on that topic are recognised by the connection
    header's callerid and not fed twice (its controller's output enters the selector
    directly, as on COLA2), nor counted by the lockstep; ``controller/body_force_req``
    (``cola2_msgs/BodyForceReq``) -> COLA2's controller (newest per requester, 0.3 s after
    ``header.stamp`` in this node's clock, priority merge); ``input_to_teleoperation/ack``
    (``std_msgs/String`` "N+1 ack");
  - publishes its controller's setpoints on ``controller/thruster_setpoints`` at 10 Hz of
    simulated time framed ``girona500/base_link`` (zeros while the thrusters are disabled,
    the zero-velocity hold below 1 m with no request) and what it merged on
    ``controller/merged_body_force_req`` (``goal.requester``: whose request won,
    ``controller/zero_velocity_hold`` for the hold, "" for zeros), the emergency surface framed
    ``safety`` while EMERGENCY_SURFACE is in force, ``teleoperation/ack`` "N ok" each second,
    ``safety_supervisor/status`` (``cola2_msgs/SafetySupervisorStatus``) every
    ``safety_status_period`` (1 s, ``config/cola2_girona500.yaml``) and
    ``captain/captain_status`` (``cola2_msgs/CaptainStatus``) every 0.5 s;
  - services (``std_srvs/Trigger``): ``controller/enable_thrusters``,
    ``controller/disable_thrusters``, ``captain/enable_external_mission``,
    ``captain/disable_external_mission`` (the caller's node name from the request's
    connection header); when the captain ends an external mission itself (ABORT and above)
    it calls ``<caller>/disable`` (Trigger, in a thread, 2 s timeout, logged);
  - ``~thrusters_enabled_at_start`` (default true for the simulation; COLA2's Girona500
    starts disabled), ``~safety_events`` (``[{t, level, text}]``: recovery actions raised at
    those simulated times, for tests; default the scenario's), ``~heartbeat_rule`` (true: the
    60 s no-answer rule raises ABORT_AND_SURFACE; false switches only that rule off).
* ``passive``: the product's earlier vehicle (:class:`~g500_onshore.vehicle.cola2.SetpointWatchdog`):
  a setpoint message is applied for at most ``~setpoint_timeout`` (0.3 s) after it arrived,
  whatever its frame. Messages with the wrong number of values, a non-finite value or a value
  outside [-1, 1] are ignored (throttled warning) and do not replace the previous one.

Time. With ``~publish_clock`` (default: the value of ``/use_sim_time``) this node is the
graph's clock: it publishes ``/clock`` every ``~clock_step`` of simulated time, advancing
``~time_factor`` times faster than the wall clock (10: ten simulated seconds per wall
second), and stamps everything with its own simulated time. Every other node of the graph
then runs its timers on that ``/clock`` (``/use_sim_time`` true). Without it the model follows
the ROS time of the graph (wall time, or another clock).

Lockstep (``~lockstep``, set by ``launch_xml/sim.launch``; default false). As PX4's SITL
lockstep and Gazebo, the clock never runs ahead of the graph: after each model step the node
holds ``/clock`` (see :class:`~g500_onshore.ros.lockstep.LockstepGate`) while

* it stands on a control tick (a multiple of ``1 / controller.rate_hz`` of ``config/controller.yaml``,
  or ``~lockstep_period``) that the bridge has not answered yet: no setpoint stamped for that
  cycle has reached the vehicle, and the link emulator has not reported receiving one;
* a setpoint the link emulator reported in flight is due (its arrival time, after the link's
  delay and jitter, is not later than the clock) and has not reached the vehicle yet.

* navigation is due ashore and the link emulator has not delivered it yet, or a fix this node
  published half a control period ago has not reached the emulator yet (issue 21: the
  emulator's ``~nav_ledger_topic`` and ``~delivered_topic``; only while an emulator reports);
* a fix due ashore two control periods ago is newer than the newest navigation the bridge
  says it received (``~bridge_received_topic``, the bridge's ``/onshore/navigation_received``;
  only while it says so).

Body force requests (``~lockstep_request_topic``, ``/girona500/controller/body_force_req``:
COLA2's request output mode) reaching the vehicle are counted like setpoints; a cycle in which
the bridge sent a request (whose stamp is its send time in the vehicle's clock, not the cycle's)
or nothing at all (idle, paused, silent while the vehicle's safety acts: issue 20) is answered
by its progress record on ``topics.mission_progress`` (``"sent"``: ``body_force`` or ``nothing``).

The link emulator reports every setpoint it receives on ``~ledger_topic``
(``std_msgs/Float64MultiArray`` ``[stamp, arrival]``, arrival NaN when the link model lost it):
a lost setpoint answers its cycle and is not waited for, so loss and outages never stall the
clock. Every wait is bounded by ``~lockstep_guard`` (2.0 wall seconds): when it expires the
node logs why it waited and advances to the next control tick, where it waits again, so a
stopped or restarted bridge does not freeze the simulation while simulated time barely moves
without it (until the very first answer the guard is 0.25 s: a bridge that first saw the clock
past its first tick answers the next one). At start the clock stays at ``~start_time`` until
a bridge is up (the master lists a publisher of ``topics.mission_progress``), at most
``~lockstep_start_timeout`` (30 wall seconds). A hold publishes ``/clock`` at the time held,
and again every 0.1 wall seconds while it lasts: ``~clock_step`` may then be coarser than
``dt`` (fewer clock messages for every node to process, while setpoints still take effect at
the ``dt`` step they are due), and the repeats wake a ``rospy.sleep`` that missed a
notification. Where the machine cannot keep up, simulated time therefore slows down instead
of running ahead; ``~time_factor`` is the fastest it may run. Every 30 wall seconds the log says how fast
simulated time actually ran and how often the guard expired.

Parameters (private): ``scenario`` (paper/harsh/file: current and navigation noise),
``current``/``navigation_noise`` (override the scenario's), ``seed``, ``vehicle``,
``coefficients`` (Table 2 file of the plant; overrides ``plant/coefficients``), ``plant``
(``plant/coefficients``: current | previous | file, ``plant/thruster_time_constant`` [s],
``plant/thrust_scale``; over the scenario's ``plant``, see ``vehicle/plant.py``),
``initial_state`` ([N, E, D, psi] or all 8
states; default: the scenario's ``start``, else the first waypoint of ``mission_file`` facing
the first leg, as the headless simulator), ``dt`` (0.01 s), ``nav_rate`` (20 Hz), ``setpoint_timeout`` (0.3 s),
``publish_clock``, ``time_factor`` (1.0), ``clock_step`` (= dt), ``start_delay`` (wall
seconds at t = start_time before time starts moving, so that the graph can connect),
``start_time`` (0.0), ``origin`` ([lat, lon] of the NED origin), ``topics``, ``lockstep``
(false), ``lockstep_period`` (the bridge's control period), ``lockstep_guard`` (2.0 s wall),
``lockstep_start_timeout`` (30 s wall), ``ledger_topic``, ``vehicle_side`` (cola2 | passive),
``thrusters_enabled_at_start`` (true), ``safety_events``, ``heartbeat_rule`` (true).
"""
from __future__ import annotations

import json
import math
import sys
import threading
import time
from typing import Any

from .. import params as P
from ..params.scenario import VEHICLE_SIDES
from ..vehicle.cola2 import SETPOINT_TIMEOUT, BodyForceRequest, Cola2VehicleSide
from ..vehicle.plant import SimulatedVehicle, plant_vehicle
from ..vehicle.sensors import DEFAULT_ORIGIN
from . import params as RP
from .convert import ConversionError, safely, sample_to_navsts, setpoints_to_values, to_sec, to_stamp
from .link_emulator_node import DELIVERED_TOPIC, LEDGER_TOPIC, NAV_LEDGER_TOPIC, header_stamp
from .lockstep import BRIDGE_RECEIVED_TOPIC, LockstepGate, progress_answer
from .pubsub import synchronous_publisher

__all__ = ["SimVehicleNode", "main"]

NODE_NAME = "sim_vehicle"
MISSING_EVENTS = object()
APPLIED_TOPIC = "/girona500/sim/thrusters_applied"
FIRST_GUARD = 0.25      # wall seconds the clock waits for the bridge's very first answer
NUDGE_EVERY = 0.1       # wall seconds between two /clock messages of the same time while holding


class SimVehicleNode:
    """The node: parameters, the model, the publishers, the stepping loop."""

    def __init__(self) -> None:
        import rospy
        from rosgraph_msgs.msg import Clock

        from ..interfaces import rospy_class

        self.rospy = rospy
        get = rospy.get_param
        self.scenario = RP.load_scenario_params(get)
        self.vehicle = RP.load_vehicle_params(get)
        self.topics = RP.topic_names(get, ["navigation", "thruster_setpoints", "ground_truth", "mission_progress",
                                           "safety_status", "body_force_req", "merged_body_force_req",
                                           "teleoperation_ack",
                                           "teleoperation_answer", "captain_status", "enable_thrusters",
                                           "disable_thrusters", "enable_external_mission",
                                           "disable_external_mission"])
        self.vehicle_side = RP.get_str(get, "vehicle_side", self.scenario.vehicle_side)
        if self.vehicle_side not in VEHICLE_SIDES:
            raise P.ParameterError("vehicle_side", f"must be one of {', '.join(VEHICLE_SIDES)}, "
                                                   f"got {self.vehicle_side!r}")
        self.dt = RP.get_number(get, "dt", 0.01, positive=True, hi=0.1)
        nav_rate = RP.get_number(get, "nav_rate", 20.0, positive=True)
        self.nav_every = self._ratio("nav_rate", 1.0 / nav_rate, self.dt)
        self.setpoint_timeout = RP.get_number(get, "setpoint_timeout", SETPOINT_TIMEOUT, positive=True)
        use_sim_time = bool(get("/use_sim_time", False))
        self.publish_clock = RP.get_bool(get, "publish_clock", use_sim_time)
        self.time_factor = RP.get_number(get, "time_factor", 1.0, positive=True, hi=1000.0)
        clock_step = RP.get_number(get, "clock_step", self.dt, positive=True)
        self.clock_every = self._ratio("clock_step", clock_step, self.dt)
        self.start_delay = RP.get_number(get, "start_delay", 1.0, nonneg=True)
        self.start_time = RP.get_number(get, "start_time", 0.0, nonneg=True)
        origin = RP.finite_vector("origin", get("~origin", list(DEFAULT_ORIGIN)), 2)
        seabed = RP.get_number(get, "seabed_depth", 20.0, positive=True)
        self.x: tuple[float, ...] = self._initial_state(get, origin)
        if self.publish_clock and not use_sim_time:
            rospy.logwarn("sim_vehicle: publish_clock is set but /use_sim_time is false: the other nodes "
                          "will not follow this node's clock")

        self.side: Cola2VehicleSide | None = None
        if self.vehicle_side == "cola2":
            # the vehicle's software knows config/'s vehicle (its tables, its own matrix), not the plant
            events = get("~safety_events", MISSING_EVENTS)
            self.side = Cola2VehicleSide(
                self.vehicle, thrusters_enabled=RP.get_bool(get, "thrusters_enabled_at_start",
                                                            self.scenario.thrusters_enabled_at_start),
                safety_events=self.scenario.safety_events if events is MISSING_EVENTS else
                self._events(events), t0=self.start_time)
            self.heartbeat_rule = RP.get_bool(get, "heartbeat_rule", True)
            if not self.heartbeat_rule:
                self.side.heartbeat.timeout = math.inf
            self.tick_every = self._ratio("controller period", self.side.period, self.dt)
            self.safety_every = self._ratio("safety_status_period", self.side.params.safety_status_period, self.dt)
            self.captain_every = self._ratio("captain_status_period", self.side.params.captain_status_period,
                                             self.dt)
        if get("~coefficients", "") in ("", None):
            # no ~coefficients: the plant's coefficients are the scenario's plant.coefficients
            self.vehicle = plant_vehicle(self.vehicle, self.scenario.plant)
        try:
            # the simulated vehicle side, the same class as the headless loop's (vehicle/plant.py)
            self.plant = SimulatedVehicle(self.vehicle, self.scenario.plant, self.scenario.current_ned,
                                          noise=self.scenario.navigation_noise, seed=self.scenario.seed,
                                          setpoint_timeout=self.setpoint_timeout, origin=origin,
                                          seabed_depth=seabed,
                                          setpoint_source=self.side.selector if self.side is not None else None)
        except P.ParameterError as exc:
            raise P.ParameterError("origin" if "origin" in exc.name else exc.name,
                                   str(exc).split(": ", 1)[-1]) from None
        self.model = self.plant.model
        self.sensor = self.plant.sensor
        self.n_thrusters = self.plant.n_thrusters

        self._lock = threading.Lock()
        self._step = 0
        self._t = self.start_time
        self._clock_t = -math.inf       # the newest /clock published
        self.watchdog = self.plant.watchdog
        self.received = 0
        self.rejected = 0
        self.lockstep = self.publish_clock and RP.get_bool(get, "lockstep", False)
        if RP.get_bool(get, "lockstep", False) and not self.publish_clock:
            rospy.logwarn("sim_vehicle: lockstep needs publish_clock (this node owning /clock); ignored")
        period = RP.get_number(get, "lockstep_period", 1.0 / P.load_controller().rate_hz, positive=True)
        self.lockstep_guard = RP.get_number(get, "lockstep_guard", 2.0, positive=True)
        self.lockstep_start_timeout = RP.get_number(get, "lockstep_start_timeout", 30.0, nonneg=True)
        self._cond = threading.Condition()
        self.gate = LockstepGate(period, self.dt, self.start_time) if self.lockstep else None

        NavSts = rospy_class("NavSts")
        Setpoints = rospy_class("Setpoints")
        self._clock_msg = Clock
        # written in this thread (ros/pubsub.py): every node receives /clock at each clock step
        self.pub_nav = synchronous_publisher(rospy, self.topics["navigation"], NavSts, tcp_nodelay=True)
        self.pub_truth = synchronous_publisher(rospy, self.topics["ground_truth"], NavSts)
        self.pub_clock = synchronous_publisher(rospy, "/clock", Clock) if self.publish_clock else None
        # what the thrusters apply (issue 21: the crash test watches the vehicle stop following a
        # dead bridge): [t, s1..s5] at the navigation rate, on ~applied_topic
        from std_msgs.msg import Float64MultiArray

        self._applied_msg = Float64MultiArray
        self.pub_applied = synchronous_publisher(rospy, RP.get_str(get, "applied_topic", APPLIED_TOPIC),
                                                 Float64MultiArray)
        self.sub = rospy.Subscriber(self.topics["thruster_setpoints"], Setpoints, self._on_setpoints,
                                    queue_size=20, tcp_nodelay=True)
        self._me = rospy.get_name()
        if self.side is not None:
            self._setup_cola2(Setpoints)
        pl = self.scenario.plant
        rospy.loginfo("sim_vehicle: plant coefficients %s, thruster time constant %.3g s, thrust scale %.3g",
                      self.vehicle.coefficients, pl.thruster_time_constant, pl.thrust_scale)
        self.sub_ledger = None
        if self.lockstep:
            from std_msgs.msg import Float64MultiArray

            self.sub_ledger = rospy.Subscriber(RP.get_str(get, "ledger_topic", LEDGER_TOPIC), Float64MultiArray,
                                               self._on_ledger, queue_size=100, tcp_nodelay=True)
            self._lockstep_subscribers(get)
        rospy.loginfo(
            "sim_vehicle: scenario %s (current %.2f m/s towards %.0f deg, noise %s), dt %.3f s, NavSts at "
            "%.1f Hz on %s, %s", self.scenario.name, self.scenario.current_speed,
            self.scenario.current_direction_deg, self.scenario.navigation_noise, self.dt, nav_rate,
            self.topics["navigation"],
            (f"publishing /clock at up to x{self.time_factor:g}"
             + (f", in lockstep with the bridge's {period:g} s cycle" if self.lockstep else ""))
            if self.publish_clock else "following ROS time")

    @staticmethod
    def _events(value: Any) -> tuple:
        from ..vehicle.cola2 import parse_safety_events

        try:
            return parse_safety_events(value, "safety_events")
        except ValueError as exc:
            raise P.ParameterError("safety_events", str(exc)) from None

    def _setup_cola2(self, Setpoints: type) -> None:
        """The COLA2 vehicle side's topics and services (module docstring)."""
        rospy = self.rospy
        from std_msgs.msg import String
        from std_srvs.srv import Trigger, TriggerResponse

        from ..interfaces import rospy_class

        self._String, self._Setpoints = String, Setpoints
        self._Trigger, self._TriggerResponse = Trigger, TriggerResponse
        self._SafetyStatus = rospy_class("SafetySupervisorStatus")
        self._CaptainStatus = rospy_class("CaptainStatus")
        t = self.topics
        # the controller's output goes on the same topic the bridge writes (SPEC 12)
        self.pub_sp = rospy.Publisher(t["thruster_setpoints"], Setpoints, queue_size=20, tcp_nodelay=True)
        self.pub_ack = rospy.Publisher(t["teleoperation_ack"], String, queue_size=10)
        # what the controller merged each cycle, its winner as goal.requester (COLA2 publishes
        # controller/merged_body_force_req too): who was in charge, seen from the vehicle
        self._BodyForceReq = rospy_class("BodyForceReq")
        self.pub_merged = rospy.Publisher(t["merged_body_force_req"], self._BodyForceReq, queue_size=20)
        self.pub_safety = (rospy.Publisher(t["safety_status"], self._SafetyStatus, queue_size=10)
                           if t["safety_status"] else None)
        self.pub_captain = rospy.Publisher(t["captain_status"], self._CaptainStatus, queue_size=10)
        self.sub_bfr = rospy.Subscriber(t["body_force_req"], rospy_class("BodyForceReq"), self._on_body_force,
                                        queue_size=20, tcp_nodelay=True)
        self.sub_answer = rospy.Subscriber(t["teleoperation_answer"], String, self._on_answer, queue_size=10)
        side = self.side
        self.services = [
            rospy.Service(t["enable_thrusters"], Trigger, self._trigger(lambda caller: side.enable_thrusters())),
            rospy.Service(t["disable_thrusters"], Trigger, self._trigger(lambda caller: side.disable_thrusters())),
            rospy.Service(t["enable_external_mission"], Trigger, self._trigger(side.enable_external_mission)),
            rospy.Service(t["disable_external_mission"], Trigger, self._trigger(side.disable_external_mission)),
        ]
        rospy.loginfo("sim_vehicle: COLA2 vehicle side: selector, controller at 10 Hz on %s (framed "
                      "girona500/base_link), heartbeat on %s%s, thrusters %s", t["thruster_setpoints"],
                      t["teleoperation_ack"], "" if self.heartbeat_rule else " (60 s rule off)",
                      "enabled" if side.switch.enabled else "disabled (call enable_thrusters)")

    def _trigger(self, fn):
        def handle(req: Any) -> Any:
            caller = ""
            try:
                caller = req._connection_header.get("callerid", "")
            except AttributeError:
                pass
            with self._lock:
                ok, message = fn(caller)
            self.rospy.loginfo("sim_vehicle: %s from %s: %s", "granted" if ok else "refused", caller or "?", message)
            return self._TriggerResponse(success=bool(ok), message=str(message))
        return handle

    def _on_body_force(self, msg: Any) -> None:
        try:
            w, d = msg.wrench, msg.disable_axis
            req = BodyForceRequest(to_sec(msg.header.stamp), str(msg.goal.requester), int(msg.goal.priority),
                                   (w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z),
                                   (bool(d.x), bool(d.y), bool(d.z), bool(d.roll), bool(d.pitch), bool(d.yaw)))
            now = self.now()
            with self._lock:
                self.side.body_force_in(now, req)
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: body force request ignored: {exc!r}")

    def _on_answer(self, msg: Any) -> None:
        try:
            now = self.now()
            with self._lock:
                ok = self.side.heartbeat_in(now, str(msg.data))
            if not ok:
                self.rospy.logwarn_throttle(10.0, f"sim_vehicle: teleoperation answer {msg.data!r} ignored "
                                                  f"(expected 'N+1 ack' for a sent 'N ok')")
        except Exception as exc:  # noqa: BLE001
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: teleoperation answer callback failed: {exc!r}")

    def _call_disable(self, service: str) -> None:
        """The captain ended ``<caller>``'s external mission: call ``<caller>/disable`` (SPEC 12)."""
        rospy = self.rospy

        def call() -> None:
            try:
                rospy.wait_for_service(service, timeout=2.0)
                res = rospy.ServiceProxy(service, self._Trigger)()
                rospy.loginfo("sim_vehicle: captain called %s: %s %s", service, res.success, res.message)
            except Exception as exc:  # noqa: BLE001 - the caller gone: say so, go on
                rospy.logwarn("sim_vehicle: captain could not call %s: %s", service, exc)

        threading.Thread(target=call, name="captain-disable", daemon=True).start()

    def _cola2_tick(self, t: float, k: int, x: tuple[float, ...]) -> None:
        """The vehicle side's share of one model step at ``t`` (step ``k``): its 10 Hz cycle
        and what it publishes."""
        side = self.side
        with self._lock:
            if k % self.nav_every == 0:
                side.navigation_in(t, x)
            tick = side.tick(t) if k % self.tick_every == 0 else None
            status = (side.supervisor.level, side.supervisor.text) if k % self.safety_every == 0 else None
            captain = (int(side.captain.state), side.captain.message) if k % self.captain_every == 0 else None
        stamp = to_stamp(t)
        if tick is not None:
            if tick.emergency is not None:
                self._publish_setpoints(stamp, *tick.emergency)
            self._publish_setpoints(stamp, tick.controller.frame_id, tick.controller.setpoints)
            self._publish_merged(stamp, tick.controller)
            if tick.heartbeat is not None:
                self.pub_ack.publish(self._String(data=tick.heartbeat))
            for at, level, text in tick.actions:
                self.rospy.logwarn("sim_vehicle: recovery action %d (%s) at t = %.1f s", level, text, at)
            for service in tick.disable_calls:
                self._call_disable(service)
        if status is not None and self.pub_safety is not None:
            msg = self._SafetyStatus()
            msg.header.stamp = stamp
            msg.status_code = 0
            msg.recovery_action.header.stamp = stamp
            msg.recovery_action.error_level, msg.recovery_action.error_string = status
            self.pub_safety.publish(msg)
        if captain is not None:
            msg = self._CaptainStatus()
            msg.header.stamp = stamp
            msg.state, msg.message = captain
            self.pub_captain.publish(msg)

    def _publish_merged(self, stamp: Any, out: Any) -> None:
        """The controller's merged request of this cycle: its wrench (X, Y, Z, N) and, as
        ``goal.requester``, the requester whose request won (``controller/zero_velocity_hold``
        for the controller's own hold, "" while it outputs zeros)."""
        msg = self._BodyForceReq()
        msg.header.stamp = stamp
        msg.header.frame_id = out.frame_id
        msg.goal.requester = out.winner
        x, y, z, n = out.wrench
        msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = x, y, z
        msg.wrench.torque.z = n
        self.pub_merged.publish(msg)

    def _publish_setpoints(self, stamp: Any, frame_id: str, values: tuple[float, ...]) -> None:
        msg = self._Setpoints()
        msg.header.stamp = stamp
        msg.header.frame_id = frame_id
        msg.setpoints = list(values)
        self.pub_sp.publish(msg)

    @staticmethod
    def _ratio(name: str, period: float, dt: float) -> int:
        k = period / dt
        n = int(round(k))
        if n < 1 or abs(k - n) > 1e-6 * max(1.0, k):
            raise P.ParameterError(name, f"its period {period:g} s must be a whole multiple of dt = {dt:g} s")
        return n

    # ------------------------------------------------------------------ time
    def now(self) -> float:
        """Current simulated time (this node's own clock, or the graph's ROS time)."""
        if self.publish_clock:
            with self._lock:
                return self._t
        return self.rospy.get_time()

    # ------------------------------------------------------------------ input
    def _on_setpoints(self, msg: Any) -> None:
        try:
            arrival = self.now()
            if self.side is not None and getattr(msg, "_connection_header", {}).get("callerid") == self._me:
                return          # this node's own controller output: already in the selector
            if self.gate is not None:
                try:
                    stamp = to_sec(msg.header.stamp)
                except (AttributeError, ConversionError):
                    stamp = math.nan
                with self._cond:
                    self.gate.arrived(stamp, arrival)
                    self._cond.notify_all()
            values, reason = safely(setpoints_to_values, msg, None, limit=None)
            if reason is None:
                with self._lock:
                    if self.side is not None:         # COLA2's selector (vehicle/cola2/selector.py)
                        reason = self.side.setpoints_in(arrival, str(msg.header.frame_id), values)
                        if reason is not None and reason.startswith("dropped"):
                            return                    # outranked: the selector's rule, not a fault
                    else:                             # the passive vehicle (vehicle/cola2/watchdog.py)
                        reason = self.watchdog.accept(arrival, values)
            if reason is not None:
                self.rejected += 1
                self.rospy.logwarn_throttle(5.0, f"sim_vehicle: ignored setpoints ({reason}); "
                                                 f"{self.rejected} ignored so far")
            else:
                self.received += 1
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: setpoints callback failed: {exc!r}")

    def _on_ledger(self, msg: Any) -> None:
        """The link emulator's report of a setpoint it received: [stamp, arrival (NaN: lost)]."""
        try:
            data = list(msg.data)
            if len(data) != 2 or not math.isfinite(data[0]):
                self.rospy.logwarn_throttle(5.0, f"sim_vehicle: ignored a malformed link ledger entry {data!r}")
                return
            with self._cond:
                self.gate.in_flight(float(data[0]), float(data[1]), self.now())
                self._cond.notify_all()
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: link ledger callback failed: {exc!r}")

    def _lockstep_subscribers(self, get: RP.Getter) -> None:
        """Lockstep over the whole loop (issue 21): the emulator's navigation ledger and delivery
        watermark, and the bridge's body force requests (they answer its cycle)."""
        from std_msgs.msg import Float64, Float64MultiArray

        rospy = self.rospy
        self.sub_nav_ledger = rospy.Subscriber(RP.get_str(get, "nav_ledger_topic", NAV_LEDGER_TOPIC),
                                               Float64MultiArray, self._on_nav_ledger, queue_size=200,
                                               tcp_nodelay=True)
        self.sub_delivered = rospy.Subscriber(RP.get_str(get, "delivered_topic", DELIVERED_TOPIC), Float64,
                                              self._on_delivered, queue_size=200, tcp_nodelay=True)
        req = RP.get_str(get, "lockstep_request_topic", "/girona500/controller/body_force_req")
        self.sub_requests = rospy.Subscriber(req, rospy.AnyMsg, self._on_request, queue_size=20,
                                             tcp_nodelay=True) if req else None
        from std_msgs.msg import String

        # a cycle in which the bridge sent nothing (idle, paused, the vehicle's safety acting:
        # issue 20) or a body force request is answered by its progress record
        self.sub_silent = rospy.Subscriber(self.topics["mission_progress"], String, self._on_progress,
                                           queue_size=50, tcp_nodelay=True)
        # the navigation the bridge has received lets the clock past the fixes due to it (issue 21)
        self.sub_received = rospy.Subscriber(RP.get_str(get, "bridge_received_topic", BRIDGE_RECEIVED_TOPIC),
                                             Float64, self._on_bridge_received, queue_size=200,
                                             tcp_nodelay=True)

    def _on_bridge_received(self, msg: Any) -> None:
        """The bridge processed the navigation stamped ``msg.data`` (its ``~navigation_received``)."""
        try:
            with self._cond:
                self.gate.bridge_received(float(msg.data))
                self._cond.notify_all()
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: bridge receipt callback failed: {exc!r}")

    def _on_nav_ledger(self, msg: Any) -> None:
        """The link emulator received a fix: [stamp, arrival ashore (NaN: lost)]."""
        try:
            data = list(msg.data)
            if len(data) != 2 or not math.isfinite(data[0]):
                return
            with self._cond:
                self.gate.nav_in_flight(float(data[0]), float(data[1]))
                self._cond.notify_all()
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: navigation ledger callback failed: {exc!r}")

    def _on_delivered(self, msg: Any) -> None:
        try:
            with self._cond:
                self.gate.nav_delivered(float(msg.data))
                self._cond.notify_all()
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: delivery watermark callback failed: {exc!r}")

    def _on_progress(self, msg: Any) -> None:
        """The bridge's progress record answers its cycle's tick when that cycle sent nothing or a
        body force request: a request is stamped at its send time in the vehicle's clock (the
        bridge's time less the measured clock offset, which holds the link's minimum delay), so
        its stamp names no tick. Setpoints carry their cycle's time and answer it themselves."""
        try:
            answered = progress_answer(msg.data)
            if answered is None:
                return
            with self._cond:
                self.gate.answer(answered, self.now())
                self._cond.notify_all()
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: progress callback failed: {exc!r}")

    def _on_request(self, msg: Any) -> None:
        """A body force request reached the vehicle: it answers the cycle it is stamped for."""
        try:
            stamp = header_stamp(getattr(msg, "_buff", None))
            if stamp is None and hasattr(msg, "header"):
                # rospy shares one subscription per topic and node: with the COLA2 controller's
                # typed subscriber on the same topic, this callback gets its typed message
                stamp = to_sec(msg.header.stamp)
            if stamp is None:
                return
            with self._cond:
                self.gate.arrived(stamp, self.now())
                self._cond.notify_all()
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: request callback failed: {exc!r}")

    def _initial_state(self, get: RP.Getter, origin: tuple[float, ...]) -> tuple[float, ...]:
        """``~initial_state`` ([N, E, D, psi] or 8 states); else the scenario's ``start``; else,
        as the headless simulator, at the first waypoint of ``~mission_file`` (a COLA2 mission
        that states no origin: about this navigator's ``origin``) facing the first leg; else at
        the origin."""
        x0 = get("~initial_state", "")
        if x0 not in ("", None, []):
            try:
                return RP.finite_vector("initial_state", x0, 4) + (0.0,) * 4
            except P.ParameterError:
                return RP.finite_vector("initial_state", x0, 8)
        mission_file = get("~mission_file", "")
        if self.scenario.start is None and not mission_file:
            return (0.0,) * 8
        waypoints = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)]
        if mission_file:
            from ..gnc.coverage import mission_waypoints

            path = P.config_path(str(mission_file))
            if not path.is_file():
                raise P.ParameterError("mission_file", f"no such file: {mission_file}")
            from ..params.cola2_mission import OriginNeeded

            try:
                mission = P.load_mission(path)
            except OriginNeeded:
                mission = P.load_mission(path, origin)
            waypoints = mission_waypoints(mission)
        from ..sim.loop import initial_state  # the headless simulator's rule, shared

        return tuple(float(v) for v in initial_state(self.scenario, waypoints))

    def _applied(self, t: float) -> tuple[float, ...]:
        """The setpoints the thrusters apply at ``t`` (the vehicle side's own rules: COLA2's
        watchdog here, or the vehicle side's ``applied_setpoints`` where it has one)."""
        with self._lock:
            fn = getattr(self.plant, "applied_setpoints", None)
            return tuple(fn(t)) if callable(fn) else tuple(self.watchdog.current(t))

    # ------------------------------------------------------------------ output
    def _publish(self, t: float, x: tuple[float, ...], nav: bool, clock: bool) -> None:
        if clock and self.pub_clock is not None:
            self.pub_clock.publish(self._clock_msg(clock=to_stamp(t)))
            self._clock_t = t
        if nav:
            if self.gate is not None:
                with self._cond:
                    self.gate.nav_published(t)
            self.pub_nav.publish(sample_to_navsts(self.sensor.measure(t, x)))
            self.pub_truth.publish(sample_to_navsts(self.sensor.truth(t, x)))
            self.pub_applied.publish(self._applied_msg(data=[t, *self._applied(t)]))

    def step_once(self) -> float:
        """Advance the model by one dt; publish what is due; return the new time."""
        t_prev = self._t
        with self._lock:
            x = self.plant.step(t_prev, self.x, self.dt)   # watchdog -> thrusters -> lag -> model
        with self._lock:
            self._step += 1
            self._t = self.start_time + self._step * self.dt
            self.x = x
            t, k = self._t, self._step
        if self.side is not None:
            self._cola2_tick(t, k, x)
        self._publish(t, x, nav=(k % self.nav_every == 0), clock=(k % self.clock_every == 0))
        return t

    # ------------------------------------------------------------------ loops
    def spin(self) -> None:
        rospy = self.rospy
        if self.publish_clock:
            self._spin_clock_master()
        else:
            # Follow the graph's ROS time: catch up in fixed dt steps, then sleep.
            self._publish(self.start_time, self.x, nav=True, clock=False)
            while not rospy.is_shutdown():
                now = rospy.get_time()
                if self._t < now - 1.0:  # first sample, or a time jump: restart from now
                    with self._lock:
                        self.start_time, self._step, self._t = now, 0, now
                while self._t + self.dt <= now:
                    self.step_once()
                try:
                    rospy.sleep(self.dt)
                except rospy.ROSInterruptException:
                    break

    def _spin_clock_master(self) -> None:
        rospy = self.rospy
        w_start = time.monotonic()
        end = w_start + self.start_delay
        wait_for_bridge = self.lockstep and self.lockstep_start_timeout > 0.0
        while not rospy.is_shutdown():
            now_w = time.monotonic()
            if now_w >= end and (not wait_for_bridge or self._bridge_up()):
                break
            if wait_for_bridge and now_w - w_start > self.lockstep_start_timeout:
                rospy.logwarn("sim_vehicle: lockstep: no bridge (publisher of %s) within %.0f s; starting "
                              "anyway (one control period per %.2g s until its first setpoints)",
                              self.topics["mission_progress"], self.lockstep_start_timeout, FIRST_GUARD)
                break
            self._publish(self._t, self.x, nav=False, clock=True)
            time.sleep(0.05)
        self._publish(self._t, self.x, nav=True, clock=True)
        wall0, t0 = time.monotonic(), self._t
        lag_warned = 0.0
        last_lag = -math.inf
        report_w, report_t, held_total = time.monotonic(), self._t, 0.0
        while not rospy.is_shutdown():
            t = self.step_once()
            if self.gate is not None:
                held = self._hold(t)
                if held > 0.0:
                    wall0 += held            # a hold slows simulated time; no catch-up burst
                    held_total += held
                now_w = time.monotonic()
                if now_w - report_w >= 30.0:
                    rate = (t - report_t) / (now_w - report_w)
                    rospy.loginfo("sim_vehicle: lockstep: simulated time ran at x%.2f of the wall clock "
                                  "(at most x%.3g; held %.0f %% of the time waiting for the graph); "
                                  "%d guard expiries, %d setpoints lost by the link so far", rate,
                                  self.time_factor, 100.0 * held_total / (now_w - report_w),
                                  self.gate.expired, self.gate.lost)
                    report_w, report_t, held_total = now_w, t, 0.0
            target = wall0 + (t - t0) / self.time_factor
            delay = target - time.monotonic()
            if delay > 0.0:
                time.sleep(delay)
            elif delay < -0.25:
                # Behind the wall clock by a quarter of a second: do not burst to catch up.
                wall0 -= delay
                now_w = time.monotonic()
                # one stall is a hiccup (e.g. the graph shutting down); two within 5 s is a trend
                if (self.gate is None and now_w - last_lag < 5.0 and now_w - lag_warned > 30.0
                        and not rospy.is_shutdown()):
                    lag_warned = now_w
                    rospy.logwarn("sim_vehicle: cannot keep time_factor %.3g (CPU-bound); simulated time "
                                  "runs slower", self.time_factor)
                last_lag = now_w

    def _bridge_up(self) -> bool:
        """Whether the master lists a publisher of the bridge's mission progress."""
        import rosgraph

        try:
            pubs = rosgraph.Master(self.rospy.get_name()).getSystemState()[0]
        except Exception:  # noqa: BLE001 - the master busy or gone: ask again later
            return False
        name = self.rospy.resolve_name(self.topics["mission_progress"])
        return any(topic == name and nodes for topic, nodes in pubs)

    def _hold(self, t: float) -> float:
        """Lockstep: wait (wall clock, at most ``~lockstep_guard``) until the gate lets the clock
        advance beyond t; returns the wall seconds waited."""
        gate = self.gate
        with self._cond:
            if gate.blocked(t) is None:
                return 0.0
        if self._clock_t < t:
            # the graph must see the time it is waited for (clock_step may be coarser than dt)
            self._publish(t, self.x, nav=False, clock=True)
        # until the bridge's first answer, a short guard: a bridge that first saw the clock past
        # its first tick answers the next one (nothing flies before the first setpoints)
        first = gate.answers == 0
        guard = min(self.lockstep_guard, FIRST_GUARD) if first else self.lockstep_guard
        with self._cond:
            w0 = nudged = time.monotonic()
            while not self.rospy.is_shutdown():
                reason = gate.blocked(t)
                if reason is None:
                    break
                now_w = time.monotonic()
                if now_w - nudged >= NUDGE_EVERY:
                    # the same time again: wakes a rospy.sleep that missed the last /clock's
                    # notification (rospy checks the time, then waits: a race that would
                    # otherwise cost it its 0.5 s wait timeout while the clock stands still)
                    nudged = now_w
                    self._publish(t, self.x, nav=False, clock=True)
                left = w0 + guard - now_w
                if left <= 0.0:
                    gate.expire(t)
                    if first:
                        break
                    self.rospy.logwarn_throttle(
                        10.0, f"sim_vehicle: lockstep: waited {self.lockstep_guard:g} s wall for {reason}; "
                              f"going on to the next cycle ({gate.expired} guard expiries so far)")
                    break
                self._cond.wait(min(left, 0.05))
            return time.monotonic() - w0


def main(argv: list[str] | None = None) -> None:
    import rospy

    rospy.init_node(NODE_NAME, argv=argv if argv is not None else sys.argv)
    try:
        node = SimVehicleNode()
    except (P.ParameterError, ConversionError, ValueError) as exc:
        msg = RP.parameter_message(exc, rospy.get_name()) if isinstance(exc, P.ParameterError) else str(exc)
        rospy.logfatal(f"sim_vehicle: {msg}")
        sys.stderr.write(f"sim_vehicle: {msg}\n")
        sys.exit(2)
    try:
        node.spin()
    except rospy.ROSInterruptException:
        pass
