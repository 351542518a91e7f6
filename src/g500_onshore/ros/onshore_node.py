"""The onshore bridge node: a thin rospy shell around :class:`g500_onshore.gnc.cycle.ControlCycle`.

What it does (SPEC section 6, issue 5) — all decisions are the core's; this node reads
parameters, converts messages, calls the cycle and publishes:

* subscribes COLA2 navigation (``cola2_msgs/NavSts``, tcp_nodelay), the operator joystick
  (``sensor_msgs/Joy``) and, when its topic is set, the safety supervisor status;
* every ``1 / controller.rate_hz`` (10 Hz) of ROS time calls ``cycle.step(now)`` and publishes
  ``cola2_msgs/Setpoints`` (frame_id from the command: COLA2's setpoint selector ranks by it),
  the mission progress (``std_msgs/String``, one :class:`~g500_onshore.records.Progress` as
  JSON: t, source, mission_state, phase, segment, start, target, ..., frame_id), the
  cross-track error and desired yaw (``std_msgs/Float64``), a latched ``nav_msgs/Path`` of the
  waypoints and ``/diagnostics``;
* services ``~start``, ``~pause``, ``~resume``, ``~abort`` (``std_srvs/Trigger``);
* zero setpoints on shutdown;
* persists the mission progress to a small JSON file (``~state_file``), so that a restarted
  bridge comes back with autonomy off, says which waypoint it was on, and continues from there
  when the resume service is called.

Parameters (private). Each configuration section is the YAML file ``~<name>_file`` (default
``config/<name>.yaml``) with the parameter-server mapping ``~<name>`` merged over it key by key,
so a launch file may ``rosparam load`` a whole file there or set single values
(``<rosparam ns="bridge">timeouts: {joystick: 1.0}</rosparam>``):
``controller`` (controller.yaml), ``bridge`` (bridge.yaml; its YAML nulls cannot live on the
parameter server, so the launch files name the file and merge overrides only), ``topics``
(topics.yaml), ``mission`` (a mission mapping ``rosparam load``-ed there; else ``mission_file``),
``vehicle``/``coefficients`` (the model the controller allocates with), ``mode`` (control mode
override; with none, a ``scenario`` parameter naming a mode sets it, as in simulation),
``autostart`` (true: start the mission as soon as navigation is usable; false: wait for the
start service), ``state_file`` (``auto`` = ``$ROS_HOME/g500_onshore/bridge_state.json``, the
default; empty: no persistence), ``restore_state`` (true), ``diagnostics_period`` (1.0 s),
``hardware_id``, ``exit_when_done`` (end the node once the mission is done: the demo),
``max_mission_time`` (end it after this long; 0: never), ``clock_offset`` (``auto`` or a
correction in seconds, over ``clock.offset`` of bridge.yaml: :mod:`..gnc.clock`),
``joystick_publishers`` and ``service_callers`` (node names, over ``access`` of bridge.yaml:
:mod:`..gnc.access`).

Timing: the control cycle runs on its own thread at every multiple of the period of ROS time
(simulated under ``/use_sim_time``); a tick missed because the process was late is skipped,
never run twice (``rospy.Timer`` would fire twice at once, doubling a setpoint message).

A bad parameter or mission stops the node at start: ``bad parameter /onshore/<name> (...): <what>``
on the log and stderr, exit status 2.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import sys
import tempfile
import threading
from collections import deque
import time
from typing import Any, Mapping

from .. import params as P
from . import params as RP
from .convert import (
    command_to_setpoints,
    diagnostics_to_msg,
    joy_to_sample,
    navsts_to_sample,
    safely,
    safety_to_sample,
    waypoints_to_path,
)

__all__ = ["OnshoreNode", "StateFile", "mission_key", "main"]

NODE_NAME = "onshore"
STATE_VERSION = 1


def mission_key(waypoints: Any, mode: str) -> str:
    """A short fingerprint of the mission (waypoints, mode): a saved state belongs to it only."""
    text = json.dumps([[round(float(c), 6) for c in w] for w in waypoints] + [mode])
    return hashlib.sha1(text.encode()).hexdigest()[:16]


class StateFile:
    """The bridge's persisted mission progress: ``{"version", "mission", "saved_at", "snapshot"}``.

    Written atomically (temporary file + rename) so that a crash mid-write leaves the previous
    state. An unreadable, corrupt or foreign (other mission) file is ignored with a reason.
    """

    def __init__(self, path: str, key: str) -> None:
        self.path = path
        self.key = key

    def load(self) -> tuple[dict | None, str]:
        """(snapshot or None, what happened)."""
        if not self.path:
            return None, "persistence disabled"
        try:
            with open(self.path, encoding="utf-8") as f:
                data = json.load(f)
        except FileNotFoundError:
            return None, f"no saved state at {self.path}"
        except (OSError, ValueError) as exc:
            return None, f"saved state {self.path} unreadable ({exc}); ignored"
        if not isinstance(data, dict) or data.get("version") != STATE_VERSION or not isinstance(
                data.get("snapshot"), dict):
            return None, f"saved state {self.path} has an unknown format; ignored"
        if data.get("mission") != self.key:
            return None, f"saved state {self.path} belongs to another mission; ignored"
        return data["snapshot"], f"restored from {self.path}"

    def save(self, snapshot: Mapping[str, Any], t: float) -> None:
        if not self.path:
            return
        folder = os.path.dirname(os.path.abspath(self.path))
        os.makedirs(folder, exist_ok=True)
        data = {"version": STATE_VERSION, "mission": self.key, "saved_at": float(t), "snapshot": snapshot}
        fd, tmp = tempfile.mkstemp(prefix=".bridge_state.", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(data, f, default=_json_default, allow_nan=True)
            os.replace(tmp, self.path)
        except BaseException:
            try:
                os.unlink(tmp)
            except OSError:
                pass
            raise


def _json_default(x: Any) -> Any:
    if hasattr(x, "tolist"):
        return x.tolist()
    if hasattr(x, "item"):
        return x.item()
    if isinstance(x, (set, frozenset, tuple)):
        return list(x)
    return str(x)


class OnshoreNode:
    """Parameters, the cycle, subscriptions, the control timer, services and persistence."""

    def __init__(self) -> None:
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Path
        from sensor_msgs.msg import Joy
        from std_msgs.msg import Float64, String
        from std_srvs.srv import Trigger

        from ..gnc.coverage import mission_waypoints
        from ..gnc.cycle import ControlCycle
        from ..interfaces import rospy_class

        self.rospy = rospy
        get = rospy.get_param
        self.name = rospy.get_name()
        # ---- parameters (each loader raises ParameterError naming the parameter)
        self.vehicle = RP.load_vehicle_params(get)
        self.controller = RP.load_controller_params(get)
        self.mission = RP.load_mission_params(get)
        self.settings = RP.load_bridge_settings(get)
        self.topics = RP.topic_names(get)
        self._init_clock_and_access(get)
        self.autostart = RP.get_bool(get, "autostart", True)
        self.diag_period = RP.get_number(get, "diagnostics_period", 1.0, positive=True)
        self.hardware_id = RP.get_str(get, "hardware_id", "girona500")
        state_path = RP.get_str(get, "state_file", "auto")
        if state_path.strip() == "auto":
            state_path = RP.default_state_file()
        self.exit_when_done = RP.get_bool(get, "exit_when_done", False)
        self.max_mission_time = RP.get_number(get, "max_mission_time", 0.0, nonneg=True)
        restore = RP.get_bool(get, "restore_state", True)
        self.waypoints = [tuple(float(c) for c in w) for w in mission_waypoints(self.mission)]
        self.state = StateFile(state_path, mission_key(self.waypoints, self.controller.mode))

        saved, how = self.state.load() if restore else (None, "restore_state is false")
        if saved is not None and _saved_phase(saved) == "done":
            saved, how = None, f"saved state {state_path}: that mission was completed; starting afresh"
        self.cycle = ControlCycle(vehicle=self.vehicle, controller=self.controller, mission=self.mission,
                                  settings=self.settings, autostart=self.autostart and saved is None)
        self.restored = False
        if saved is not None:
            try:
                self.cycle.restore(saved)
                # a restored mission is a paused one (resume continues it): start + pause put an
                # idle mission there when the core's restore left it idle; no cycle runs between
                # the two calls, so no thrust is ever commanded by them (both are no-ops when the
                # restore already paused it)
                self.cycle.start(0.0)
                self.cycle.pause(0.0)
                self.restored = True
                rospy.logwarn(f"onshore: {how}: {self._describe(saved)}; autonomy is OFF until the resume "
                              f"service ({self.name}/resume) is called")
            except Exception as exc:  # noqa: BLE001 - a bad file must not stop the bridge
                rospy.logwarn(f"onshore: saved state {state_path} not usable ({exc!r}); starting afresh")
                self.cycle = ControlCycle(vehicle=self.vehicle, controller=self.controller,
                                          mission=self.mission, settings=self.settings, autostart=self.autostart)
        else:
            rospy.loginfo(f"onshore: {how}")

        # ---- ROS interfaces
        self._lock = threading.RLock()
        self._pub_lock = threading.Lock()
        self._nav_rejects: dict[str, int] = {}
        self._joy_rejects = 0
        self._joy_core_seen = 0
        self._last_joy_rx = -math.inf
        self._cycle_times: deque[float] = deque(maxlen=1000)   # the newest cycles' wall times
        self._last_diag = -math.inf
        self._last_save = -math.inf
        self._last_key: Any = None
        self._last_result: Any = None
        self._shutdown_done = False
        self._sent_this_tick = False
        self._last_logged: Any = None
        self._t_first: float | None = None
        self._end_at: float | None = None
        self._end_reason = ""
        self.cycles = 0

        t = self.topics
        self.pub_sp = rospy.Publisher(t["thruster_setpoints"], rospy_class("Setpoints"), queue_size=10,
                                      tcp_nodelay=True)
        self.pub_progress = rospy.Publisher(t["mission_progress"], String, queue_size=10)
        self.pub_xte = rospy.Publisher(t["cross_track_error"], Float64, queue_size=10)
        self.pub_psi = rospy.Publisher(t["desired_yaw"], Float64, queue_size=10)
        self.pub_path = rospy.Publisher(t["path"], Path, queue_size=1, latch=True)
        self.pub_mission = rospy.Publisher(t["mission"], String,
                                           queue_size=1, latch=True)
        self.pub_diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=10)
        self.subs = [
            rospy.Subscriber(t["navigation"], rospy_class("NavSts"), self._on_nav, queue_size=20,
                             tcp_nodelay=True),
            rospy.Subscriber(t["joy"], Joy, self._on_joy, queue_size=10, tcp_nodelay=True),
        ]
        if t.get("safety_status"):
            self.subs.append(rospy.Subscriber(t["safety_status"], rospy_class("SafetySupervisorStatus"),
                                              self._on_safety, queue_size=10, tcp_nodelay=True))
        self.services = [
            rospy.Service("~start", Trigger, lambda req: self._trigger("start", req)),
            rospy.Service("~pause", Trigger, lambda req: self._trigger("pause", req)),
            rospy.Service("~resume", Trigger, lambda req: self._trigger("resume", req)),
            rospy.Service("~abort", Trigger, lambda req: self._trigger("abort", req)),
        ]
        self.viz = self._make_viz(get)
        self.pub_path.publish(waypoints_to_path(self.waypoints, max(0.0, rospy.get_time())))
        self.pub_mission.publish(String(data=json.dumps(P.mission_to_mapping(self.mission), separators=(",", ":"))))
        rospy.on_shutdown(self._on_shutdown)
        self.period = 1.0 / self.controller.rate_hz
        self._thread = threading.Thread(target=self._control_loop, name="control_cycle", daemon=True)
        self._thread.start()
        rospy.loginfo(
            f"onshore: mode {self.controller.mode}, {len(self.waypoints)} waypoints, {self.controller.rate_hz:g} Hz; "
            f"navigation {t['navigation']}, setpoints {t['thruster_setpoints']}, joystick {t['joy']}; "
            f"{'autostart' if self.autostart and not self.restored else 'waiting for the start/resume service'}")

    # ------------------------------------------------------------------ helpers
    def _make_viz(self, get: Any) -> Any:
        """The RViz topics (odometry, /tf, markers, track): ``ros/viz.py``, settings from the
        ``viz`` section of the bridge file."""
        from ..gnc.coverage import coverage_rectangle, mission_tolerances
        from .viz import VizPublisher

        settings = self.settings.viz
        cov = self.mission.coverage
        radii, _ = mission_tolerances(self.mission)
        return VizPublisher(self.rospy.Publisher, self.topics, settings, self.waypoints, radii,
                            rectangle=coverage_rectangle(cov) if cov is not None else None,
                            rectangle_depth=cov.depth if cov is not None else 0.0)

    def _publish_viz(self, now: float, result: Any) -> None:
        g = result.guidance
        leg = (g.start, g.target) if g is not None and g.phase != "done" else None
        self.viz.publish(now, result.estimate, result.progress.active_waypoint, leg)

    @staticmethod
    def _describe(snapshot: Mapping[str, Any]) -> str:
        g = snapshot.get("guidance") if isinstance(snapshot.get("guidance"), Mapping) else snapshot
        k, n, phase = g.get("active_waypoint"), g.get("n_waypoints"), g.get("phase")
        if k is None:
            return "mission progress restored"
        return f"was on waypoint {k}" + (f" of {n}" if n is not None else "") + (f" ({phase})" if phase else "")

    def _now(self) -> float:
        return self.rospy.get_time()

    # ------------------------------------------------------------------ clock offset, who may drive
    def _init_clock_and_access(self, get: Any) -> None:
        """The ``clock`` and ``access`` sections of the bridge configuration, with the private
        parameters ``~clock_offset``, ``~joystick_publishers`` and ``~service_callers`` over
        them (issue 14, items 3 and 4; the decisions are :mod:`..gnc.clock`'s and
        :mod:`..gnc.access`'s)."""
        from ..gnc.access import CallerFilter, parse_access
        from ..gnc.clock import ClockOffset, parse_clock

        data, _ = RP.file_section(get, "bridge", "bridge.yaml")
        clock, access = dict(data.get("clock") or {}), dict(data.get("access") or {})
        given = {}
        for param, sect, key in (("clock_offset", clock, "offset"),
                                 ("joystick_publishers", access, "joystick_publishers"),
                                 ("service_callers", access, "service_callers")):
            value = get(f"~{param}", RP.MISSING)
            if value is not RP.MISSING:
                sect[key] = value
                given[f"bridge.{'clock' if sect is clock else 'access'}.{key}"] = param
        try:
            acc, clock_settings = parse_access(access), parse_clock(clock)
        except P.ParameterError as exc:      # name the private parameter when it was the one given
            if exc.name not in given:
                raise
            raise P.ParameterError(given[exc.name], str(exc).split(": ", 1)[-1]) from None
        self.clock = ClockOffset(clock_settings)
        self.joy_access = CallerFilter("joystick messages", acc.joystick_publishers, first_seen=True)
        self.service_access = CallerFilter("mission service calls", acc.service_callers)

    def _on_clock_sample(self, sample: Any, now: float) -> Any:
        """Measure the stamp's offset and correct it (``clock.offset``: auto or a fixed value)."""
        import dataclasses

        self.clock.observe(sample.stamp, now)
        corrected = self.clock.correct(sample.stamp)
        return sample if corrected == sample.stamp else dataclasses.replace(sample, stamp=corrected)

    def _clock_reason(self, reason: str) -> str:
        """A stale / future-stamp rejection names the measured clock offset."""
        from ..gnc.navigation import Reason

        return self.clock.explain(reason) if reason in (Reason.STALE, Reason.FUTURE) else reason

    def _admitted(self, access: Any, msg: Any) -> bool:
        """Is the publisher (or caller) of ``msg`` obeyed? The first ignored message of a
        caller is logged."""
        header = getattr(msg, "_connection_header", None) or {}
        with self._lock:
            verdict = access.admit(str(header.get("callerid", "")))
        if verdict.warning:
            self.rospy.logwarn(f"onshore: {verdict.warning}")
        return verdict.admitted

    def _clock_and_access_status(self) -> list:
        """For ``/diagnostics`` (the caller holds ``_lock``: the callbacks update these)."""
        return [self.clock.status(), self.joy_access.status(), self.service_access.status()]

    # ------------------------------------------------------------------ inputs
    def _on_nav(self, msg: Any) -> None:
        try:
            now = self._now()
            sample, reason = safely(navsts_to_sample, msg)
            if reason is None:
                with self._lock:
                    sample = self._on_clock_sample(sample, now)
                    verdict = self.cycle.on_navigation(sample, now)
                if verdict is not None and not getattr(verdict, "accepted", True):
                    reason = self._clock_reason(str(getattr(verdict, "reason", verdict)))
            if reason is not None:
                n = self._nav_rejects[reason] = self._nav_rejects.get(reason, 0) + 1
                self.rospy.logwarn_throttle(5.0, f"onshore: navigation message ignored: {reason} "
                                                 f"({n} so far for this reason)")
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"onshore: navigation callback failed: {exc!r}")

    def _on_joy(self, msg: Any) -> None:
        try:
            if not self._admitted(self.joy_access, msg):
                return
            now = self._now()
            # Two messages received within one tick of the clock (10 ms of simulated time, or a
            # coarse wall clock) would get the same receive time, and the core takes a repeated
            # stamp for a repeated message: keep receive times strictly increasing.
            with self._lock:
                if now > self._last_joy_rx - 1.0:      # (a clock that jumped back: start over)
                    now = max(now, self._last_joy_rx + 1e-6)
                self._last_joy_rx = now
            joy, reason = safely(joy_to_sample, msg, now)
            if reason is None:
                with self._lock:
                    res = self.cycle.on_joystick(joy, now)
                reason = _rejection(res)
                if reason is None:
                    self._warn_from_core()
                    return
            if reason is not None:
                self._joy_rejects += 1
                self.rospy.logwarn_throttle(5.0, f"onshore: joystick message ignored: {reason} "
                                                 f"({self._joy_rejects} so far)")
        except Exception as exc:  # noqa: BLE001
            self.rospy.logwarn_throttle(5.0, f"onshore: joystick callback failed: {exc!r}")

    def _on_safety(self, msg: Any) -> None:
        try:
            now = self._now()
            s, reason = safely(safety_to_sample, msg, now)
            if reason is None:
                with self._lock:
                    res = self.cycle.on_safety(s, now)
                reason = _rejection(res)
            if reason is not None:
                self.rospy.logwarn_throttle(5.0, f"onshore: safety status ignored: {reason}")
        except Exception as exc:  # noqa: BLE001
            self.rospy.logwarn_throttle(5.0, f"onshore: safety callback failed: {exc!r}")

    def _trigger(self, what: str, req: Any = None) -> Any:
        from std_srvs.srv import TriggerResponse

        if req is not None and not self._admitted(self.service_access, req):
            return TriggerResponse(success=False, message=f"{what} refused: this caller may not command the mission")
        try:
            now = self._now()
            with self._lock:
                ok, message = getattr(self.cycle, what)(now)
            (self.rospy.loginfo if ok else self.rospy.logwarn)(f"onshore: {what}: {message}")
            self._persist(now, force=True)
            return TriggerResponse(success=bool(ok), message=str(message))
        except Exception as exc:  # noqa: BLE001 - a service must answer, not die
            self.rospy.logerr(f"onshore: {what} failed: {exc!r}")
            return TriggerResponse(success=False, message=f"{what} failed: {exc}")

    # ------------------------------------------------------------------ the cycle
    def _control_loop(self) -> None:
        """Run the cycle at every multiple of the period of ROS time (simulated or wall).

        Unlike ``rospy.Timer``, which catches up after a late wake-up by firing again at once
        (two cycles, two setpoint messages with the same stamp), a tick that was missed is
        skipped: the stream stays at the rate, one message per period at most. A clock that
        jumps backwards (a restarted simulation) re-aligns the ticks.
        """
        rospy = self.rospy
        period = self.period
        next_t: float | None = None
        while not rospy.is_shutdown() and not self._shutdown_done:
            try:
                now = self._now()
                if now <= 0.0:                      # simulated time not started yet
                    time.sleep(0.01)
                    continue
                if next_t is None or now < next_t - 2.0 * period:
                    next_t = (math.floor(now / period + 1e-9) + 1.0) * period
                if now < next_t - 1e-9:
                    rospy.sleep(next_t - now)
                    continue
                self._on_tick(now)
                next_t += period
                if next_t <= now + 1e-9:             # fell behind: skip the missed ticks
                    next_t = (math.floor(now / period + 1e-9) + 1.0) * period
            except rospy.ROSInterruptException:
                break
            except rospy.ROSTimeMovedBackwardsException:
                next_t = None
            except Exception as exc:  # noqa: BLE001 - the loop must survive anything
                rospy.logerr_throttle(5.0, f"onshore: control loop: {exc!r}")
                time.sleep(0.01)

    def _on_tick(self, now: float) -> None:
        try:
            self._sent_this_tick = False
            w0 = time.perf_counter()
            with self._lock:
                result = self.cycle.step(now)
            self._cycle_times.append(time.perf_counter() - w0)
            self.cycles += 1
            self._last_result = result
            with self._pub_lock:
                if self._shutdown_done:
                    return      # after the shutdown zeros, nothing else goes out
                self._publish(now, result)
            self._persist(now)
            self._log_changes(now, result)
            self._check_end(now, result)
        except Exception as exc:  # noqa: BLE001 - the timer must keep running; send zero thrust
            self.rospy.logerr_throttle(5.0, f"onshore: control cycle failed: {exc!r}; sending zero setpoints")
            if self._sent_this_tick:
                return      # the setpoints of this cycle went out; a later output failed
            try:
                with self._lock:
                    cmd = self.cycle.zero_command(now, "control cycle failed")
                with self._pub_lock:
                    if not self._shutdown_done:
                        self.pub_sp.publish(command_to_setpoints(cmd))
            except Exception:  # noqa: BLE001
                pass

    def _warn_from_core(self) -> None:
        """Log what the core ignored since the last cycle (its arbiter checks joystick messages
        when the cycle runs, so a malformed one is known only then)."""
        arb = getattr(self.cycle, "arbiter", None)
        n = getattr(arb, "malformed_joystick", None)
        if isinstance(n, int) and n > self._joy_core_seen:
            self._joy_core_seen = n
            self.rospy.logwarn_throttle(5.0, f"onshore: {getattr(arb, 'last_warning', 'joystick message ignored')} "
                                             f"({n} ignored so far)")

    def _publish(self, now: float, result: Any) -> None:
        from std_msgs.msg import Float64, String

        cmd = result.command
        self.pub_sp.publish(command_to_setpoints(cmd))
        self._sent_this_tick = True
        rec = dataclasses.replace(result.progress, t=now, frame_id=cmd.frame_id)
        with self._lock:
            rec = dataclasses.replace(rec, clock=self.clock.describe())  # the measured clock offset ("" when fine)
        self.pub_progress.publish(String(data=rec.to_json()))
        if math.isfinite(result.cross_track):
            self.pub_xte.publish(Float64(data=float(result.cross_track)))
        if math.isfinite(result.psi_d):
            self.pub_psi.publish(Float64(data=float(result.psi_d)))
        self._publish_viz(now, result)
        if now - self._last_diag >= self.diag_period or now < self._last_diag:
            self._last_diag = now
            diag = getattr(self.cycle, "diagnostics", None)
            with self._lock:
                items = list(diag()) if callable(diag) else list(getattr(result, "diagnostics", []))
                items += self._clock_and_access_status()
            self.pub_diag.publish(diagnostics_to_msg(items + [self._own_status()], now, self.hardware_id))

    def _own_status(self) -> tuple:
        times = sorted(self._cycle_times)
        p99 = times[min(len(times) - 1, int(0.99 * len(times)))] * 1e3 if times else math.nan
        values = {"cycles": self.cycles, "cycle_ms_p99": p99,
                  "joystick_rejected": self._joy_rejects + self._joy_core_seen,
                  "state_file": self.state.path or "(disabled)"}
        values.update({f"navigation_rejected_{k}": v for k, v in sorted(self._nav_rejects.items())})
        return ("g500_onshore: bridge node", 0, "running", values)

    def _log_changes(self, now: float, result: Any) -> None:
        """One log line when the driver or the active waypoint changes (the operator's view)."""
        p = result.progress
        key = (result.command.source, p.active_waypoint, p.phase == "done")
        if key == self._last_logged:
            return
        self._last_logged = key
        source, k, done = key
        n = p.n_waypoints
        if done:
            self.rospy.loginfo(f"onshore: t={now:.1f} s: mission done (waypoint {k} of {n})")
        elif source == "autonomy":
            self.rospy.loginfo(f"onshore: t={now:.1f} s: autonomy, waypoint {k} of {n} ({p.phase})")
        else:
            self.rospy.logwarn(f"onshore: t={now:.1f} s: {source} drives: {result.command.reason or p.mission_state} "
                               f"(waypoint {k} of {n})")

    def _check_end(self, now: float, result: Any) -> None:
        """``~exit_when_done`` / ``~max_mission_time``: end the node (and a launch that requires
        it) once the mission is done, or when it has run too long."""
        if self._t_first is None:
            self._t_first = now
        if self._end_at is not None:
            if now >= self._end_at:
                self.rospy.signal_shutdown(self._end_reason)
            return
        prog = result.progress
        if self.exit_when_done and (prog.phase == "done" or prog.mission_state == "completed"):
            self._end_reason = f"mission complete after {now - self._t_first:.1f} s"
            self._end_at = now + 2.0   # let the last messages reach recorders
            self.rospy.loginfo(f"onshore: {self._end_reason}; shutting down")
        elif self.max_mission_time > 0.0 and now - self._t_first > self.max_mission_time:
            self._end_reason = f"mission not done within max_mission_time = {self.max_mission_time:g} s"
            self._end_at = now
            self.rospy.logerr(f"onshore: {self._end_reason}; shutting down")

    def _persist(self, now: float, force: bool = False) -> None:
        if not self.state.path:
            return
        try:
            with self._lock:
                snap = self.cycle.snapshot()
            prog = self._last_result.progress if self._last_result is not None else None
            key = (None if prog is None else
                   (prog.active_waypoint, prog.phase, prog.source, prog.mission_state))
            if force or key != self._last_key or now - self._last_save >= 5.0 or now < self._last_save:
                self.state.save(snap, now)
                self._last_key, self._last_save = key, now
        except Exception as exc:  # noqa: BLE001 - persistence is best effort, never fatal
            self.rospy.logwarn_throttle(30.0, f"onshore: could not save state to {self.state.path}: {exc!r}")

    def _on_shutdown(self) -> None:
        with self._pub_lock:
            if self._shutdown_done:
                return
            self._shutdown_done = True
        try:
            now = max(0.0, self._now())
            with self._lock:
                cmd = self.cycle.zero_command(now)
                self._persist(now, force=True)
            msg = command_to_setpoints(cmd)
            with self._pub_lock:
                for _ in range(3):
                    self.pub_sp.publish(msg)
            self.rospy.loginfo("onshore: shutting down: zero setpoints sent")
        except Exception as exc:  # noqa: BLE001
            sys.stderr.write(f"onshore: shutdown: could not send zero setpoints: {exc!r}\n")


def _saved_phase(snapshot: Mapping[str, Any]) -> Any:
    g = snapshot.get("guidance")
    return g.get("phase") if isinstance(g, Mapping) else snapshot.get("phase")


def _rejection(res: Any) -> str | None:
    """The reason in a core answer that means "ignored", else None.

    Accepts a verdict-like object (falsy, with ``reason``), ``(ok, reason)``, a reason string,
    or None/True (accepted).
    """
    if res is None or res is True:
        return None
    if isinstance(res, tuple) and len(res) == 2 and isinstance(res[0], bool):
        return None if res[0] else str(res[1])
    if isinstance(res, str):
        return res or None
    if hasattr(res, "accepted"):
        return None if res.accepted else str(getattr(res, "reason", res))
    return None


def main(argv: list[str] | None = None) -> None:
    import rospy

    rospy.init_node(NODE_NAME, argv=argv if argv is not None else sys.argv)
    try:
        node = OnshoreNode()
    except P.ParameterError as exc:
        msg = RP.parameter_message(exc, rospy.get_name())
        rospy.logfatal(f"onshore: {msg}")
        sys.stderr.write(f"onshore: {msg}\n")
        sys.exit(2)
    except (ValueError, ImportError) as exc:
        rospy.logfatal(f"onshore: cannot start: {exc}")
        sys.stderr.write(f"onshore: cannot start: {exc}\n")
        sys.exit(2)
    rospy.spin()
    node._on_shutdown()
