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
:mod:`..gnc.access`), ``origin`` ("LAT,LON": the NED origin a COLA2 mission file is read
about, over the file's own; without it the file's, else ``G500_ORIGIN``, else the navigator's).

Timing: the control cycle runs on its own thread at every multiple of the period of ROS time
(simulated under ``/use_sim_time``); a tick missed because the process was late is skipped,
never run twice (``rospy.Timer`` would fire twice at once, doubling a setpoint message).

A COLA2 vehicle (issue 20, SPEC 12; :mod:`..gnc.output`, :mod:`..gnc.cola2_link`,
:mod:`..gnc.thruster_check`): ``~output_mode`` (setpoints | body_force, over ``output.mode``)
chooses ``cola2_msgs/Setpoints`` or a ``BodyForceReq`` on ``controller/body_force_req``
(names: ``config/topics.yaml``), stamped in the vehicle's clock (now minus the measured clock
correction); the bridge is silent while the vehicle's safety acts and while no autonomy
drives. It answers the teleoperation heartbeat ``teleoperation/ack`` on
``input_to_teleoperation/ack`` while healthy and the station (``cola2.station``),
names a second station (publishers on that topic, from the master), reads the captain's
status (a start is refused while it runs a mission of its own), may enable the thrusters and
run as the captain's external mission on start (``cola2``), and offers ``~disable`` (the
captain ends our external mission: autonomy pauses) and ``~thruster_check`` (the pre-dive
check; with ``thruster_check.required`` a start is refused until it passed). A mission in
latitude/longitude (a COLA2 mission file) is flown only about the navigator's live
``NavSts.origin``: a file stating no origin is read about it (waited for at start), and a start
or resume is refused — a running mission paused — while the navigator's origin is unusable or
farther than ``cola2.origin_tolerance`` from the mission's (:mod:`..gnc.origin`).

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
from ..records import waypoint_number
from ..gnc.mission_state import StateFile, describe_snapshot, mission_key
from ..gnc.schedule import TickSchedule
from . import params as RP
from .admission import InputAdmission
from .bridge_inputs import BridgeInputs
from ..gnc.cola2_link import Cola2Link
from ..gnc.origin import NavigatorOrigin
from ..gnc.output import OutputStage
from ..gnc.thruster_check import ThrusterCheck
from .convert import diagnostics_to_msg, values_to_setpoints, waypoints_to_path, wrench_to_body_force_req

__all__ = ["OnshoreNode", "main"]

NODE_NAME = "onshore"
SERVICES = ("start", "pause", "resume", "abort")
#: [s] wall time between two looks at the master for a second heartbeat station
STATION_PERIOD = 5.0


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
        self.inputs.on_nav_age = self.output.transit.observe
        self.inputs.on_nav_origin = self.origin_check.observe
        self.inputs.subscribe(self.topics)
        self._subscribe_vehicle()
        self.services = [rospy.Service(f"~{what}", Trigger, functools.partial(self._trigger, what))
                         for what in SERVICES]
        self.services.append(rospy.Service("~disable", Trigger, self._on_disable))
        self.services.append(rospy.Service("~thruster_check", Trigger, self._on_thruster_check))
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
        self.settings = RP.load_bridge_settings(get)
        self.topics = RP.topic_names(get)
        self.admission = InputAdmission.from_params(get)
        self.mission = self._load_mission(get)
        self.origin_check = NavigatorOrigin(self.mission.latlon_origin, self.settings.cola2.origin_tolerance)
        self.autostart = RP.get_bool(get, "autostart", True)
        self.diag_period = RP.get_number(get, "diagnostics_period", 1.0, positive=True)
        self.hardware_id = RP.get_str(get, "hardware_id", "girona500")
        state_path = RP.get_str(get, "state_file", "auto")
        if state_path.strip() == "auto":
            state_path = RP.default_state_file()
        self.exit_when_done = RP.get_bool(get, "exit_when_done", False)
        self.max_mission_time = RP.get_number(get, "max_mission_time", 0.0, nonneg=True)
        self.restore_state = RP.get_bool(get, "restore_state", True)
        t = self.topics     # the vehicle's topic and service names (config/topics.yaml, SPEC 12)
        self.vehicle_names = {"body_force_req": t["body_force_req"], "heartbeat": t["teleoperation_ack"],
                              "heartbeat_answer": t["teleoperation_answer"], "captain_status": t["captain_status"],
                              "enable_thrusters": t["enable_thrusters"],
                              "enable_external_mission": t["enable_external_mission"],
                              "disable_external_mission": t["disable_external_mission"]}
        self.output = OutputStage(self.settings.output, self.settings.arbiter.frame_ids)
        self.link = Cola2Link(self.settings.cola2)
        self.check = ThrusterCheck(self.settings.thruster_check)
        # (the navigator's origin is not known yet: an autostarted mission pauses at the first
        # navigation message whose origin is not the mission's, _check_origin)
        blocker = self._start_blocker("start", 0.0, autostart=True) if self.autostart else ""
        if blocker:
            self.autostart = False
            self._autostart_refused = blocker
        else:
            self._autostart_refused = ""
        self.resume_after_restart = RP.get_bool(get, "resume_after_restart", False)   # opt-in (issue 21)
        self.waypoints = [tuple(float(c) for c in w) for w in mission_waypoints(self.mission)]
        self.state = StateFile(state_path, mission_key(self.waypoints, self.controller.mode))

    def _load_mission(self, get: RP.Getter) -> P.MissionSpec:
        """The mission; a COLA2 mission file that states no NED origin is read about the
        navigator's own ``NavSts.origin``, waited for (``cola2.origin_wait``) on the navigation
        topic from an admitted publisher (gnc/origin.py)."""
        from ..params.cola2_mission import OriginNeeded

        try:
            return RP.load_mission_params(get)
        except OriginNeeded as exc:
            return RP.load_mission_params(get, self._navigator_origin(exc.detail))

    def _navigator_origin(self, why: str) -> tuple[float, float]:
        """The first usable ``NavSts.origin`` on the navigation topic (ParameterError when none
        comes within ``cola2.origin_wait`` s of wall time)."""
        from .. import geodesy
        from ..interfaces import rospy_class

        from std_msgs.msg import String

        rospy, topic, wait = self.rospy, self.topics["navigation"], self.settings.cola2.origin_wait
        # the progress topic advertised already: a simulator in lockstep holds its clock and its
        # navigation until a bridge publishes there (ros/sim_vehicle_node.py)
        self._early_progress = rospy.Publisher(self.topics["mission_progress"], String, queue_size=1)
        rospy.loginfo(f"onshore: the mission states no NED origin: waiting up to {wait:g} s for the navigator's "
                      f"NavSts.origin on {topic}")
        deadline, seen = time.monotonic() + wait, None
        while not rospy.is_shutdown() and (left := deadline - time.monotonic()) > 0.0:
            try:
                msg = rospy.wait_for_message(topic, rospy_class("NavSts"), timeout=max(0.1, left))
            except rospy.ROSException:
                break
            if not self.admission.admit_navigation(msg).admitted:
                continue
            seen = (float(msg.origin.latitude), float(msg.origin.longitude))
            if geodesy.origin_known(*seen):
                rospy.loginfo(f"onshore: the mission is read about the navigator's origin {seen[0]:.7f}, {seen[1]:.7f}")
                return seen
        got = f"the newest was {seen[0]!r}, {seen[1]!r}, not a usable origin" if seen else "none arrived"
        raise P.ParameterError("mission", f"{why.split(': ', 1)[0]}: states no NED origin and no navigation with "
                               f"a usable NavSts.origin came on {topic} within cola2.origin_wait = {wait:g} s "
                               f"({got}); give ~origin LAT,LON, a <ned_origin> element or G500_ORIGIN=LAT,LON")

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
            if "latches" not in saved:
                # an older file: a restored mission is a paused one (resume continues it):
                # start + pause put an idle mission there; no cycle runs between the two
                # calls, so no thrust is ever commanded by them
                cycle.start(0.0)
                cycle.pause(0.0)
            lt = cycle.arbiter.latches()
            kept = [w for w, on in (("joystick override", lt["owner"] == "joystick"), ("stop", lt["stop"]),
                                    (f"vehicle abort ({lt['abort_latch']})", bool(lt["abort_latch"])),
                                    (f"navigation lost ({lt['nav_latch']})", bool(lt["nav_latch"])),
                                    ("mission aborted", lt["mode"] == "aborted")) if on]
            if kept:
                rospy.logwarn(f"onshore: latches kept across the restart: {', '.join(kept)}")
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
        self._last_tick = -math.inf
        self._vehicle_safety = ""
        self._check_state = self.check.state
        self._last_note = ""
        self._external_active = False
        self._resend: list[float] = []        # times the newest BodyForceReq goes out again
        self._resend_wrench: tuple | None = None

    def _watch_outputs(self) -> Any:
        from .publishers import BODY_FORCE_REQ, OutputWatch

        t = self.topics
        own = [self.name, RP.get_str(self.rospy.get_param, "link_emulator_node", "/link_emulator")]
        # ~output_expected_nodes: more nodes expected on the outputs (the simulated vehicle plays
        # COLA2's controller under its navigator's name: sim.launch)
        extra = self.rospy.get_param("~output_expected_nodes", [])
        extra = [str(x) for x in extra] if isinstance(extra, (list, tuple)) else []
        return OutputWatch(self.rospy, [t["thruster_setpoints"], t.get("body_force_req", BODY_FORCE_REQ)], own,
                           expected=extra)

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
        vn = self.vehicle_names
        self.pub_bf = rospy.Publisher(vn["body_force_req"], rospy_class("BodyForceReq"), queue_size=10,
                                      tcp_nodelay=True)
        self.pub_ack = rospy.Publisher(vn["heartbeat_answer"], String, queue_size=10)

    def _subscribe_vehicle(self) -> None:
        """The vehicle's heartbeat and captain status; the second-station watch."""
        from std_msgs.msg import String

        from ..interfaces import rospy_class

        rospy, vn = self.rospy, self.vehicle_names
        self.inputs.subs.append(rospy.Subscriber(vn["heartbeat"], String, self._on_heartbeat, queue_size=10))
        self.inputs.subs.append(rospy.Subscriber(vn["captain_status"], rospy_class("CaptainStatus"),
                                                 self._on_captain, queue_size=10))
        threading.Thread(target=self._watch_stations, name="stations", daemon=True).start()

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
        if self._autostart_refused:
            rospy.logwarn(f"onshore: autostart refused: {self._autostart_refused}")
        elif self.autostart and not self.restored:
            threading.Thread(target=self._after_start, name="after_start", daemon=True).start()
        rospy.loginfo(
            f"onshore: mode {self.controller.mode}, {len(self.waypoints)} waypoints, {self.controller.rate_hz:g} Hz; "
            f"navigation {t['navigation']}, setpoints {t['thruster_setpoints']}, joystick {t['joy']}; "
            f"output {self.output.describe()}"
            f"{' to ' + self.vehicle_names['body_force_req'] if self.output.mode == 'body_force' else ''}; "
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
            blocker = self._start_blocker(what, now)
            if blocker:
                self.rospy.logwarn(f"onshore: {what} refused: {blocker}")
                return TriggerResponse(success=False, message=f"{what} refused: {blocker}")
            with self._lock:
                ok, message = getattr(self.cycle, what)(now)
            if ok and what in ("start", "resume"):
                message += self._after_start()
            elif ok and what in ("pause", "abort"):
                message += self._external_mission(False)
            (self.rospy.loginfo if ok else self.rospy.logwarn)(f"onshore: {what}: {message}")
            self._persist(now, force=True)
            return TriggerResponse(success=bool(ok), message=str(message))
        except Exception as exc:  # noqa: BLE001 - a service must answer, not die
            self.rospy.logerr(f"onshore: {what} failed: {exc!r}")
            return TriggerResponse(success=False, message=f"{what} failed: {exc}")

    def _start_blocker(self, what: str, now: float, autostart: bool = False) -> str:
        """Why ``what`` (start / resume) may not hand the vehicle to autonomy ("" if it may);
        ``autostart``: the node's own start, before any navigation arrived."""
        if what not in ("start", "resume"):
            return ""
        why = self.check.refusal(f"{self.rospy.get_name()}/thruster_check")
        if why:
            return why
        why = self.link.captain_blocks(now) or ("" if autostart else self.origin_check.problem())
        if why:
            return why
        why = self.output.refusal()
        if "refused" in why:
            return why
        return ""

    def _call_vehicle(self, key: str) -> str:
        """Call one of the vehicle's Trigger services; what happened, in words."""
        from std_srvs.srv import Trigger

        name = self.vehicle_names[key]
        rospy = self.rospy
        try:
            rospy.wait_for_service(name, timeout=2.0)
            res = rospy.ServiceProxy(name, Trigger)()
        except rospy.ROSException:
            return f"{name}: service missing"
        except Exception as exc:  # noqa: BLE001 - the vehicle's answer must not stop us
            return f"{name}: call failed ({exc})"
        return f"{name}: {'ok' if res.success else 'REFUSED by the vehicle'}" + (f" ({res.message})" if res.message else "")

    def _after_start(self) -> str:
        """On start / resume: enable the thrusters and the external mission when configured;
        what the vehicle said (appended to the service's answer, and logged)."""
        c = self.settings.cola2
        said = []
        if c.enable_thrusters:
            said.append(self._call_vehicle("enable_thrusters"))
        if said:
            text = said[0]
            bad = "missing" in text or "REFUSED" in text or "failed" in text
            (self.rospy.logwarn if bad else self.rospy.loginfo)(f"onshore: thrusters: {text}")
        return "".join("; " + x for x in said) + self._external_mission(True)

    def _external_mission(self, on: bool) -> str:
        if not self.settings.cola2.external_mission or on == self._external_active:
            return ""
        said = self._call_vehicle("enable_external_mission" if on else "disable_external_mission")
        self._external_active = on and said.endswith(": ok") or (on and ": ok (" in said)
        self.rospy.loginfo(f"onshore: external mission: {said}")
        return "; " + said

    def _on_disable(self, req: Any = None) -> Any:
        """The captain ended our external mission: autonomy pauses and says why."""
        from std_srvs.srv import TriggerResponse

        now = self._now()
        why = self.link.on_disable(now)
        self._external_active = False
        with self._lock:
            ok, msg = self.cycle.pause(now, why)
        self.rospy.logwarn(f"onshore: {why}: {msg if ok else 'autonomy was not running (' + msg + ')'}")
        self._persist(now, force=True)
        return TriggerResponse(success=True, message=f"autonomy paused: {why}" if ok else msg)

    def _on_thruster_check(self, req: Any = None) -> Any:
        """Start the pre-dive thruster check (refused while a mission runs or the joystick holds)."""
        from std_srvs.srv import TriggerResponse

        if req is not None and not self.inputs.admitted(self.admission.admit_service, req):
            return TriggerResponse(success=False, message="thruster check refused: this caller may not command")
        now = self._now()
        a = self.cycle.arbiter
        if a.mode == "running":
            return TriggerResponse(success=False, message="thruster check refused: a mission is running (pause it first)")
        if a.owner == "joystick" or a.stop_latched:
            return TriggerResponse(success=False, message="thruster check refused: the operator holds control "
                                                          "(call resume first)")
        if a.vehicle_safety:
            return TriggerResponse(success=False, message=f"thruster check refused: the vehicle's safety acts "
                                                          f"({a.vehicle_safety})")
        note = ""
        if self.settings.cola2.enable_thrusters:
            note = "; " + self._call_vehicle("enable_thrusters")
        with self._lock:
            ok, msg = self.check.start(now)
        self.rospy.loginfo(f"onshore: {msg} in {self.output.mode} mode{note}")
        return TriggerResponse(success=ok, message=f"{msg} in {self.output.mode} mode{note}")

    # ------------------------------------------------------------------ the vehicle's software
    def _on_heartbeat(self, msg: Any) -> None:
        from std_msgs.msg import String

        try:
            now = self._now()
            res = self._last_result
            est = None if res is None else res.estimate
            with self._lock:
                reply = self.link.on_heartbeat(now, msg.data, loop_age=now - self._last_tick,
                                               nav_fresh=est is not None and bool(est.healthy))
            if reply is not None:
                self.pub_ack.publish(String(data=reply))
            elif self.link.unanswered_reason:
                self.rospy.logwarn_throttle(10.0, f"onshore: the vehicle's heartbeat is not answered: "
                                                  f"{self.link.unanswered_reason}")
        except Exception as exc:  # noqa: BLE001
            self.rospy.logwarn_throttle(5.0, f"onshore: heartbeat callback failed: {exc!r}")

    def _on_captain(self, msg: Any) -> None:
        try:
            with self._lock:
                self.link.on_captain(self._now(), int(msg.state), str(msg.message))
        except Exception as exc:  # noqa: BLE001
            self.rospy.logwarn_throttle(5.0, f"onshore: captain status callback failed: {exc!r}")

    def _watch_stations(self) -> None:
        """Every STATION_PERIOD s: the publishers on the heartbeat answer topic, from the master."""
        import rosgraph

        topic, last = self.vehicle_names["heartbeat_answer"], ""
        master = rosgraph.Master(self.name)
        while not self.rospy.is_shutdown() and not self._shutdown_done:
            try:
                pubs = next((nodes for t, nodes in master.getSystemState()[0] if t == topic), [])
                with self._lock:
                    warning = self.link.on_stations(pubs, self.name)
                if warning != last:
                    (self.rospy.logwarn if warning else self.rospy.loginfo)(
                        f"onshore: {warning or 'this bridge is the only station answering the heartbeat'}")
                    last = warning
            except Exception as exc:  # noqa: BLE001 - a master hiccup is not fatal
                self.rospy.logwarn_throttle(60.0, f"onshore: cannot read the publishers of {topic}: {exc!r}")
            time.sleep(STATION_PERIOD)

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
                if self._resend and now >= self._resend[0]:
                    self._resend_body_force(now)
                wait = ticks.wait(now)
                if self._resend:
                    wait = min(wait, self._resend[0] - now)
                if wait > 0.0:
                    rospy.sleep(wait)
                    continue
                if ticks.wait(now) > 0.0:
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
                self._check_origin(now)
                result = self.cycle.step(now)
                out = self._output(now, result)
            self._cycle_times.append(time.perf_counter() - w0)
            self._cycle_cpu.append(time.thread_time() - c0)   # this thread's CPU: blind to the neighbours
            self.cycles += 1
            self._last_tick = now
            self._last_result = result
            with self._pub_lock:
                if self._shutdown_done:
                    return      # after the shutdown zeros, nothing else goes out
                self._publish(now, result, out)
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
                with self._pub_lock:
                    if not self._shutdown_done and not self.cycle.arbiter.vehicle_safety:
                        self._send_zeros(now)
            except Exception:  # noqa: BLE001
                pass

    def _check_origin(self, now: float) -> None:
        """A running mission in latitude/longitude pauses when the navigator's origin is not
        the one it was converted about (gnc/origin.py; under the lock)."""
        if self.cycle.arbiter.mode != "running":
            return
        why = self.origin_check.running_problem()
        if why:
            ok, _ = self.cycle.pause(now, why)
            if ok:
                self.rospy.logwarn(f"onshore: t={now:.1f} s: mission paused: {why}")

    def _output(self, now: float, result: Any) -> Any:
        """This cycle's :class:`~g500_onshore.gnc.output.Output` (under the lock): the
        thruster check's pulse while it runs, else the output stage's choice."""
        a = self.cycle.arbiter
        if a.vehicle_safety != self._vehicle_safety:
            self._vehicle_safety = a.vehicle_safety
            if a.vehicle_safety:
                self.rospy.logwarn(f"onshore: t={now:.1f} s: the vehicle's safety acts: {a.vehicle_safety}; the bridge "
                                   f"is silent and autonomy latched off (resume refused while it stands)")
                self._external_mission_later(False)
        if self.check.running:
            if a.owner == "joystick" or a.stop_latched:
                self.check.abort(now, "the operator took control" if a.owner == "joystick" else "operator stop")
            elif a.vehicle_safety:
                self.check.abort(now, f"the vehicle's safety acts ({a.vehicle_safety})")
            else:
                est = result.estimate
                w = self.check.step(now, est.body_velocity if est is not None and est.healthy else None)
                if w is not None:
                    return self.output.for_check(w, self.cycle.thrusters.allocate_setpoints(w)[0])
        if self.check.state != self._check_state:
            self._check_state = self.check.state
            (self.rospy.loginfo if self.check.passed else self.rospy.logwarn)(f"onshore: {self.check.message}")
        return self.output.select(now, result.command, result.wrench, a.vehicle_safety)

    def _external_mission_later(self, on: bool) -> None:
        if self.settings.cola2.external_mission:
            threading.Thread(target=self._external_mission, args=(on,), daemon=True).start()

    def _vehicle_time(self, now: float) -> float:
        """``now`` in the vehicle's clock: minus the correction the bridge adds to the
        navigation stamps (gnc/clock.py; with ``clock.offset: auto`` it includes the link's
        minimum delay, so COLA2 then sees the request older by that much)."""
        return max(0.0, now - float(self.admission.clock.correction))

    def _send(self, now: float, out: Any) -> None:
        if out.source != "resend":
            n = self.settings.output.body_force.resend if out.kind == "body_force" else 0
            self._resend = [now + k * self.period / (n + 1) for k in range(1, n + 1)]
            self._resend_wrench = out.wrench if n else None
        if out.kind == "setpoints":
            self.pub_sp.publish(values_to_setpoints(out.setpoints, now, out.frame_id))
        elif out.kind == "body_force":
            bf = self.settings.output.body_force
            self.pub_bf.publish(wrench_to_body_force_req(out.wrench, self._vehicle_time(now), bf.requester,
                                                         bf.priority))

    def _resend_body_force(self, now: float) -> None:
        """The cycle's request again, stamped at this send time (``output.body_force.resend``)."""
        from ..gnc.output import Output

        self._resend.pop(0)
        with self._pub_lock:
            if not self._shutdown_done and self._resend_wrench is not None:
                self._send(now, Output("body_force", "resend", wrench=self._resend_wrench))

    def _send_zeros(self, now: float) -> None:
        """Zero thrust in the mode that flies (the failsafe and the shutdown)."""
        from ..gnc.output import Output

        if self.output.mode == "body_force":
            self._send(now, Output("body_force", "stop"))
        else:
            self._send(now, Output("setpoints", "stop", (0.0,) * 5, self.settings.arbiter.frame_ids["autonomy"]))

    def _publish(self, now: float, result: Any, out: Any) -> None:
        from std_msgs.msg import Float64, String

        self._send(now, out)
        self._sent_this_tick = True
        if out.note and out.note != self._last_note and out.source == "autonomy":
            self.rospy.logwarn(f"onshore: t={now:.1f} s: {out.note}")
        self._last_note = out.note
        reason = result.progress.reason or (out.note if out.kind == "nothing" else "")
        if self.check.running:
            reason = self.check.message
        with self._lock:
            hb = self.link.heartbeat_age(now)
            rec = dataclasses.replace(
                result.progress, t=now, frame_id=out.frame_id, reason=reason,
                clock=self.admission.clock.describe(),     # the measured clock offset ("" when fine)
                output_mode=self.output.describe(), sent=out.kind,
                heartbeat_age=hb if math.isfinite(hb) else math.nan, captain=self.link.captain(now),
                vehicle_recovery=self.cycle.arbiter.recovery_text)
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
                items += [self._vehicle_status(now)]
            items.append(self.outputs.status())
            self.pub_diag.publish(diagnostics_to_msg(items + [self._own_status()], now, self.hardware_id))

    def _vehicle_status(self, now: float) -> tuple:
        """The COLA2 vehicle's side for ``/diagnostics`` (under the lock)."""
        values = self.link.status(now)
        values.update({"output_mode": self.output.describe(), "transit_p90": f"{self.output.transit.p90:.3f}",
                       "thruster_check": self.check.message, "vehicle_safety": self.cycle.arbiter.vehicle_safety,
                       "external_mission": str(self._external_active)})
        values.update(self.origin_check.status())
        warn = self.link.second_station() or self.link.unanswered_reason or self.cycle.arbiter.vehicle_safety
        return ("g500_onshore: COLA2 vehicle", 1 if warn else 0, warn or "ok", values)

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
        k = waypoint_number(k, n)          # numbered 1..n (README "Waypoint numbering")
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
        if (prog.phase == "done" or prog.mission_state == "completed") and self._external_active:
            self._external_active = False
            threading.Thread(target=self._call_vehicle, args=("disable_external_mission",), daemon=True).start()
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
        def snapshot() -> dict:
            with self._lock:
                return self.cycle.snapshot()

        try:
            prog = self._last_result.progress if self._last_result is not None else None
            self.state.save_if_due(snapshot, prog, now, force)      # the snapshot only when a save is due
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
                self._persist(now, force=True)
                silent = bool(self.cycle.arbiter.vehicle_safety)
            if silent:
                self.rospy.loginfo("onshore: shutting down: the vehicle's safety acts, nothing sent")
                return
            for _ in range(3):
                self._send_zeros(now)
            self.rospy.loginfo(f"onshore: shutting down: zero thrust sent ({self.output.mode})")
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
