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

Its parts: the subscriptions are :mod:`.bridge_inputs` (with :mod:`.admission`: who may
drive, the clock offset), the RViz topics :mod:`.viz`, the ticks
:class:`~g500_onshore.gnc.schedule.TickSchedule` and the state file
:mod:`g500_onshore.gnc.mission_state`.

A bad parameter or mission stops the node at start: ``bad parameter /onshore/<name> (...): <what>``
on the log and stderr, exit status 2.
"""
from __future__ import annotations

import dataclasses
import functools
import json
import math
import sys
import threading
import time
from collections import deque
from typing import Any

from .. import params as P
from ..gnc.mission_state import StateFile, describe_snapshot, mission_key
from ..gnc.schedule import TickSchedule
from . import params as RP
from .admission import InputAdmission
from .bridge_inputs import BridgeInputs
from .convert import command_to_setpoints, diagnostics_to_msg, waypoints_to_path

__all__ = ["OnshoreNode", "main"]

NODE_NAME = "onshore"
SERVICES = ("start", "pause", "resume", "abort")


class OnshoreNode:
    """Parameters, the cycle, subscriptions, the control thread, services and persistence."""

    def __init__(self) -> None:
        import rospy
        from std_srvs.srv import Trigger

        from .viz import VizPublisher

        self.rospy = rospy
        self.name = rospy.get_name()
        self._read_parameters(rospy.get_param)
        self.cycle, self.restored = self._make_cycle()
        self._init_bookkeeping()
        self._advertise()
        self.inputs = BridgeInputs(rospy, self.cycle, self._lock, self.admission)
        self.inputs.subscribe(self.topics)
        self.services = [rospy.Service(f"~{what}", Trigger, functools.partial(self._trigger, what))
                         for what in SERVICES]
        self.outputs = self._watch_outputs()     # strangers on our output topics (issue 21)
        self.viz = VizPublisher.for_mission(rospy.Publisher, self.topics, self.settings.viz, self.mission,
                                            self.waypoints)
        self._start()

    # ------------------------------------------------------------------ start-up
    def _read_parameters(self, get: RP.Getter) -> None:
        """Every parameter of the node (each loader raises ParameterError naming the parameter)."""
        from ..gnc.coverage import mission_waypoints

        self.vehicle = RP.load_vehicle_params(get)
        self.controller = RP.load_controller_params(get)
        self.mission = RP.load_mission_params(get)
        self.settings = RP.load_bridge_settings(get)
        self.topics = RP.topic_names(get)
        self.admission = InputAdmission.from_params(get)
        self.autostart = RP.get_bool(get, "autostart", True)
        self.diag_period = RP.get_number(get, "diagnostics_period", 1.0, positive=True)
        self.hardware_id = RP.get_str(get, "hardware_id", "girona500")
        state_path = RP.get_str(get, "state_file", "auto")
        if state_path.strip() == "auto":
            state_path = RP.default_state_file()
        self.exit_when_done = RP.get_bool(get, "exit_when_done", False)
        self.max_mission_time = RP.get_number(get, "max_mission_time", 0.0, nonneg=True)
        self.restore_state = RP.get_bool(get, "restore_state", True)
        self.resume_after_restart = RP.get_bool(get, "resume_after_restart", False)   # opt-in (issue 21)
        self.waypoints = [tuple(float(c) for c in w) for w in mission_waypoints(self.mission)]
        self.state = StateFile(state_path, mission_key(self.waypoints, self.controller.mode))

    def _make_cycle(self) -> tuple[Any, bool]:
        """(the control cycle, restored?): restored from the state file, and paused, when the
        file holds this mission unfinished; else a fresh one."""
        from ..gnc.cycle import ControlCycle

        def fresh(autostart: bool) -> ControlCycle:
            return ControlCycle(vehicle=self.vehicle, controller=self.controller, mission=self.mission,
                                settings=self.settings, autostart=autostart)

        rospy = self.rospy
        saved, how = self.state.load_unfinished() if self.restore_state else (None, "restore_state is false")
        if saved is None:
            rospy.loginfo(f"onshore: {how}")
            return fresh(self.autostart), False
        cycle = fresh(False)
        try:
            cycle.restore(saved)
            # a restored mission is a paused one (resume continues it): start + pause put an
            # idle mission there when the core's restore left it idle; no cycle runs between
            # the two calls, so no thrust is ever commanded by them (both are no-ops when the
            # restore already paused it)
            if cycle.arbiter.mode != "aborted":      # an aborted mission stays aborted (issue 21)
                cycle.start(0.0)
                cycle.pause(0.0)
            rospy.logwarn(f"onshore: {how}: {describe_snapshot(saved)}; autonomy is OFF until the resume "
                          f"service ({self.name}/resume) is called")
            return cycle, True
        except Exception as exc:  # noqa: BLE001 - a bad file must not stop the bridge
            rospy.logwarn(f"onshore: saved state {self.state.path} not usable ({exc!r}); starting afresh")
            return fresh(self.autostart), False

    def _init_bookkeeping(self) -> None:
        """Locks, cycle times, and what was last published, logged, saved."""
        self._lock = threading.RLock()
        self._pub_lock = threading.Lock()
        self._cycle_times: deque[float] = deque(maxlen=1000)   # the newest cycles' wall times
        self._cycle_cpu: deque[float] = deque(maxlen=1000)     # ... and their CPU times (issue 21: the soak)
        self._last_diag = -math.inf
        self._last_result: Any = None
        self._shutdown_done = False
        self._sent_this_tick = False
        self._last_logged: Any = None
        self._t_first: float | None = None
        self._end_at: float | None = None
        self._end_reason = ""
        self.cycles = 0

    def _watch_outputs(self) -> Any:
        from .publishers import BODY_FORCE_REQ, OutputWatch

        t = self.topics
        own = [self.name, RP.get_str(self.rospy.get_param, "link_emulator_node", "/link_emulator")]
        return OutputWatch(self.rospy, [t["thruster_setpoints"], t.get("body_force_req", BODY_FORCE_REQ)], own)

    def _advertise(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Path
        from std_msgs.msg import Float64, String

        from ..interfaces import rospy_class

        rospy, t = self.rospy, self.topics
        self.pub_sp = rospy.Publisher(t["thruster_setpoints"], rospy_class("Setpoints"), queue_size=10,
                                      tcp_nodelay=True)
        self.pub_progress = rospy.Publisher(t["mission_progress"], String, queue_size=10)
        self.pub_xte = rospy.Publisher(t["cross_track_error"], Float64, queue_size=10)
        self.pub_psi = rospy.Publisher(t["desired_yaw"], Float64, queue_size=10)
        self.pub_path = rospy.Publisher(t["path"], Path, queue_size=1, latch=True)
        self.pub_mission = rospy.Publisher(t["mission"], String, queue_size=1, latch=True)
        self.pub_diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=10)

    def _start(self) -> None:
        """Latch the path and the mission, arm the shutdown zeros, start the control thread."""
        from std_msgs.msg import String

        rospy, t = self.rospy, self.topics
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

    def _now(self) -> float:
        return self.rospy.get_time()

    # ------------------------------------------------------------------ services
    def _trigger(self, what: str, req: Any = None) -> Any:
        from std_srvs.srv import TriggerResponse

        if req is not None and not self.inputs.admitted(self.admission.admit_service, req):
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
        """Run the cycle at every multiple of the period of ROS time (simulated or wall), a
        missed tick skipped, never run twice (:class:`~g500_onshore.gnc.schedule.TickSchedule`)."""
        rospy = self.rospy
        ticks = TickSchedule(self.period)
        while not rospy.is_shutdown() and not self._shutdown_done:
            try:
                now = self._now()
                if now <= 0.0:                      # simulated time not started yet
                    time.sleep(0.01)
                    continue
                wait = ticks.wait(now)
                if wait > 0.0:
                    rospy.sleep(wait)
                    continue
                self._on_tick(now)
                ticks.ran(now)
            except rospy.ROSInterruptException:
                break
            except rospy.ROSTimeMovedBackwardsException:
                ticks.reset()
            except Exception as exc:  # noqa: BLE001 - the loop must survive anything
                rospy.logerr_throttle(5.0, f"onshore: control loop: {exc!r}")
                time.sleep(0.01)

    def _on_tick(self, now: float) -> None:
        try:
            self._sent_this_tick = False
            w0, c0 = time.perf_counter(), time.thread_time()
            with self._lock:
                result = self.cycle.step(now)
            self._cycle_times.append(time.perf_counter() - w0)
            self._cycle_cpu.append(time.thread_time() - c0)   # this thread's CPU: blind to the neighbours
            self.cycles += 1
            self._last_result = result
            with self._pub_lock:
                if self._shutdown_done:
                    return      # after the shutdown zeros, nothing else goes out
                self._publish(now, result)
            self._persist(now)
            if self.restored and self.resume_after_restart:
                self._auto_resume(now, result)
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

    def _publish(self, now: float, result: Any) -> None:
        from std_msgs.msg import Float64, String

        cmd = result.command
        self.pub_sp.publish(command_to_setpoints(cmd))
        self._sent_this_tick = True
        rec = dataclasses.replace(result.progress, t=now, frame_id=cmd.frame_id)
        with self._lock:
            rec = dataclasses.replace(rec, clock=self.admission.clock.describe())  # the measured clock offset ("" when fine)
        self.pub_progress.publish(String(data=rec.to_json()))
        if math.isfinite(result.cross_track):
            self.pub_xte.publish(Float64(data=float(result.cross_track)))
        if math.isfinite(result.psi_d):
            self.pub_psi.publish(Float64(data=float(result.psi_d)))
        self.viz.publish_cycle(now, result)
        if now - self._last_diag >= self.diag_period or now < self._last_diag:
            self._last_diag = now
            diag = getattr(self.cycle, "diagnostics", None)
            with self._lock:
                items = list(diag()) if callable(diag) else list(getattr(result, "diagnostics", []))
                items += self.admission.status()       # the callbacks update these: under the lock
            items.append(self.outputs.status())
            self.pub_diag.publish(diagnostics_to_msg(items + [self._own_status()], now, self.hardware_id))

    def _own_status(self) -> tuple:
        times = sorted(self._cycle_times)
        p99 = times[min(len(times) - 1, int(0.99 * len(times)))] * 1e3 if times else math.nan
        cpu = sorted(self._cycle_cpu)
        cpu99 = cpu[min(len(cpu) - 1, int(0.99 * len(cpu)))] * 1e3 if cpu else math.nan
        values = {"cycles": self.cycles, "cycle_ms_p99": p99, "cycle_cpu_ms_p99": cpu99,
                  "joystick_rejected": self.inputs.joystick_rejected,
                  "state_file": self.state.path or "(disabled)"}
        values.update(self.inputs.navigation_rejected())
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

    def _auto_resume(self, now: float, result: Any) -> None:
        """``~resume_after_restart`` (issue 21): once the restored mission has an estimate, resume
        it by itself when the state is fresh and the vehicle near the path; else say why and
        wait for the operator's resume (decided once)."""
        from ..gnc.guidance import cross_track_error
        from ..gnc.mission_state import resume_after_restart

        est = result.estimate
        if est is None or not est.healthy:
            return
        self.restored = False                     # decided once, either way
        a = self.cycle.arbiter
        latched = ("joystick override" if a.owner == "joystick" else "stop" if a.stop_latched else
                   "abort" if a.mode == "aborted" else a.status().get("supervisor_abort_latched")
                   or a.status().get("navigation_latched") or "")
        k, wps = result.progress.active_waypoint, self.waypoints
        off = (cross_track_error(est.north, est.east, wps[k - 1][:2], wps[k][:2]) if 1 <= k < len(wps)
               else math.dist((est.north, est.east), wps[0][:2]) if wps else math.nan)
        ok, why = resume_after_restart(self.state.saved_at, now, off, latched=latched)
        if ok:
            with self._lock:
                ok, msg = self.cycle.resume(now)
            self.rospy.logwarn(f"onshore: {why}: {msg}")
        else:
            self.rospy.logwarn(f"onshore: {why}; waiting for {self.name}/resume")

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
            self.state.save_if_due(snap, prog, now, force)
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
