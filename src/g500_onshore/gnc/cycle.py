"""The control cycle: the spine shared by the onshore bridge and the headless simulator.

    navigation message -> filter -> guidance -> control -> allocation -> arbiter -> setpoints

``ControlCycle`` is pure: inputs arrive through ``on_navigation``, ``on_joystick`` and
``on_safety`` with the time they arrived, and ``step(now)`` runs one cycle at ``now`` and
returns the command to send with the mission progress. It never reads a clock and never
sleeps; the ROS node calls it from its timer, the simulator from its loop.

Per cycle (Section 3.4, Fig. 9 of the article):

1. the EKF (``navigation.py``) predicts the vehicle state to ``now`` from the newest accepted
   ``header.stamp`` (the WiFi link delays navigation by 100-200 ms);
   in the robust (``pathframe``) mode, ``prediction.py`` then rolls the configured model on
   from the newest fix over the rest of the loop delay (the fix's age, measured from its
   stamp; the downlink transit, taken as the fixes' mean age on a symmetric link or set in
   ``config/controller.yaml``; the thrusters' lag) with the wrenches already sent, and keeps
   an online disturbance estimate;
2. guidance (``guidance.py``, Eq. 13-17) gives the active leg, the LOS heading psi_d and the
   cross-track error e, and switches waypoints (sphere of acceptance + yaw threshold);
3. control (``control.py``, Table 3) turns the errors into a body wrench [X, Y, Z, N];
4. allocation (``vehicle/thrusters.py``, Eq. 5-6) gives the five setpoints, with saturation
   reported (mode "priority": heave and yaw kept whole, surge and sway scaled together so
   that the horizontal force keeps its direction);
5. the arbiter (``arbiter.py``) decides who drives: operator joystick > safety > autonomy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from ..params import BridgeSettings, ControllerParams, MissionSpec, VehicleParams
from ..records import Command, Driver, JoySample, MissionState, NavSample, Phase, Progress, SafetySample
from ..vehicle.thrusters import shared_thruster_model
from .arbiter import Decision, PriorityArbiter
from .control import Controller
from .coverage import mission_tolerances, mission_waypoints
from .eta import MissionClock
from .guidance import GuidanceOutput, PathGuidance, along_track, cross_track_error
from .navigation import Estimate, NavigationFilter, Verdict
from .prediction import LoopPredictor, predictor_settings

__all__ = ["ControlCycle", "CycleResult", "SATURATION_MODE"]

#: Allocation saturation mode used by the cycle (see ``vehicle/thrusters.py``).
SATURATION_MODE = "priority"
N_THRUSTERS = 5


@dataclass
class CycleResult:
    """One cycle's outputs: the command to publish and what to tell the operator."""

    command: Command
    progress: Progress
    cross_track: float
    psi_d: float
    guidance: GuidanceOutput | None
    estimate: Estimate | None
    decision: Decision | None = None
    #: the controller's body wrench [X, Y, Z, N] behind an autonomy command (before our
    #: allocation: what ``body_force`` sends, ``gnc/output.py``); None when autonomy did not compute
    wrench: tuple[float, float, float, float] | None = None


class ControlCycle:
    """The onshore GNC of one mission; see the module docstring for the pipeline.

    ``autostart``: the mission starts at the first ``step`` with a healthy estimate (else it
    waits for the start service). ``frame_id`` of autonomy setpoints and everything about
    priorities come from the arbiter's settings (``config/bridge.yaml``).
    """

    def __init__(self, *, vehicle: VehicleParams, controller: ControllerParams, mission: MissionSpec,
                 settings: BridgeSettings, autostart: bool = True) -> None:
        self.vehicle = vehicle
        self.controller_params = controller
        self.mission = mission
        self.settings = settings
        self.waypoints = mission_waypoints(mission)
        radii, tolerances = mission_tolerances(mission)
        self.guidance = PathGuidance(self.waypoints, controller.los_gains, radii, tolerances)
        self.filter = NavigationFilter(settings.navigation)
        self.control = Controller(controller, vehicle)
        self.thrusters = shared_thruster_model(vehicle.thrusters, SATURATION_MODE)
        # delay-aware wiring (robust mode): fix ages, the wrenches sent, the prediction
        self.predictor: LoopPredictor | None = None
        self._auto_transit = False
        if controller.mode == "pathframe":
            ps, self._auto_transit = predictor_settings(controller)
            self.predictor = LoopPredictor(vehicle, ps)
        self._fix_age = math.nan        # running mean of a fix's age when it arrives [s]
        self._fix_stamp = math.nan      # stamp of the newest fix handed to the predictor
        self.arbiter = PriorityArbiter(settings.arbiter, self._allocate_setpoints, N_THRUSTERS)
        self.autostart = autostart
        self._last_verdict: Verdict | None = None
        self._last_nav_arrival = -math.inf
        self._resume_pending = False
        self._needs_start = True
        self._last_g: GuidanceOutput | None = None
        self._last: tuple[Estimate | None, Decision | None] = (None, None)
        # the mission's own clock (issue 21): horizontal leg lengths, what follows each waypoint
        legs = [math.dist(a[:2], b[:2]) for a, b in zip(self.waypoints, self.waypoints[1:])]
        self._after = [sum(legs[k:]) for k in range(len(self.waypoints))]
        self.clock = MissionClock(len(self.waypoints), sum(legs))
        if autostart:
            self.arbiter.start()

    # ------------------------------------------------------------------ inputs
    def on_navigation(self, sample: NavSample, now: float) -> Verdict:
        """A navigation message arrived at ``now``: gate it and fuse it at its own stamp."""
        v = self.filter.update(sample, now)
        self._last_verdict = v
        if v.accepted:
            self._last_nav_arrival = now
            age = now - sample.stamp
            if math.isfinite(age) and age >= 0.0:
                a = self._fix_age
                self._fix_age = age if not math.isfinite(a) else a + 0.05 * (age - a)
                if self._auto_transit and self.predictor is not None:
                    # a symmetric link: the setpoints take as long down as the fixes up
                    self.predictor.set_transit(self._fix_age)
        return v

    @property
    def fix_age(self) -> float:
        """Running mean of the accepted fixes' age on arrival (``now - header.stamp``) [s]."""
        return self._fix_age

    def on_joystick(self, joy: JoySample, now: float) -> None:
        """A joystick message arrived (``joy.stamp`` = arrival time). Buttons act at once, so
        that a press between two cycles is not lost; the axes drive from the next cycle."""
        self.arbiter.feed_joystick(joy)

    def on_safety(self, status: SafetySample, now: float) -> None:
        """A safety supervisor status arrived at ``now``."""
        self.arbiter.feed_safety(now, status)

    # ------------------------------------------------------------------ services
    def start(self, now: float) -> tuple[bool, str]:
        """Start the mission; after an abort or a completed mission it starts afresh."""
        fresh = self.arbiter.mode in ("aborted", "completed")
        ok, msg = self.arbiter.start()
        if ok and fresh:
            self._needs_start = True
        return ok, msg

    def pause(self, now: float, reason: str = "") -> tuple[bool, str]:
        return self.arbiter.pause(reason)

    def resume(self, now: float) -> tuple[bool, str]:
        ok, msg = self.arbiter.resume()
        if ok:
            self._resume_pending = True   # the resumed leg starts where the vehicle is
        return ok, msg

    def abort(self, now: float) -> tuple[bool, str]:
        return self.arbiter.abort()

    def snapshot(self) -> dict[str, Any]:
        """Mission progress to persist (survives a bridge restart), with the loop predictor's
        estimate of what the model misses (a property of the vehicle and the water, not of the
        leg: a restarted bridge need not learn it again)."""
        snap = {"guidance": self.guidance.snapshot(), "waypoints": [list(w) for w in self.waypoints],
                "mission_clock": self.clock.snapshot(), "latches": self.arbiter.latches()}
        if self.predictor is not None:
            snap["disturbance"] = [round(float(v), 6) for v in self.predictor.disturbance]
        return snap

    def restore(self, state: dict[str, Any]) -> None:
        """Restore persisted progress: the mission is paused on the saved waypoint (whether or
        not it had been started) and autonomy stays off until the resume service."""
        self.guidance.restore(state["guidance"])
        self.clock.restore(state.get("mission_clock"))
        dist = state.get("disturbance")
        if (self.predictor is not None and isinstance(dist, list) and len(dist) == 4
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in dist)):
            self.predictor.disturbance = [float(v) for v in dist]
        self._needs_start = False
        self._resume_pending = True
        latches = state.get("latches")
        if isinstance(latches, dict):
            # the operator's override, stop, the vehicle's abort, a navigation-loss latch and an
            # aborted mission survive the restart (issues 20, 21); a running mission comes back
            # paused and resume clears the latches as before
            self.arbiter.restore_latches(latches)
            if self.arbiter.mode == "idle":
                self.arbiter.restore_latches({"mode": "paused"})
            return
        if self.arbiter.mode != "running":
            self.arbiter.start()
        self.arbiter.pause()

    def filter_health(self) -> dict[str, Any]:
        return self.filter.health()

    def zero_command(self, now: float, reason: str = "shutdown") -> Command:
        frame = self.settings.arbiter.frame_ids["safety"]
        return Command(now, (0.0,) * N_THRUSTERS, frame, "stop", False, reason)

    # ------------------------------------------------------------------ the cycle
    def _allocate_setpoints(self, wrench: tuple[float, float, float, float]) -> tuple[float, ...]:
        return self.thrusters.allocate_setpoints(wrench)[0]

    @property
    def autonomy_in_control(self) -> bool:
        """True when the arbiter would let autonomy drive (before the safety checks)."""
        a = self.arbiter
        return a.mode == "running" and a.owner == "autonomy" and not a.stop_latched

    def step(self, now: float) -> CycleResult:
        """Run one control cycle at ``now`` (see the module docstring)."""
        est = self.filter.estimate(now)
        nav_ok = est is not None and est.healthy
        g: GuidanceOutput | None = None
        auto: tuple[float, ...] | None = None
        saturated = False
        wrench = (0.0, 0.0, 0.0, 0.0)
        mission_state = "active"
        a = self.arbiter
        if nav_ok and a.mode == "running" and a.owner == "autonomy" and not a.stop_latched:  # autonomy_in_control
            if self._needs_start:
                # a new mission: the first leg runs from where the vehicle is
                self.guidance.start(est.position, now)
                self.clock.started(now)
                self._needs_start = self._resume_pending = False
                self.control.reset()
            elif self._resume_pending:
                # back after any interruption: a fresh leg from here to the active waypoint
                self.guidance.skip_to(self.guidance.active_waypoint)
                self._resume_pending = False
                self.control.reset()
            _, n, e, d, yaw, _, _, _, r, (vn, ve, vd), *_ = est
            pr = self.predictor
            if pr is not None:
                stamp = self.filter.last_stamp
                if stamp != self._fix_stamp:
                    self._fix_stamp = stamp
                    pr.on_fix(stamp, self.filter.state)    # the filtered state at the newest fix
                self.control.loop_delay = (now - stamp) + pr.delay
                self.control.disturbance = pr.disturbance
                p = pr.predict(now) if pr.settings.enabled else None
                if p is not None:
                    # the state the command computed now will meet (gnc/prediction.py)
                    n, e, d, yaw, vn, ve, vd, r = (p.north, p.east, p.depth, p.yaw, p.v_north, p.v_east,
                                                   p.v_down, p.yaw_rate)
            g = self.guidance.update(now, n, e, d, yaw)
            if g.phase != "done":
                # Controller.update(ControlInput(...)) without building the records
                wrench = self.control.update_values(now, n, e, d, yaw, vn, ve, vd, r,
                                                    g.start, g.target, g.psi_d, g.phase != "tracking")[0]
                auto, saturated = self.thrusters.allocate_setpoints(wrench)
                self.control.saturated = saturated
                # the priority allocation keeps heave and yaw whole unless they alone saturate
                self.control.saturated_zn = saturated and (
                    SATURATION_MODE != "priority"
                    or self.thrusters.allocate_setpoints((0.0, 0.0, wrench[2], wrench[3]))[1])
            else:
                mission_state = "completed"
        elif self.guidance.started and self.guidance.phase == "done":
            mission_state = "completed"
        decision = a.step(now, nav=est, autonomy=auto, mission_state=mission_state)
        if auto is not None and decision.source != "autonomy":
            # thrust withheld (safety, joystick): no integrator wind-up, and when autonomy
            # drives again its leg restarts from where the vehicle is then
            self.control.reset()
            self._resume_pending = True
        if g is None and nav_ok and self._last_g is not None:
            # autonomy held off: keep reporting the cross-track error of the last leg
            lg = self._last_g
            g = replace(lg, cross_track=cross_track_error(est.north, est.east, lg.start[:2], lg.target[:2]),
                        along_track=along_track(est.north, est.east, lg.start[:2], lg.target[:2]),
                        switched=False)
        elif g is not None:
            self._last_g = g
        cmd = decision.command(saturated and decision.source == "autonomy")
        if self.predictor is not None:
            # the wrench the vehicle will feel from what is sent: the controller's own when
            # autonomy drives unsaturated (the allocation delivers it), else the setpoints'
            if auto is not None and not saturated and decision.source == "autonomy":
                self.predictor.record(now, wrench)
            else:
                self.predictor.record(now, self.thrusters.wrench_tuple_unchecked(cmd.setpoints))
        source, state = Driver(decision.source), MissionState(decision.mode)
        if g is not None:
            xte, psi_d = g.cross_track, g.psi_d
            progress = Progress(
                t=now, source=source, mission_state=state, phase=Phase(g.phase), segment=g.segment,
                start=tuple(g.start), target=tuple(g.target), active_waypoint=g.active_waypoint,
                n_waypoints=len(self.waypoints), reason=decision.reason, cross_track=xte,
                along_track=g.along_track, psi_d=psi_d, saturated=cmd.saturated)
        else:
            xte = psi_d = math.nan
            progress = Progress(
                t=now, source=source, mission_state=state, phase=Phase(self.guidance.phase),
                active_waypoint=self.guidance.active_waypoint, n_waypoints=len(self.waypoints),
                reason=decision.reason, saturated=cmd.saturated)
        remaining = self._remaining(est, progress)
        self.clock.update(now, source is Driver.AUTONOMY, progress.phase.value)
        progress = replace(progress, mission_start=self.clock.start, path_length=self.clock.path_length,
                           path_remaining=remaining,
                           eta=self.clock.eta(remaining, progress.active_waypoint, progress.phase.value))
        self._last = (est, decision)
        return CycleResult(cmd, progress, xte, psi_d, g, est, decision,
                           wrench if auto is not None and decision.source == "autonomy" else None)

    def _remaining(self, est: Estimate | None, progress: Progress) -> float:
        """Horizontal path left [m]: estimate -> active waypoint, then the legs after it (NaN
        before the mission started or without an estimate; 0 when done)."""
        if progress.phase is Phase.DONE:
            return 0.0
        k = progress.active_waypoint
        if not self.guidance.started or est is None or not 0 <= k < len(self.waypoints):
            return math.nan
        return math.dist((est.north, est.east), self.waypoints[k][:2]) + self._after[k]

    def diagnostics(self) -> list[tuple[str, int, str, dict[str, str]]]:
        """(name, level 0/1/2, message, values) of the filter and the arbiter after the last
        cycle, for ``/diagnostics`` (built on demand: the node publishes them at 1 Hz)."""
        est, decision = self._last
        h = self.filter.health()
        nav_level = 0 if (est is not None and est.healthy) else 2
        nav_msg = "ok" if nav_level == 0 else ("no navigation" if est is None else est.status)
        nav_values = {k: str(v) for k, v in h.items()}
        # the link's one-way delay as the bridge sees it (README: measuring the transit)
        nav_values["fix_age_on_arrival"] = f"{self._fix_age:.3f}"
        if self.predictor is not None:
            nav_values["predicted_delay"] = f"{self.predictor.delay:.3f}"
            nav_values["disturbance"] = " ".join(f"{v:.1f}" for v in self.predictor.disturbance)
        return [
            ("g500_onshore: navigation filter", nav_level, nav_msg, nav_values),
            ("g500_onshore: arbiter", 0 if decision is None or decision.source in ("autonomy", "joystick") else 1,
             "no cycle yet" if decision is None else (decision.reason or decision.source),
             {k: str(v) for k, v in self.arbiter.status().items()}),
        ]
