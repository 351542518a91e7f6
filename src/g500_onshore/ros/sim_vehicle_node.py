"""Simulated Girona500 behind the COLA2 topics (a thin rospy shell around ``vehicle/``).

Subscribes ``cola2_msgs/Setpoints`` (5 values, thruster order of SPEC section 3), steps
:class:`~g500_onshore.vehicle.plant.SimulatedVehicle` (the headless loop's plant: thruster
curves, thrust scale and lag, the model with the plant's coefficients) in fixed steps, and publishes
``cola2_msgs/NavSts`` through :class:`~g500_onshore.vehicle.sensors.NavigationSensor` at
``~nav_rate`` (20 Hz) and the true state on ``~topics/ground_truth``.

As on COLA2 (:class:`~g500_onshore.vehicle.cola2.SetpointWatchdog`), a setpoint message is
applied for at most ``~setpoint_timeout`` (0.3 s) after it arrived: with no newer one, thrust
is zero. Messages with the wrong number of values, a non-finite value or a value outside
[-1, 1] are ignored (throttled warning) and do not replace the previous one.

Time. With ``~publish_clock`` (default: the value of ``/use_sim_time``) this node is the
graph's clock: it publishes ``/clock`` every ``~clock_step`` of simulated time, advancing
``~time_factor`` times faster than the wall clock (10: ten simulated seconds per wall
second), and stamps everything with its own simulated time. Every other node of the graph
then runs its timers on that ``/clock`` (``/use_sim_time`` true). Without it the model follows
the ROS time of the graph (wall time, or another clock).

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
``start_time`` (0.0), ``origin`` ([lat, lon] of the NED origin), ``topics``.
"""
from __future__ import annotations

import math
import sys
import threading
import time
from typing import Any

from .. import params as P
from ..vehicle.cola2 import SETPOINT_TIMEOUT
from ..vehicle.plant import SimulatedVehicle, plant_vehicle
from ..vehicle.sensors import DEFAULT_ORIGIN
from . import params as RP
from .convert import ConversionError, safely, sample_to_navsts, setpoints_to_values, to_stamp

__all__ = ["SimVehicleNode", "main"]

NODE_NAME = "sim_vehicle"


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
        self.topics = RP.topic_names(get, ["navigation", "thruster_setpoints", "ground_truth"])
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
        self.x: tuple[float, ...] = self._initial_state(get)
        if self.publish_clock and not use_sim_time:
            rospy.logwarn("sim_vehicle: publish_clock is set but /use_sim_time is false: the other nodes "
                          "will not follow this node's clock")

        if get("~coefficients", "") in ("", None):
            # no ~coefficients: the plant's coefficients are the scenario's plant.coefficients
            self.vehicle = plant_vehicle(self.vehicle, self.scenario.plant)
        try:
            # the simulated vehicle side, the same class as the headless loop's (vehicle/plant.py)
            self.plant = SimulatedVehicle(self.vehicle, self.scenario.plant, self.scenario.current_ned,
                                          noise=self.scenario.navigation_noise, seed=self.scenario.seed,
                                          setpoint_timeout=self.setpoint_timeout, origin=origin,
                                          seabed_depth=seabed)
        except P.ParameterError as exc:
            raise P.ParameterError("origin" if "origin" in exc.name else exc.name,
                                   str(exc).split(": ", 1)[-1]) from None
        self.model = self.plant.model
        self.sensor = self.plant.sensor
        self.n_thrusters = self.plant.n_thrusters

        self._lock = threading.Lock()
        self._step = 0
        self._t = self.start_time
        self.watchdog = self.plant.watchdog
        self.received = 0
        self.rejected = 0

        NavSts = rospy_class("NavSts")
        Setpoints = rospy_class("Setpoints")
        self._clock_msg = Clock
        self.pub_nav = rospy.Publisher(self.topics["navigation"], NavSts, queue_size=20, tcp_nodelay=True)
        self.pub_truth = rospy.Publisher(self.topics["ground_truth"], NavSts, queue_size=20)
        self.pub_clock = rospy.Publisher("/clock", Clock, queue_size=20) if self.publish_clock else None
        self.sub = rospy.Subscriber(self.topics["thruster_setpoints"], Setpoints, self._on_setpoints,
                                    queue_size=20, tcp_nodelay=True)
        pl = self.scenario.plant
        rospy.loginfo("sim_vehicle: plant coefficients %s, thruster time constant %.3g s, thrust scale %.3g",
                      self.vehicle.coefficients, pl.thruster_time_constant, pl.thrust_scale)
        rospy.loginfo(
            "sim_vehicle: scenario %s (current %.2f m/s towards %.0f deg, noise %s), dt %.3f s, NavSts at "
            "%.1f Hz on %s, %s", self.scenario.name, self.scenario.current_speed,
            self.scenario.current_direction_deg, self.scenario.navigation_noise, self.dt, nav_rate,
            self.topics["navigation"],
            f"publishing /clock at x{self.time_factor:g}" if self.publish_clock else "following ROS time")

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
            values, reason = safely(setpoints_to_values, msg, None, limit=None)
            if reason is None:
                with self._lock:
                    reason = self.watchdog.accept(arrival, values)   # COLA2's rules (vehicle/cola2.py)
            if reason is not None:
                self.rejected += 1
                self.rospy.logwarn_throttle(5.0, f"sim_vehicle: ignored setpoints ({reason}); "
                                                 f"{self.rejected} ignored so far")
            else:
                self.received += 1
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"sim_vehicle: setpoints callback failed: {exc!r}")

    def _initial_state(self, get: RP.Getter) -> tuple[float, ...]:
        """``~initial_state`` ([N, E, D, psi] or 8 states); else the scenario's ``start``; else,
        as the headless simulator, at the first waypoint of ``~mission_file`` facing the first
        leg; else at the origin."""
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
            waypoints = mission_waypoints(P.load_mission(path))
        from ..trials.simulate import initial_state  # the headless simulator's rule, shared

        return tuple(float(v) for v in initial_state(self.scenario, waypoints))

    # ------------------------------------------------------------------ output
    def _publish(self, t: float, x: tuple[float, ...], nav: bool, clock: bool) -> None:
        if clock and self.pub_clock is not None:
            self.pub_clock.publish(self._clock_msg(clock=to_stamp(t)))
        if nav:
            self.pub_nav.publish(sample_to_navsts(self.sensor.measure(t, x)))
            self.pub_truth.publish(sample_to_navsts(self.sensor.truth(t, x)))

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
        end = time.monotonic() + self.start_delay
        while not rospy.is_shutdown() and time.monotonic() < end:
            self._publish(self._t, self.x, nav=False, clock=True)
            time.sleep(0.05)
        self._publish(self._t, self.x, nav=True, clock=True)
        wall0, t0 = time.monotonic(), self._t
        lag_warned = 0.0
        last_lag = -math.inf
        while not rospy.is_shutdown():
            t = self.step_once()
            target = wall0 + (t - t0) / self.time_factor
            delay = target - time.monotonic()
            if delay > 0.0:
                time.sleep(delay)
            elif delay < -0.25:
                # Behind the wall clock by a quarter of a second: do not burst to catch up.
                wall0 -= delay
                now_w = time.monotonic()
                # one stall is a hiccup (e.g. the graph shutting down); two within 5 s is a trend
                if now_w - last_lag < 5.0 and now_w - lag_warned > 30.0 and not rospy.is_shutdown():
                    lag_warned = now_w
                    rospy.logwarn("sim_vehicle: cannot keep time_factor %.3g (CPU-bound); simulated time "
                                  "runs slower", self.time_factor)
                last_lag = now_w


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
